"""Writing a run folder whole: into a temporary sibling, renamed into place, never over
a run or files it may not replace (:func:`write`)."""

from __future__ import annotations

import errno
import hashlib
import json
import os
import secrets
import shutil
import sys
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..errors import FileError, RunExists
from .manifest import DERIVED, FORMAT, LEGACY, MANIFEST, OPTIONAL, REQUIRED, config_hash, holds_run


def _check_replaceable(out: Path, digest: str, overwrite: bool) -> None:
    """Refuse (:class:`rrl.RunExists`) to write over anything but nothing, an empty
    folder, the same run, or (with ``overwrite``) a different run.

    Other writers may move the folder aside or put theirs in place while it is read;
    a folder that changed under the check is checked again as it is now."""
    for _ in range(1000):
        try:
            before = os.lstat(out).st_ino
        except FileNotFoundError:
            return
        refusal = _refusal(out, digest, overwrite)
        if refusal is None:
            return
        try:
            moved = os.lstat(out).st_ino != before
        except FileNotFoundError:
            return
        if not moved:
            raise refusal
    raise RunExists(f"{out} kept being replaced by other writers while it was checked")


def _refusal(out: Path, digest: str, overwrite: bool) -> RunExists | None:
    """Why ``out`` may not be replaced, read once; ``None`` when it may."""
    if not out.is_dir():
        if not out.exists() and not out.is_symlink():
            return None
        return RunExists(f"{out} exists and is not a folder; not replacing it")
    try:
        names = {e.name for e in out.iterdir()}
    except FileNotFoundError:
        return None
    if not names:
        return None
    known = {*REQUIRED, *OPTIONAL, MANIFEST, *DERIVED, *LEGACY}
    foreign = sorted(names - known)
    if foreign:
        shown = ", ".join(foreign[:5]) + (", ..." if len(foreign) > 5 else "")
        return RunExists(
            f"{out} holds files that are not a run's ({shown}); not replacing it "
            "(choose another folder)"
        )
    held = holds_run(out)
    if held == digest or overwrite:
        return None
    what = "a different run (another config)" if held else "part of a run (no readable config)"
    return RunExists(
        f"{out} holds {what}; pass overwrite=True (--overwrite) to replace it, or choose "
        "another folder"
    )


def write(
    out: str | Path,
    config: Mapping[str, Any],
    fill: Callable[[Path], None],
    *,
    overwrite: bool = False,
    extra: Callable[[Path], None] | None = None,
) -> Path:
    """Write a run folder at ``out``: ``fill(folder)`` writes the run's files, then
    ``extra(folder)`` what is drawn from them (``figures/``), then the manifest; the
    folder is renamed into place whole. Refuses (:class:`rrl.RunExists`) what
    :func:`_check_replaceable` refuses; an ``OSError`` becomes :class:`rrl.FileError`."""
    out = Path(out)
    digest = config_hash(config)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        with _writers_of(out.parent):
            _recover(out)
            _check_replaceable(out, digest, overwrite)
        tmp = _sibling(out, "tmp")
        tmp.mkdir()
    except RunExists:
        raise
    except OSError as e:
        raise FileError(f"cannot write run folder {out}: {e}") from None
    try:
        fill(tmp)
        if extra is not None:
            extra(tmp)
        _write_manifest(tmp, digest)
        with _writers_of(out.parent):
            _place(tmp, out, digest, overwrite)
    except BaseException as e:
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(e, OSError) and not isinstance(e, RunExists | FileError):
            raise FileError(f"cannot write run folder {out}: {e}") from None
        raise
    _recover(out)
    return out


@contextmanager
def _writers_of(parent: Path) -> Iterator[None]:
    """Hold the parent folder's lock (``flock``, released when the block ends or the
    process dies): rrl's writers check and place their runs one at a time, so none
    reads a folder another is replacing. Where folders cannot be locked (Windows, some
    network file systems) the checks of :func:`_check_replaceable` still run."""
    try:
        import fcntl

        fd = os.open(parent, os.O_RDONLY)
    except (ImportError, OSError):
        yield
        return
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
        except OSError:
            pass
        yield
    finally:
        os.close(fd)  # releases the lock


def _write_manifest(folder: Path, digest: str) -> None:
    files = {}
    for name in (*REQUIRED, *OPTIONAL):
        f = folder / name
        if f.exists():
            data = f.read_bytes()
            files[name] = {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
            _fsync(f)
    manifest = {"format": FORMAT, "config_sha256": digest, "files": files}
    (folder / MANIFEST).write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    _fsync(folder / MANIFEST)
    _fsync(folder)


def _place(tmp: Path, out: Path, digest: str, overwrite: bool) -> None:
    """Rename ``tmp`` to ``out``; what is at ``out`` is moved aside first (and removed
    once ``tmp`` is in place) if it may be replaced, checked again at that moment in
    case another writer was quicker."""
    replaced = []
    while True:
        try:
            os.rename(tmp, out)  # atomic; onto nothing or an empty folder only
            break
        except OSError as e:
            if e.errno not in (errno.EEXIST, errno.ENOTEMPTY):
                raise
        _check_replaceable(out, digest, overwrite)
        old = _sibling(out, "old")
        try:
            os.rename(out, old)
        except FileNotFoundError:
            continue
        replaced.append(old)
    _fsync(out.parent)
    for old in replaced:
        shutil.rmtree(old, ignore_errors=True)


def _sibling(out: Path, kind: str) -> Path:
    return out.parent / f".{out.name}.{kind}-{os.getpid()}-{secrets.token_hex(4)}"


def _recover(out: Path) -> None:
    """Tidy after writers of ``out`` that died: their temporary folders go; a run they
    had moved aside but not yet replaced goes back in place."""
    try:
        siblings = list(out.parent.iterdir())
    except OSError:
        return
    for s in siblings:
        for kind in ("tmp", "old"):
            prefix = f".{out.name}.{kind}-"
            if not s.name.startswith(prefix):
                continue
            pid = s.name[len(prefix) :].split("-")[0]
            if not pid.isdigit() or _alive(int(pid)):
                continue
            if kind == "old" and not out.exists():
                try:
                    os.rename(s, out)
                    continue
                except OSError:
                    pass
            shutil.rmtree(s, ignore_errors=True)


def _alive(pid: int) -> bool:
    if pid == os.getpid() or sys.platform == "win32":
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True  # exists, owned by another user
    return True


def _fsync(path: Path) -> None:
    """Flush a file or folder to disk; folders cannot be opened on some systems."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)

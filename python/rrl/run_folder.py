"""Run folders on disk: written whole or not at all, and verified before they are believed.

A run folder (its files are described in :mod:`rrl.runs`) is written into a temporary
sibling, ``.<name>.tmp-<pid>-<token>``, and renamed into place, so that a reader, a
resumed sweep or a crash never meets half of one. Its ``manifest.json``, written last,
holds the SHA-256 of the resolved config and the size and SHA-256 of every file;
:func:`verify` checks them all, so a folder that is half-written, truncated, damaged or
partly replaced is :class:`rrl.InvalidRun`, named, and never taken for a finished run.

A folder holding a different run (a config of another hash), or files that are not a
run's, is not replaced unless the caller asks (``overwrite=True``); files that are not
a run's are never removed. Replacing removes every file of the old run with it.
``figures/`` is drawn from the run (``rrl plot`` redraws it) and is not in the manifest.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import secrets
import shutil
import stat
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import FileError, InvalidRun, RunExists

__all__ = ["MANIFEST", "Verified", "config_hash", "holds_run", "verify", "write"]

MANIFEST = "manifest.json"
"""The manifest's file name."""
FORMAT = 1
"""The manifest's format version."""
REQUIRED = ("config.json", "metrics.parquet", "network.rrl", "network.npz", "summary.json")
"""The files every run has."""
OPTIONAL = ("g.npy",)
"""The files a run may have (``g.npy`` with ``record_g``)."""
DERIVED = ("figures",)
"""What is drawn from a run and may sit in its folder outside the manifest."""
_LEGACY = (".summary.json.tmp",)
"""What older versions of rrl left in a run folder while writing it."""


def config_hash(config: Mapping[str, Any]) -> str:
    """SHA-256 of a resolved config (``ExperimentConfig.to_dict()``) as canonical JSON."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


@dataclass(frozen=True)
class Verified:
    """A run folder whose manifest checked out: its config and every listed file's
    bytes, as they were checked (read them from here, not from disk again)."""

    path: Path
    config: dict[str, Any]
    summary: dict[str, Any]
    files: dict[str, bytes]


def verify(path: str | Path) -> Verified:
    """Check a run folder against its manifest; :class:`rrl.InvalidRun` naming the
    folder and the first problem otherwise."""
    p = Path(path)

    def bad(why: str) -> InvalidRun:
        return InvalidRun(f"{p}: {why}")

    if not p.is_dir():
        raise bad("no such run folder" if not p.exists() else "not a folder")
    manifest = _manifest(p, bad)
    files: dict[str, bytes] = {}
    for name, entry in manifest["files"].items():
        f = p / name
        try:
            if not stat.S_ISREG(os.stat(f).st_mode):
                raise bad(f"{name} is not a regular file")
            data = f.read_bytes()
        except FileNotFoundError:
            raise bad(f"{name} is missing (the manifest lists it)") from None
        except OSError as e:
            raise bad(f"cannot read {name}: {e}") from None
        if len(data) != entry["bytes"]:
            raise bad(
                f"{name} has {len(data)} bytes, the manifest {entry['bytes']} "
                "(truncated or replaced since the run was saved)"
            )
        if hashlib.sha256(data).hexdigest() != entry["sha256"]:
            raise bad(f"{name} changed since the run was saved (checksum mismatch)")
        files[name] = data
    config = _json_object(files["config.json"], "config.json", bad)
    if config_hash(config) != manifest["config_sha256"]:
        raise bad("config.json does not match the manifest's config hash")
    summary = _json_object(files["summary.json"], "summary.json", bad)
    if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in summary.values()):
        raise bad("summary.json holds values that are not numbers")
    return Verified(p, config, summary, files)


def _manifest(p: Path, bad: Callable[[str], InvalidRun]) -> dict[str, Any]:
    try:
        raw = (p / MANIFEST).read_bytes()
    except FileNotFoundError:
        if not (p / "config.json").exists():
            raise bad("not a run directory (no manifest.json, no config.json)") from None
        raise bad(
            "no manifest.json: not a whole run (half-written, or saved by an rrl older "
            "than run manifests; run it again)"
        ) from None
    except OSError as e:
        raise bad(f"cannot read {MANIFEST}: {e}") from None
    m = _json_object(raw, MANIFEST, bad)
    files = m.get("files")
    if m.get("format") != FORMAT or not isinstance(m.get("config_sha256"), str):
        raise bad(f"{MANIFEST} is not a run manifest of format {FORMAT}")
    if not isinstance(files, dict) or not all(
        isinstance(e, dict) and isinstance(e.get("bytes"), int) and isinstance(e.get("sha256"), str)
        for e in files.values()
    ):
        raise bad(f"{MANIFEST} does not list files with their bytes and sha256")
    for name in REQUIRED:
        if name not in files:
            raise bad(f"{MANIFEST} does not list {name}")
    foreign = sorted(set(files) - set(REQUIRED) - set(OPTIONAL))
    if foreign:
        raise bad(f"{MANIFEST} lists files that are not a run's: {', '.join(foreign)}")
    return m


def _json_object(data: bytes, name: str, bad: Callable[[str], InvalidRun]) -> dict[str, Any]:
    try:
        value = json.loads(data)
    except ValueError:
        raise bad(f"{name} is not JSON") from None
    if not isinstance(value, dict):
        raise bad(f"{name} does not hold a JSON object")
    return value


def holds_run(path: str | Path) -> str | None:
    """The config hash of the run in ``path`` (from its manifest, else from its
    ``config.json``), or ``None`` when there is none that can be read."""
    p = Path(path)
    try:
        m = json.loads((p / MANIFEST).read_bytes())
        if isinstance(m, dict) and isinstance(m.get("config_sha256"), str):
            return str(m["config_sha256"])
    except (OSError, ValueError):
        pass
    try:
        config = json.loads((p / "config.json").read_bytes())
    except (OSError, ValueError):
        return None
    return config_hash(config) if isinstance(config, dict) else None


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
    known = {*REQUIRED, *OPTIONAL, MANIFEST, *DERIVED, *_LEGACY}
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
        _recover(out)
        _check_replaceable(out, digest, overwrite)
        out.parent.mkdir(parents=True, exist_ok=True)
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
        _place(tmp, out, digest, overwrite)
    except BaseException as e:
        shutil.rmtree(tmp, ignore_errors=True)
        if isinstance(e, OSError) and not isinstance(e, RunExists | FileError):
            raise FileError(f"cannot write run folder {out}: {e}") from None
        raise
    _recover(out)
    return out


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

"""A run folder's manifest and its check: what :func:`verify` believes, and why.

``manifest.json``, written last, holds the SHA-256 of the resolved config and the size
and SHA-256 of every file; a folder whose files do not match it is
:class:`rrl.InvalidRun`, named, never a finished run."""

from __future__ import annotations

import hashlib
import json
import os
import stat
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidRun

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
LEGACY = (".summary.json.tmp",)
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

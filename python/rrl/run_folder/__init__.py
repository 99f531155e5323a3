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

from .manifest import (
    DERIVED,
    MANIFEST,
    OPTIONAL,
    REQUIRED,
    Verified,
    config_hash,
    holds_run,
    verify,
)
from .placing import write

__all__ = [
    "DERIVED",
    "MANIFEST",
    "OPTIONAL",
    "REQUIRED",
    "Verified",
    "config_hash",
    "holds_run",
    "verify",
    "write",
]

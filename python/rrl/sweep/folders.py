"""Reading a sweep folder back: its run folders and every run's metrics.

A sweep folder holds ``<variant>/seed-<n>/`` run folders; each is checked against its
manifest as it is read (:func:`rrl.runs.read_metrics`), so that a damaged run is never
plotted as if it were whole.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pandas as pd

from ..errors import InvalidConfig, InvalidRun
from ..runs import read_metrics

__all__ = ["load_metrics", "run_dirs"]


def run_dirs(out: str | Path) -> list[Path]:
    """The run folders of a sweep folder, ``<variant>/seed-<n>``, sorted."""
    found = Path(out).glob("*/seed-*")
    return sorted(d for d in found if d.is_dir() and d.name.removeprefix("seed-").isdigit())


def load_metrics(
    out: str | Path, *, on_damaged: Callable[[Path, InvalidRun], None] | None = None
) -> pd.DataFrame:
    """Every run's metrics of a sweep folder, with ``variant`` and ``seed`` columns.
    Each run is checked (:func:`rrl.runs.read_metrics`); a folder that is not a whole
    run raises :class:`rrl.InvalidRun`, or is left out and passed to ``on_damaged``."""
    frames = []
    for d in run_dirs(out):
        try:
            m = read_metrics(d)
        except InvalidRun as e:
            if on_damaged is None:
                raise
            on_damaged(d, e)
            continue
        m["variant"] = d.parent.name
        m["seed"] = int(d.name.removeprefix("seed-"))
        frames.append(m)
    if not frames:
        raise InvalidConfig(f"{out} holds no finished runs")
    return pd.concat(frames, ignore_index=True)

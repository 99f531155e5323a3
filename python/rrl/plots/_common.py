"""What the figures share: the action and sonar names, the palette, the types, and the
helpers that read a run's metrics (one run, per-run tables, trailing means, hits).
"""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .. import _rrl

ACTION_NAMES = tuple(_rrl.ACTION_NAMES)
"""MODEL.md §3's actions by index: {Left, Straight, Right} x {Forward, Reverse}."""
ACTION_LABELS = tuple(_rrl.ACTION_DESCRIPTIONS)
"""The actions' names spelled out, as the paper's Figure 5 writes them."""
SONARS = ("left", "forward", "right", "up", "rear")
"""The sonars in the input vector's order (MODEL.md §2)."""

# Forward actions in blues, reverse in reds; the straight one darkest of each.
_ACTION_COLOURS = ("#9ecae1", "#2171b5", "#6baed6", "#fcae91", "#cb181d", "#fb6a4a")
_ACTUAL_COLOUR = "#1f2a44"  # Figure 7: actual R dark, internal R' gray
_INTERNAL_COLOUR = "#8c8c8c"
_HIT_COLOUR = "#d62728"
_DPI = 100

Bounds = tuple[tuple[float, float], tuple[float, float]]
FloatArray = npt.NDArray[np.float64]
PathArg = str | os.PathLike[str] | None


def _figure(
    width: float, height: float, ncols: int = 1, *, sharex: bool = False, sharey: bool = False
) -> Figure:
    """A figure on the Agg canvas with ``ncols`` axes in a row (no pyplot, no display)."""
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    fig.subplots(1, ncols, squeeze=False, sharex=sharex, sharey=sharey)
    return fig


def _finish(fig: Figure, path: PathArg) -> Figure:
    if path is not None:
        fig.savefig(os.fspath(path), dpi=_DPI)
    return fig


def _require(df: pd.DataFrame, columns: Iterable[str]) -> None:
    missing = [c for c in columns if c not in df]
    if missing:
        raise ValueError(f"metrics lacks column(s) {missing}")


def _run_keys(df: pd.DataFrame) -> list[str]:
    return [c for c in ("variant", "seed") if c in df]


def _panels(metrics: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """One (label, rows) per variant in order of appearance; a single unlabelled one if none."""
    if "variant" not in metrics:
        return [("", metrics)]
    return [(str(v), metrics[metrics["variant"] == v]) for v in metrics["variant"].unique()]


def _per_run(df: pd.DataFrame, column: str) -> pd.DataFrame:
    """``column`` as a [step, run] table, runs being the (variant, seed) pairs present."""
    keys = _run_keys(df)
    if not keys:
        return df.groupby("step")[column].mean().to_frame()
    return df.groupby(["step", *keys])[column].mean().unstack(keys).sort_index()


def _trailing_mean(table: pd.DataFrame, window: int) -> pd.DataFrame:
    """Each run's mean over the last ``window`` steps, only at the steps the run logged."""
    return table.rolling(window, min_periods=1).mean().where(table.notna())


def _one_run(metrics: pd.DataFrame, seed: int | None, variant: str | None) -> pd.DataFrame:
    """The rows of one run, in step order: the given one, else the first logged."""
    run = metrics
    if "variant" in run:
        chosen = variant if variant is not None else run["variant"].iloc[0]
        run = run[run["variant"] == chosen]
    if "seed" in run:
        chosen_seed = seed if seed is not None else run["seed"].iloc[0]
        run = run[run["seed"] == chosen_seed]
    if run.empty:
        raise ValueError(f"no rows for seed={seed!r}, variant={variant!r}")
    return run.sort_values("step", kind="stable") if "step" in run else run


def _stage_changes(run: pd.DataFrame) -> list[float]:
    if "stage" not in run or run.empty:
        return []
    run = run.sort_values("step", kind="stable")
    changed = np.flatnonzero(np.diff(run["stage"].to_numpy()) != 0) + 1
    return [float(s) for s in run["step"].to_numpy()[changed]][:20]


def _hits(df: pd.DataFrame) -> pd.Series:
    """``hit`` as booleans (missing values are no hit), else either bumper touching."""
    if "hit" in df:
        return df["hit"].eq(True)
    hit = np.zeros(len(df), dtype=bool)
    for column in ("bumper_front", "bumper_rear"):
        hit |= _bool_column(df, column)
    return pd.Series(hit, index=df.index)


def _bool_column(df: pd.DataFrame, column: str) -> npt.NDArray[np.bool_]:
    if column not in df:
        return np.zeros(len(df), dtype=bool)
    touching: npt.NDArray[np.bool_] = df[column].eq(True).to_numpy(dtype=bool)
    return touching

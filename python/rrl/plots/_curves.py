"""Figures over time: reinforcement (Figures 6 and 7), feature activity, action shares."""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ._common import (
    _ACTION_COLOURS,
    _ACTUAL_COLOUR,
    _HIT_COLOUR,
    _INTERNAL_COLOUR,
    ACTION_LABELS,
    ACTION_NAMES,
    FloatArray,
    PathArg,
    _figure,
    _finish,
    _heading,
    _hits,
    _panels,
    _per_run,
    _require,
    _stage_changes,
    _trailing_mean,
    seeds_words,
    variant_title,
)


def reinforcement_curves(
    metrics: pd.DataFrame,
    window: int = 50,
    path: PathArg = None,
    title: str | None = None,
    *,
    stat: str = "median",
    hit_window: int = 100,
) -> Figure:
    """Actual and internal reinforcement over time (the paper's Figures 6 and 7), with
    the hits below them.

    Each run's ``reward`` (actual R, the teacher's, dark) and ``r_internal`` (internal
    R', the predictor's, gray) are smoothed by a trailing mean over ``window`` steps.
    With several seeds, each curve is the per-step ``stat`` (``"median"`` or ``"mean"``)
    across seeds with its 25-75 % band. Below, when the metrics log hits, the hits in
    the last ``hit_window`` steps (red; the mean across seeds, which a single hitting seed moves,
    with its 25-75 % band): a median R of +0.8 can hide a seed that keeps hitting. With
    a ``variant`` column there is one panel per variant, titled in words (``teacher:
    policy 1``), sharing the y axes. In a single run, dotted vertical lines mark where
    ``stage`` changes. ``title`` names the run(s) (experiment, preset); the seeds are
    added from the metrics. The window and statistics are the legend's title, below the
    panels, where nothing covers them.
    """
    if stat not in ("median", "mean"):
        raise ValueError(f"stat must be 'median' or 'mean', got {stat!r}")
    _require(metrics, ("step", "reward"))
    panels = _panels(metrics)
    with_hits = any(c in metrics for c in ("hit", "bumper_front", "bumper_rear"))
    ncols = min(len(panels), 4)
    groups = -(-len(panels) // ncols)
    rows = 2 * groups if with_hits else groups
    width = max(4.4 * ncols + 0.9, 6.5)
    fig = Figure(figsize=(width, (4.3 if with_hits else 3.2) * groups + 1.4))
    fig.set_layout_engine("constrained")
    FigureCanvasAgg(fig)
    ratios = [2.2, 1.0] * groups if with_hits else [1.0] * groups
    grid = fig.subplots(rows, ncols, squeeze=False, sharex=True, height_ratios=ratios)
    curves = [
        ("reward", "actual R", _ACTUAL_COLOUR),
        ("r_internal", "internal R'", _INTERNAL_COLOUR),
    ]
    n_runs = 1
    counts: list[int] = []
    staged = False
    most = 0.0  # the most hits in a window, over every panel (they share the y axis)
    step = 2 if with_hits else 1
    for i, (label, sub) in enumerate(panels):
        top = grid[step * (i // ncols), i % ncols]
        if i:
            top.sharey(grid[0, 0])
        for column, name, colour in curves:
            if column not in sub:
                continue
            smooth = _trailing_mean(_per_run(sub, column), window)
            n_runs = max(n_runs, smooth.shape[1])
            counts.append(int(smooth.shape[1]))
            centre = smooth.median(axis=1) if stat == "median" else smooth.mean(axis=1)
            top.plot(smooth.index, centre, color=colour, lw=1.6, label=name)
            if smooth.shape[1] > 1:
                lo, hi = smooth.quantile(0.25, axis=1), smooth.quantile(0.75, axis=1)
                top.fill_between(smooth.index, lo, hi, color=colour, alpha=0.2, lw=0)
        changes = _stage_changes(sub) if _per_run(sub, "reward").shape[1] == 1 else []
        for change in changes:
            top.axvline(change, color="0.6", lw=0.8, ls=":")
        staged = staged or bool(changes)
        top.axhline(0.0, color="0.75", lw=0.8, zorder=0)
        top.set_title(variant_title(label) if label else "reinforcement per step", fontsize=10)
        if i % ncols == 0:
            top.set_ylabel(f"R per step\n(mean of last {window})")
        last = top
        if with_hits:
            low = grid[step * (i // ncols) + 1, i % ncols]
            if i:
                low.sharey(grid[1, 0])
            hits = _per_run(sub.assign(_hit=_hits(sub).astype(np.float64)), "_hit")
            # a count over the last `hit_window` steps (fewer at the start), not a rate
            per_100 = hits.rolling(hit_window, min_periods=1).sum().where(hits.notna())
            low.plot(per_100.index, per_100.mean(axis=1), color=_HIT_COLOUR, lw=1.4)
            if per_100.shape[1] > 1:
                lo, hi = per_100.quantile(0.25, axis=1), per_100.quantile(0.75, axis=1)
                low.fill_between(per_100.index, lo, hi, color=_HIT_COLOUR, alpha=0.15, lw=0)
            most = max(most, float(np.nanmax(per_100.to_numpy(), initial=0.0)))
            if i % ncols == 0:
                low.set_ylabel(f"hits per\n{hit_window} steps")
            last = low
        last.set_xlabel("control step")
        last.xaxis.set_tick_params(labelbottom=True)
    if with_hits:
        grid[1, 0].set_ylim(0.0, max(most, 1.0) * 1.08)
    for j in range(len(panels), groups * ncols):
        for r in range(step):
            grid[step * (j // ncols) + r, j % ncols].set_visible(False)
    handles: list[Any] = [
        Line2D([], [], color=_ACTUAL_COLOUR, lw=1.6, label="actual R (the teacher's)"),
        Line2D([], [], color=_INTERNAL_COLOUR, lw=1.6, label="internal R' (the predictor's)"),
    ]
    if with_hits:
        handles.append(
            Line2D(
                [],
                [],
                color=_HIT_COLOUR,
                lw=1.4,
                label=f"hits per {hit_window} steps (count over the last {hit_window})",
            )
        )
    if n_runs > 1:
        handles.append(Patch(color="0.5", alpha=0.3, label="25-75% of seeds"))
    if staged:
        handles.append(Line2D([], [], color="0.6", lw=0.8, ls=":", label="teacher changes"))
    note = f"R, R': trailing mean of {window} steps"
    if n_runs > 1:
        seeds = _seed_counts(counts)
        note += f", {stat} of {seeds}"
        if with_hits:
            note += f"; hits: mean of {seeds}"
    fig.legend(
        handles=handles,
        loc="outside lower center",
        ncols=len(handles) if len(panels) > 1 else 2,
        fontsize=8,
        title=note,
        title_fontsize=8,
        frameon=False,
    )
    what = "Reinforcement and hits over time" if with_hits else "Reinforcement over time"
    _heading(fig, _run_title(what, title, metrics))
    return _finish(fig, path)


def _run_title(what: str, title: str | None, metrics: pd.DataFrame) -> str:
    """``what: title, seeds 0-2``: the figure's heading, naming the runs it shows."""
    parts = [title] if title else []
    seeds = seeds_words(metrics)
    if seeds and not (title and "seed" in title):
        parts.append(seeds)
    return f"{what}: {', '.join(parts)}" if parts else what


def activity_raster(
    g_history: npt.ArrayLike,
    path: PathArg = None,
    *,
    max_steps: int = 2000,
    title: str | None = None,
) -> Figure:
    """Feature activity G over time, steps x features: the paper's "islands" (Discussion).

    ``g_history`` is [steps, n_feat]. The feature axis keeps the network's order, since
    the feature space is one-dimensional and islands are runs of neighbouring features.
    Runs longer than ``max_steps`` are averaged over equal bins of steps.
    """
    g = np.asarray(g_history, dtype=np.float64)
    if g.ndim != 2:
        raise ValueError(f"g_history must be [steps, n_feat], got shape {g.shape}")
    steps, n_feat = g.shape
    binned = _bin_rows(g, max_steps)
    fig = _figure(9.0, 4.5)
    ax = fig.axes[0]
    image = ax.imshow(
        binned.T,
        aspect="auto",
        origin="lower",
        interpolation="nearest",
        cmap="magma",
        extent=(0.0, float(steps), -0.5, n_feat - 0.5),
    )
    per_bin = binned.shape[0] != steps
    fig.colorbar(
        image, ax=ax, label="mean activity G per bin of steps" if per_bin else "activity G"
    )
    ax.set_xlabel("control step")
    ax.set_ylabel("feature detector (its place in the 1-D field)")
    bins = f", steps averaged over bins of {-(-steps // binned.shape[0])}" if per_bin else ""
    ax.set_title(f"bright: a detector active at that step{bins}", fontsize=9)
    heading = "Feature activity over time"
    _heading(fig, f"{heading}: {title}" if title else heading)
    return _finish(fig, path)


def action_frequencies(
    metrics: pd.DataFrame,
    window: int = 100,
    path: PathArg = None,
    *,
    title: str | None = None,
) -> Figure:
    """Share of each action over a trailing ``window`` of steps, stacked to 1.

    Forward actions are blues and reverse ones reds, each named in the legend (``LF:
    left forward``, ...); with several seeds each share is the mean across seeds, and
    with a ``variant`` column there is one panel per variant. ``title`` names the run.
    Complements Figure 8: a converged explorer drives mostly straight forward (SF).
    """
    _require(metrics, ("step", "action"))
    panels = _panels(metrics)
    fig = _figure(4.6 * len(panels) + 2.6, 3.8, ncols=len(panels), sharey=True)
    for ax, (label, sub) in zip(fig.axes, panels, strict=True):
        shares = []
        for a in range(len(ACTION_NAMES)):
            chosen = sub.assign(_chosen=(sub["action"] == a).astype(np.float64))
            per_run = _trailing_mean(_per_run(chosen, "_chosen"), window)
            shares.append(per_run.mean(axis=1))
        steps = shares[0].index.to_numpy()
        ax.stackplot(
            steps,
            *[s.to_numpy() for s in shares],
            colors=_ACTION_COLOURS,
            labels=[f"{n}: {d}" for n, d in zip(ACTION_NAMES, ACTION_LABELS, strict=True)],
            lw=0,
        )
        if len(steps) > 1:
            ax.set_xlim(steps[0], steps[-1])
        ax.set_ylim(0.0, 1.0)
        ax.set_xlabel("control step")
        ax.set_title(variant_title(label) if label else "share of each action", fontsize=10)
    fig.axes[0].set_ylabel(f"share of the last {window} steps")
    counts = [int(_per_run(sub, "action").shape[1]) for _, sub in panels]
    n_runs = max(counts)
    note = f"trailing {window} steps" + (f", mean of {_seed_counts(counts)}" if n_runs > 1 else "")
    handles, labels = fig.axes[-1].get_legend_handles_labels()
    fig.legend(
        handles[::-1],
        labels[::-1],
        loc="outside right center",
        fontsize=8,
        title=f"action ({note})",
        title_fontsize=8,
        frameon=False,
    )
    _heading(fig, _run_title("Actions chosen over time", title, metrics))
    return _finish(fig, path)


def _bin_rows(g: FloatArray, max_rows: int) -> FloatArray:
    """Mean of ``g``'s rows over equal bins so that at most ``max_rows`` remain."""
    if max_rows < 1 or len(g) <= max_rows:
        return g
    size = -(-len(g) // max_rows)
    starts = np.arange(0, len(g), size)
    counts = np.diff(np.append(starts, len(g)))
    means: FloatArray = np.add.reduceat(g, starts, axis=0) / counts[:, None]
    return means


def _seed_counts(counts: list[int]) -> str:
    """``40 seeds``, or ``20-40 seeds (per panel)`` when the panels hold different
    numbers of runs."""
    low, high = min(counts, default=1), max(counts, default=1)
    return f"{high} seeds" if low == high else f"{low}-{high} seeds (per panel)"

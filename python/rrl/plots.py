"""Figures of the paper's experiments (Figures 5-8) drawn from a run's logged metrics.

Every function takes data and returns what it drew: a :class:`matplotlib.figure.Figure`
(saved as a PNG at 100 dpi when ``path`` is given), a :class:`pandas.DataFrame` for the
feature table, or the written file for the animation. Nothing here touches a display:
figures are built with matplotlib's object-oriented API on the Agg canvas, never pyplot.

The data, as the experiment scripts log it:

* ``metrics``: one row per control step with columns ``step``, ``reward`` (the teacher's
  R), ``r_internal`` (R'), ``prediction``, ``action`` (0-5), ``hit``, ``bumper_front``,
  ``bumper_rear``, ``x``, ``y`` (m), ``heading`` (rad, from +x, anticlockwise), the five
  ``sonar_*`` ranges (m), ``stage``, ``episode`` and ``n_winners``. A sweep concatenates
  runs and adds ``seed`` and optionally ``variant``; each (variant, seed) is one run.
* ``state``: a network's state dict (``Network.state()``): ``w_in`` [n_in, n_feat],
  ``w_out`` [n_feat, n_act], ``mask_in``, ``solid`` (R̄) [n_feat], ...
* ``arena``: an :class:`rrl.Arena`, or a list of obstacle dicts with ``kind`` (or
  ``shape``) ``segment`` / ``box`` / ``circle`` and ``layer`` ``floor`` / ``tall`` /
  ``both``; ``bounds`` is ``((xmin, ymin), (xmax, ymax))`` in metres.

>>> import pandas as pd
>>> df = pd.DataFrame({"step": range(4), "reward": [0.8, -1.0, 0.8, 0.8],
...                    "r_internal": [0.0, -0.9, 0.1, 0.2]})
>>> fig = reinforcement_curves(df, window=2)
>>> [line.get_label() for line in fig.axes[0].get_lines()][:2]
['actual R', "internal R'"]
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd
from matplotlib.animation import PillowWriter
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon, Rectangle

__all__ = [
    "ACTION_LABELS",
    "ACTION_NAMES",
    "SONARS",
    "action_frequencies",
    "activity_raster",
    "animate",
    "feature_table",
    "feature_table_markdown",
    "input_names",
    "paths",
    "reinforcement_curves",
    "save_all",
]

ACTION_NAMES = ("LF", "SF", "RF", "LR", "SR", "RR")
"""SPEC 3's actions by index: {Left, Straight, Right} x {Forward, Reverse}."""
ACTION_LABELS = (
    "left forward",
    "straight forward",
    "right forward",
    "left reverse",
    "straight reverse",
    "right reverse",
)
"""The actions' names as the paper's Figure 5 writes them."""
SONARS = ("left", "forward", "right", "up", "rear")
"""The sonars in the input vector's order (SPEC 2)."""

# Forward actions in blues, reverse in reds; the straight one darkest of each.
_ACTION_COLOURS = ("#9ecae1", "#2171b5", "#6baed6", "#fcae91", "#cb181d", "#fb6a4a")
_ACTUAL_COLOUR = "#1f2a44"  # Figure 7: actual R dark, internal R' gray
_INTERNAL_COLOUR = "#8c8c8c"
_HIT_COLOUR = "#d62728"
_DPI = 100
_CAR_LENGTH = 0.45  # m, the rectangle drawn for the car in the animation
_CAR_WIDTH = 0.25  # m
_RANGE_LABELS = ("near-range", "mid-range", "far-range", "max-range")  # centres 0, 1, 2, 3 m
_LAYER_STYLE: dict[str, dict[str, Any]] = {
    "both": {"facecolor": "0.35", "edgecolor": "0.15", "hatch": None, "linestyle": "-"},
    "floor": {"facecolor": "0.6", "edgecolor": "0.3", "hatch": None, "linestyle": "-"},
    "tall": {"facecolor": "0.92", "edgecolor": "0.55", "hatch": "///", "linestyle": "--"},
}
_LAYER_LABEL = {"both": "wall / full height", "floor": "floor level", "tall": "tall only"}

Bounds = tuple[tuple[float, float], tuple[float, float]]
FloatArray = npt.NDArray[np.float64]
PathArg = str | os.PathLike[str] | None


# ----------------------------------------------------------------------------- figures


def reinforcement_curves(
    metrics: pd.DataFrame,
    window: int = 50,
    path: PathArg = None,
    title: str | None = None,
    *,
    stat: str = "median",
) -> Figure:
    """Actual and internal reinforcement over time: the paper's Figures 6 and 7.

    Each run's ``reward`` (actual R, dark) and ``r_internal`` (internal R', gray) are
    smoothed by a trailing mean over ``window`` steps. With several seeds, each curve is
    the per-step ``stat`` (``"median"`` or ``"mean"``) across seeds with its 25-75 %
    band. With a ``variant`` column there is one panel per variant, sharing the y axis.
    In a single run, dotted vertical lines mark where ``stage`` changes.
    """
    if stat not in ("median", "mean"):
        raise ValueError(f"stat must be 'median' or 'mean', got {stat!r}")
    _require(metrics, ("step", "reward"))
    panels = _panels(metrics)
    fig = _figure(5.0 * len(panels) + 1.0, 3.6, ncols=len(panels), sharey=True)
    curves = [
        ("reward", "actual R", _ACTUAL_COLOUR),
        ("r_internal", "internal R'", _INTERNAL_COLOUR),
    ]
    for ax, (label, sub) in zip(fig.axes, panels, strict=True):
        n_runs = 1
        for column, name, colour in curves:
            if column not in sub:
                continue
            smooth = _trailing_mean(_per_run(sub, column), window)
            n_runs = smooth.shape[1]
            centre = smooth.median(axis=1) if stat == "median" else smooth.mean(axis=1)
            ax.plot(smooth.index, centre, color=colour, lw=1.6, label=name)
            if n_runs > 1:
                lo, hi = smooth.quantile(0.25, axis=1), smooth.quantile(0.75, axis=1)
                ax.fill_between(smooth.index, lo, hi, color=colour, alpha=0.2, lw=0)
        if n_runs == 1:
            for step in _stage_changes(sub):
                ax.axvline(step, color="0.6", lw=0.8, ls=":")
        ax.axhline(0.0, color="0.75", lw=0.8, zorder=0)
        ax.set_xlabel("step")
        spread = f", {stat} and IQR of {n_runs} seeds" if n_runs > 1 else ""
        ax.set_title(label if label else f"trailing mean of {window} steps{spread}", fontsize=10)
        if label:
            ax.text(
                0.99,
                0.02,
                f"window {window}{spread}",
                transform=ax.transAxes,
                ha="right",
                va="bottom",
                fontsize=8,
                color="0.4",
            )
    fig.axes[0].set_ylabel("reinforcement")
    fig.axes[0].legend(loc="lower right" if len(panels) == 1 else "best", fontsize=8)
    if title:
        fig.suptitle(title)
    return _finish(fig, path)


def paths(
    metrics: pd.DataFrame,
    arena: Any,
    bounds: Bounds | None = None,
    first: int = 100,
    last: int = 100,
    path: PathArg = None,
    *,
    seed: int | None = None,
    variant: str | None = None,
    title: str | None = None,
) -> Figure:
    """The car's path before and after learning: the paper's Figure 8 (A and B).

    Two panels: the (x, y) path during the ``first`` and the ``last`` steps of one run
    (``seed``/``variant``, default the first run logged), with hits as red crosses,
    the start as a circle and the end as a square. The line breaks where ``episode``
    changes (the car was put back at a start). Obstacles are drawn by layer: walls and
    full-height ones dark, floor-level ones gray, tall-only ones (seen by the up sonar
    only) light and hatched. ``bounds`` defaults to the arena's, else the path's extent.
    """
    run = _one_run(metrics, seed, variant)
    _require(run, ("x", "y"))
    obstacles, bounds = _arena(arena, bounds, run)
    fig = _figure(10.5, 4.6, ncols=2, sharex=True, sharey=True)
    parts = [("A", "first", run.head(first)), ("B", "last", run.tail(last))]
    for ax, (letter, which, part) in zip(fig.axes, parts, strict=True):
        _draw_arena(ax, obstacles, bounds)
        xs, ys = _broken_path(part)
        ax.plot(xs, ys, color=_ACTUAL_COLOUR, lw=1.1)
        if len(part):
            ax.plot(part["x"].iloc[0], part["y"].iloc[0], "o", color="#2ca02c", ms=6)
            ax.plot(part["x"].iloc[-1], part["y"].iloc[-1], "s", color=_ACTUAL_COLOUR, ms=5)
        hits = part[_hits(part)]
        ax.plot(hits["x"], hits["y"], "x", color=_HIT_COLOUR, ms=7, mew=2)
        ax.set_title(f"{letter}: {which} {len(part)} steps ({len(hits)} hits)", fontsize=10)
        ax.set_xlabel("x (m)")
    fig.axes[0].set_ylabel("y (m)")
    handles = _legend_handles(obstacles)
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), fontsize=8)
    if title:
        fig.suptitle(title)
    return _finish(fig, path)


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
    fig = _figure(9.0, 4.2)
    ax = fig.axes[0]
    image = ax.imshow(
        binned.T,
        aspect="auto",
        origin="lower",
        interpolation="nearest",
        cmap="magma",
        extent=(0.0, float(steps), -0.5, n_feat - 0.5),
    )
    fig.colorbar(image, ax=ax, label="G" if binned.shape[0] == steps else "mean G per bin")
    ax.set_xlabel("step")
    ax.set_ylabel("feature detector")
    ax.set_title(title or "feature activity G", fontsize=10)
    return _finish(fig, path)


def action_frequencies(
    metrics: pd.DataFrame,
    window: int = 100,
    path: PathArg = None,
    *,
    title: str | None = None,
) -> Figure:
    """Share of each action over a trailing ``window`` of steps, stacked to 1.

    Forward actions are blues and reverse ones reds; with several seeds each share is
    the mean across seeds, and with a ``variant`` column there is one panel per variant.
    Complements Figure 8: a converged explorer drives mostly straight forward (SF).
    """
    _require(metrics, ("step", "action"))
    panels = _panels(metrics)
    fig = _figure(5.0 * len(panels) + 1.5, 3.6, ncols=len(panels), sharey=True)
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
            labels=ACTION_NAMES,
            lw=0,
        )
        if len(steps) > 1:
            ax.set_xlim(steps[0], steps[-1])
        ax.set_ylim(0.0, 1.0)
        ax.set_xlabel("step")
        ax.set_title(label or f"action shares, trailing {window} steps", fontsize=10)
    fig.axes[0].set_ylabel("fraction of steps")
    fig.axes[-1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, reverse=True)
    if title:
        fig.suptitle(title)
    return _finish(fig, path)


def animate(
    metrics: pd.DataFrame,
    arena: Any,
    bounds: Bounds | None,
    path: str | os.PathLike[str],
    every: int = 1,
    fps: int = 10,
    tail: int = 30,
    *,
    seed: int | None = None,
    variant: str | None = None,
    start: int = 0,
    stop: int | None = None,
    dpi: int = 80,
) -> Path:
    """An animated GIF of one run: the car moving in its arena (a moving Figure 8).

    One frame per ``every`` rows of rows ``start:stop`` of one run. The car is a
    0.45 x 0.25 m rectangle at (x, y, heading) with its front edge dark (red while the
    front bumper touches; likewise the rear edge); a trail of the last ``tail`` steps
    fades out; on a hit the car flashes red and leaves a faint red cross. Writes with
    matplotlib's ``PillowWriter`` and returns ``path``. About 20 ms a frame at 80 dpi.
    """
    if every < 1 or fps < 1 or tail < 0:
        raise ValueError("every and fps must be >= 1 and tail >= 0")
    run = _one_run(metrics, seed, variant).iloc[start:stop].reset_index(drop=True)
    _require(run, ("x", "y", "heading"))
    if run.empty:
        raise ValueError("no rows to animate")
    obstacles, bounds = _arena(arena, bounds, run)
    (x0, y0), (x1, y1) = bounds
    height = 5.0 * max(y1 - y0, 0.1) / max(x1 - x0, 0.1)
    fig = Figure(figsize=(5.0, min(max(height, 2.5), 8.0) + 0.4))
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.04, 0.02, 0.92, 0.88))
    _draw_arena(ax, obstacles, bounds)
    ax.set_xticks([])
    ax.set_yticks([])

    xy = run[["x", "y"]].to_numpy(dtype=np.float64)
    heading = run["heading"].to_numpy(dtype=np.float64)
    hit = _hits(run).to_numpy()
    front = _bool_column(run, "bumper_front")
    rear = _bool_column(run, "bumper_rear")
    episode = run["episode"].to_numpy() if "episode" in run else np.zeros(len(run), dtype=int)
    steps = run["step"].to_numpy() if "step" in run else np.arange(len(run))
    actions = run["action"].to_numpy() if "action" in run else None

    trail = LineCollection([], linewidths=1.5, zorder=3)
    ax.add_collection(trail)
    (old_hits,) = ax.plot([], [], "x", color=_HIT_COLOUR, alpha=0.35, ms=5, zorder=3)
    body = Polygon(np.zeros((4, 2)), closed=True, zorder=5, ec="black", lw=0.8)
    ax.add_patch(body)
    (front_edge,) = ax.plot([], [], lw=3, zorder=6, solid_capstyle="butt")
    (rear_edge,) = ax.plot([], [], lw=3, zorder=6, solid_capstyle="butt")
    label = ax.set_title("", fontsize=9, family="monospace")

    writer = PillowWriter(fps=fps)
    with writer.saving(fig, os.fspath(path), dpi):
        for i in range(0, len(run), every):
            lo = max(0, i - tail)
            segments = np.stack([xy[lo:i], xy[lo + 1 : i + 1]], axis=1)
            same = episode[lo:i] == episode[lo + 1 : i + 1]
            fade = np.linspace(0.05, 0.9, len(segments))[same]
            trail.set_segments(list(segments[same]))
            trail.set_color([(0.12, 0.16, 0.27, a) for a in fade])
            past = hit[: i + 1]
            old_hits.set_data(xy[: i + 1][past, 0], xy[: i + 1][past, 1])
            corners = _rectangle(xy[i], heading[i], _CAR_LENGTH, _CAR_WIDTH)
            body.set_xy(corners)
            body.set_facecolor(_HIT_COLOUR if hit[i] else "#f2c94c")
            front_edge.set_data(corners[[0, 1], 0], corners[[0, 1], 1])
            front_edge.set_color(_HIT_COLOUR if front[i] else "black")
            rear_edge.set_data(corners[[2, 3], 0], corners[[2, 3], 1])
            rear_edge.set_color(_HIT_COLOUR if rear[i] else "0.4")
            act = f"  {ACTION_NAMES[int(actions[i])]}" if actions is not None else ""
            label.set_text(f"step {int(steps[i]):>5}{act}{'  HIT' if hit[i] else ''}")
            writer.grab_frame()
    return Path(path)


# ----------------------------------------------------------------------------- Figure 5


def input_names(units_per_sonar: int = 4, d_max: float = 3.0) -> list[str]:
    """Names of the network's inputs under SPEC 2's coding, for the paper's Figure 5.

    Two bumpers, then ``units_per_sonar`` Gaussian units per sonar with centres
    ``k * d_max / (K - 1)``. With K = 4 and d_max = 3 m the units are named as the paper
    names them ("mid-range left sonar"; the 3 m unit, which also fires when there is no
    echo, is "max-range"); otherwise by centre ("forward sonar ≈1.5 m").

    >>> names = input_names()
    >>> len(names), names[0], names[3], names[21]
    (22, 'front bumper', 'mid-range left sonar', 'max-range rear sonar')
    >>> input_names(7)[2 + 3]
    'left sonar ≈1.5 m'
    """
    if units_per_sonar < 2:
        raise ValueError(f"units_per_sonar must be >= 2, got {units_per_sonar}")
    if not d_max > 0:
        raise ValueError(f"d_max must be > 0, got {d_max}")
    centres = [k * d_max / (units_per_sonar - 1) for k in range(units_per_sonar)]
    by_range = units_per_sonar == len(_RANGE_LABELS) and np.allclose(centres, [0, 1, 2, 3])
    names = ["front bumper", "rear bumper"]
    for sonar in SONARS:
        for k, centre in enumerate(centres):
            if by_range:
                names.append(f"{_RANGE_LABELS[k]} {sonar} sonar")
            else:
                names.append(f"{sonar} sonar ≈{_metres(centre)} m")
    return names


def feature_table(
    state: Mapping[str, Any],
    n: int = 5,
    names: Sequence[str] | None = None,
    *,
    input_factor: float = 1.5,
    max_inputs: int = 4,
    min_action_weight: float = 0.3,
) -> pd.DataFrame:
    """The most used feature detectors and the actions they vote for: the paper's Figure 5.

    Features are ranked by ``solid`` (R̄, their accumulated positive participation), or,
    when that is all zero (an untrained network), by how concentrated their weights are
    (sum of squared W times sum of squared W'); ``df.attrs["ranked_by"]`` says which.
    For each of the top ``n``: the inputs whose W weight is at least ``input_factor``
    times the uniform share of its connected inputs (at most ``max_inputs``, strongest
    first; the top 3 when none stands out), and the actions whose W' weight is at least
    ``min_action_weight`` (else the strongest one). ``names`` default to
    :func:`input_names` for the state's input count.

    Columns: ``rank``, ``feature`` (index), ``solid``, ``inputs`` and ``input_weights``
    (tuples), ``actions`` (tuple of ``ACTION_NAMES``) and ``action_weights``.
    """
    w_in = np.asarray(state["w_in"], dtype=np.float64)
    w_out = np.asarray(state["w_out"], dtype=np.float64)
    n_in, n_feat = w_in.shape
    if w_out.shape[0] != n_feat:
        raise ValueError(f"w_out has {w_out.shape[0]} rows, w_in {n_feat} columns")
    if names is None:
        names = _default_names(n_in)
    if len(names) != n_in:
        raise ValueError(f"{len(names)} input names for {n_in} inputs")
    mask = state.get("mask_in")
    connected = (np.asarray(mask) != 0) if mask is not None else np.ones_like(w_in, dtype=bool)
    solid = np.asarray(state.get("solid", np.zeros(n_feat)), dtype=np.float64)
    if np.any(solid > 0):
        score, ranked_by = solid, "solid"
    else:
        score = np.sum(w_in**2, axis=0) * np.sum(w_out**2, axis=1)
        ranked_by = "concentration"
    order = np.argsort(-score, kind="stable")[: max(0, n)]

    rows = []
    for rank, j in enumerate(order, start=1):
        column = np.where(connected[:, j], w_in[:, j], 0.0)
        share = 1.0 / max(int(connected[:, j].sum()), 1)
        strongest = np.argsort(-column, kind="stable")
        inputs = [i for i in strongest if column[i] >= input_factor * share][:max_inputs]
        if not inputs:
            inputs = [i for i in strongest[:3] if column[i] > 0]
        votes = np.argsort(-w_out[j], kind="stable")
        acts = [a for a in votes if w_out[j, a] >= min_action_weight] or [votes[0]]
        rows.append(
            {
                "rank": rank,
                "feature": int(j),
                "solid": float(solid[j]),
                "inputs": tuple(names[i] for i in inputs),
                "input_weights": tuple(round(float(column[i]), 3) for i in inputs),
                "actions": tuple(_action_name(a, w_out.shape[1]) for a in acts),
                "action_weights": tuple(round(float(w_out[j, a]), 3) for a in acts),
            }
        )
    columns = ["rank", "feature", "solid", "inputs", "input_weights", "actions", "action_weights"]
    df = pd.DataFrame(rows, columns=columns)
    df.attrs["ranked_by"] = ranked_by
    return df


def feature_table_markdown(df: pd.DataFrame) -> str:
    """:func:`feature_table`'s result as a Markdown table laid out like the paper's Figure 5.

    One row per feature: its index, R̄, the sensory inputs with their W weights, and the
    supported actions with their W' weights.
    """
    lines = [
        "| # | feature | R̄ | sensory inputs (W) | supported actions (W') |",
        "|---:|---:|---:|---|---|",
    ]
    for row in df.itertuples(index=False):
        inputs = "<br>".join(
            f"{name} ({w:.2f})" for name, w in zip(row.inputs, row.input_weights, strict=True)
        )
        actions = "<br>".join(
            f"{_action_label(name)} ({w:.2f})"
            for name, w in zip(row.actions, row.action_weights, strict=True)
        )
        lines.append(f"| {row.rank} | {row.feature} | {row.solid:.3g} | {inputs} | {actions} |")
    ranked_by = df.attrs.get("ranked_by")
    if ranked_by == "concentration":
        lines.append("")
        lines.append("_R̄ is zero everywhere: features ranked by weight concentration._")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------------- all at once


def save_all(
    metrics: pd.DataFrame,
    state: Mapping[str, Any] | None,
    arena: Any,
    bounds: Bounds | None,
    out_dir: str | os.PathLike[str],
    g_history: npt.ArrayLike | None = None,
    *,
    gif: bool = False,
    window: int = 50,
    max_frames: int = 200,
) -> dict[str, Path]:
    """Write every figure of a run (or sweep) into ``out_dir`` and return the files by key.

    ``reinforcement.png`` (Figures 6/7), ``paths.png`` (Figure 8, first run),
    ``actions.png``, ``activity.png`` (when ``g_history`` is given), ``features.md``
    (Figure 5, when ``state`` is given) and, with ``gif=True``, ``animation.gif`` of the
    first run at most ``max_frames`` frames long. Keys are the file stems.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}

    def keep(name: str) -> Path:
        written[Path(name).stem] = out / name
        return out / name

    reinforcement_curves(metrics, window=window, path=keep("reinforcement.png"))
    paths(metrics, arena, bounds, path=keep("paths.png"))
    action_frequencies(metrics, window=max(window, 100), path=keep("actions.png"))
    if g_history is not None:
        activity_raster(g_history, path=keep("activity.png"))
    if state is not None:
        keep("features.md").write_text(feature_table_markdown(feature_table(state)))
    if gif:
        n_rows = len(_one_run(metrics, None, None))
        every = max(1, -(-n_rows // max(max_frames, 1)))
        animate(metrics, arena, bounds, keep("animation.gif"), every=every)
    return written


# ----------------------------------------------------------------------------- helpers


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


def _broken_path(run: pd.DataFrame) -> tuple[FloatArray, FloatArray]:
    """x and y with a NaN wherever ``episode`` changes, so the line does not jump."""
    x = run["x"].to_numpy(dtype=np.float64)
    y = run["y"].to_numpy(dtype=np.float64)
    if "episode" not in run or len(run) < 2:
        return x, y
    cuts = np.flatnonzero(np.diff(run["episode"].to_numpy()) != 0) + 1
    return np.insert(x, cuts, np.nan), np.insert(y, cuts, np.nan)


def _bin_rows(g: FloatArray, max_rows: int) -> FloatArray:
    """Mean of ``g``'s rows over equal bins so that at most ``max_rows`` remain."""
    if max_rows < 1 or len(g) <= max_rows:
        return g
    size = -(-len(g) // max_rows)
    starts = np.arange(0, len(g), size)
    counts = np.diff(np.append(starts, len(g)))
    means: FloatArray = np.add.reduceat(g, starts, axis=0) / counts[:, None]
    return means


def _metres(value: float) -> str:
    return f"{value:.2f}".rstrip("0").rstrip(".")


def _default_names(n_in: int) -> list[str]:
    if n_in > 2 and (n_in - 2) % len(SONARS) == 0 and (n_in - 2) // len(SONARS) >= 2:
        return input_names((n_in - 2) // len(SONARS))
    return [f"input {i}" for i in range(n_in)]


def _action_name(a: int, n_act: int) -> str:
    return ACTION_NAMES[a] if n_act == len(ACTION_NAMES) else f"action {a}"


def _action_label(name: str) -> str:
    if name in ACTION_NAMES:
        return f"{name} {ACTION_LABELS[ACTION_NAMES.index(name)]}"
    return name


# ----------------------------------------------------------------------------- the arena


def _arena(
    arena: Any, bounds: Bounds | None, run: pd.DataFrame
) -> tuple[list[Mapping[str, Any]], Bounds]:
    """Obstacles as dicts and the bounds: given, else the arena's, else the run's extent."""
    if arena is None:
        obstacles: list[Mapping[str, Any]] = []
    elif callable(getattr(arena, "obstacles", None)):
        obstacles = list(arena.obstacles())
    elif isinstance(arena, Mapping):
        obstacles = list(arena.get("obstacles", []))
    else:
        obstacles = list(arena)
    if bounds is None and arena is not None:
        own = arena.get("bounds") if isinstance(arena, Mapping) else getattr(arena, "bounds", None)
        if own is not None:
            bounds = _as_bounds(own)
    if bounds is None:
        x, y = run["x"].to_numpy(dtype=np.float64), run["y"].to_numpy(dtype=np.float64)
        bounds = (
            (float(np.nanmin(x)) - 0.5, float(np.nanmin(y)) - 0.5),
            (float(np.nanmax(x)) + 0.5, float(np.nanmax(y)) + 0.5),
        )
    return obstacles, _as_bounds(bounds)


def _as_bounds(bounds: Any) -> Bounds:
    (x0, y0), (x1, y1) = bounds
    return (float(x0), float(y0)), (float(x1), float(y1))


def _rectangle(centre: npt.ArrayLike, angle: float, length: float, width: float) -> FloatArray:
    """Corners front-left, front-right, rear-right, rear-left of a rotated rectangle."""
    local = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]], dtype=np.float64)
    local *= (length / 2.0, width / 2.0)
    c, s = np.cos(angle), np.sin(angle)
    corners: FloatArray = local @ np.array([[c, s], [-s, c]]) + np.asarray(centre)
    return corners


def _draw_arena(ax: Axes, obstacles: Sequence[Mapping[str, Any]], bounds: Bounds) -> None:
    """Draw the obstacles by layer, the bounds dotted, and fix the limits with equal axes."""
    (x0, y0), (x1, y1) = bounds
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="0.7", ls=":", lw=0.8))
    for obstacle in obstacles:
        layer = str(obstacle.get("layer", "both"))
        style = _LAYER_STYLE.get(layer, _LAYER_STYLE["both"])
        kind = obstacle.get("kind", obstacle.get("shape"))
        patch_style = {k: style[k] for k in ("facecolor", "edgecolor", "hatch")}
        if kind == "segment":
            (ax_, ay), (bx, by) = obstacle["a"], obstacle["b"]
            ax.plot(
                [ax_, bx],
                [ay, by],
                color=style["edgecolor"],
                lw=2.5,
                ls=style["linestyle"],
                solid_capstyle="round",
                zorder=2,
            )
        elif kind == "box":
            hx, hy = obstacle["half_extents"]
            corners = _rectangle(
                obstacle["center"],
                float(obstacle.get("rotation", 0.0)),
                2.0 * float(hx),
                2.0 * float(hy),
            )
            ax.add_patch(Polygon(corners, closed=True, lw=0.8, zorder=2, **patch_style))
        elif kind == "circle":
            radius = max(float(obstacle["radius"]), 0.03)  # table legs stay visible
            ax.add_patch(Circle(tuple(obstacle["center"]), radius, lw=0.8, zorder=2, **patch_style))
        elif kind == "polygon" and "points" in obstacle:
            ax.add_patch(
                Polygon(
                    np.asarray(obstacle["points"]), closed=True, lw=0.8, zorder=2, **patch_style
                )
            )
    margin = 0.05 * max(x1 - x0, y1 - y0)
    ax.set_xlim(x0 - margin, x1 + margin)
    ax.set_ylim(y0 - margin, y1 + margin)
    ax.set_aspect("equal", adjustable="box")


def _legend_handles(obstacles: Sequence[Mapping[str, Any]]) -> list[Any]:
    """Legend entries for the path markers and the obstacle layers present."""
    handles: list[Any] = [
        Line2D([], [], color=_ACTUAL_COLOUR, lw=1.1, label="path"),
        Line2D([], [], ls="", marker="x", color=_HIT_COLOUR, mew=2, label="hit"),
    ]
    layers = {str(o.get("layer", "both")) for o in obstacles if o.get("kind", o.get("shape"))}
    for layer in ("both", "floor", "tall"):
        if layer in layers:
            style = _LAYER_STYLE[layer]
            handles.append(
                Patch(
                    facecolor=style["facecolor"],
                    edgecolor=style["edgecolor"],
                    hatch=style["hatch"],
                    label=_LAYER_LABEL[layer],
                )
            )
    return handles

"""The car moving in its arena: the paths of Figure 8 and the animated GIF."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.animation import PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon

from ._arena import _arena, _draw_arena, _legend_handles, _rectangle
from ._common import (
    _ACTUAL_COLOUR,
    _HIT_COLOUR,
    ACTION_LABELS,
    ACTION_NAMES,
    Bounds,
    FloatArray,
    PathArg,
    _bool_column,
    _figure,
    _finish,
    _heading,
    _hits,
    _one_run,
    _require,
    seeds_words,
)

_START_COLOUR = "#2ca02c"
_REVERSE_COLOUR = "#ff7f0e"
_CAR_LENGTH = 0.45  # m, the rectangle drawn for the car in the animation
_CAR_WIDTH = 0.25  # m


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
    the moves driven in reverse in orange, the start as a green circle and the end as a
    dark square, each in the legend. The line breaks where ``episode``
    changes (the car was put back at a start). Obstacles are drawn by layer: walls and
    full-height ones dark, floor-level ones gray, tall-only ones (seen by the up sonar
    only) light and hatched; an arena of walls alone says ``wall``. ``bounds`` defaults
    to the arena's, else the path's extent. ``title`` names the run (experiment,
    preset); the seed is added from the metrics.
    """
    run = _one_run(metrics, seed, variant)
    _require(run, ("x", "y"))
    obstacles, bounds = _arena(arena, bounds, run)
    behaviour = _behaviour(run, arena)
    (x0, y0), (x1, y1) = bounds
    aspect = min(max((y1 - y0) / max(x1 - x0, 0.1), 0.3), 2.0)
    fig = _figure(10.5, 4.9 * aspect + 2.3, ncols=2, sharex=True, sharey=True)
    parts = [("A", "first", run.head(first)), ("B", "last", run.tail(last))]
    reversing = "action" in run
    for ax, (letter, which, part) in zip(fig.axes, parts, strict=True):
        _draw_arena(ax, obstacles, bounds)
        xs, ys = _broken_path(part)
        ax.plot(xs, ys, color=_ACTUAL_COLOUR, lw=1.1)
        if reversing:
            ax.add_collection(
                LineCollection(_reverse_segments(part), colors=_REVERSE_COLOUR, lw=1.6, zorder=3)
            )
        if len(part):
            ax.plot(part["x"].iloc[0], part["y"].iloc[0], "o", color=_START_COLOUR, ms=6)
            ax.plot(part["x"].iloc[-1], part["y"].iloc[-1], "s", color=_ACTUAL_COLOUR, ms=5)
        hits = part[_hits(part)]
        ax.plot(hits["x"], hits["y"], "x", color=_HIT_COLOUR, ms=7, mew=2)
        span = ""
        if len(part) and "step" in part:
            span = f", steps {int(part['step'].iloc[0])}-{int(part['step'].iloc[-1])}"
        head = f"{letter}: {which} {len(part)} steps{span} ({len(hits)} hits)"
        ax.set_title(head + (behaviour if letter == "B" else ""), fontsize=10)
        ax.set_xlabel("x (m)")
    fig.axes[0].set_ylabel("y (m)")
    markers = [
        Line2D([], [], ls="", marker="o", color=_START_COLOUR, ms=6, label="start of the steps"),
        Line2D([], [], ls="", marker="s", color=_ACTUAL_COLOUR, ms=5, label="end of the steps"),
    ]
    if reversing:
        markers.append(
            Line2D([], [], color=_REVERSE_COLOUR, lw=1.6, label="a reverse move (LR, SR, RR)")
        )
    handles = _legend_handles(obstacles, markers)
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 3), fontsize=8)
    names = seeds_words(run)
    heading = "The car's path before and after learning"
    _heading(
        fig, heading + (f": {', '.join(p for p in (title, names) if p)}" if title or names else "")
    )
    return _finish(fig, path)


def _reverse_segments(part: pd.DataFrame) -> list[FloatArray]:
    """The stretch of path each reverse move (actions 3-5) drove: from the position
    before the step to the one after it, within an episode."""
    xy = part[["x", "y"]].to_numpy(dtype=np.float64)
    if len(xy) < 2:
        return []
    back = part["action"].to_numpy()[1:] >= 3
    if "episode" in part:
        back &= np.diff(part["episode"].to_numpy()) == 0
    return [np.stack([xy[i], xy[i + 1]]) for i in np.flatnonzero(back)]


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
    title: str | None = None,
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
    fig_height = min(max(height, 2.5), 8.0) + 0.8
    fig = Figure(figsize=(5.0, fig_height))
    FigureCanvasAgg(fig)
    top = 0.45 / fig_height  # the heading and its key; the step line goes under them
    ax = fig.add_axes((0.04, 0.02, 0.92, 0.95 - top - 0.3 / fig_height))
    ax.set_anchor("N")  # under the heading, whatever the arena's shape
    seeds = seeds_words(run)
    heading = "The car learning" + (
        f": {', '.join(p for p in (title, seeds) if p)}" if title or seeds else ""
    )
    fig.text(0.5, 0.995, heading, ha="center", va="top", fontsize=8)
    fig.text(
        0.5,
        0.995 - 0.2 / fig_height,
        "yellow: the car, its front edge black (red on contact); red: a hit; line: the last steps",
        ha="center",
        va="top",
        fontsize=7,
        color="0.3",
    )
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
            act = ""
            if actions is not None:
                a = int(actions[i])
                act = f"  {ACTION_NAMES[a]} ({ACTION_LABELS[a]})"
            label.set_text(f"step {int(steps[i]):>5}{act}{'  HIT' if hit[i] else ''}")
            writer.grab_frame()
    return Path(path)


def _behaviour(run: pd.DataFrame, arena: Any) -> str:
    """What the car did at the end of the run, as a second title line for panel B: the
    coverage and distance of the last 500 steps, the rocking index of the last 200 and
    the longest run of hits (measured when ``arena`` is an ``rrl.Arena``)."""
    if not callable(getattr(arena, "free_cells", None)):
        return ""
    from .. import analysis

    cover = analysis.coverage(run, arena)
    moved = analysis.distance_travelled(run, last=500)
    rock = analysis.rocking_index(run)
    streak = analysis.longest_hit_streak(run)
    return (
        f"\nlast 500: {100 * cover:.0f}% of the floor, {moved:.0f} m; "
        f"rocking {100 * rock:.0f}%; hits in a row {streak}"
    )


def _broken_path(run: pd.DataFrame) -> tuple[FloatArray, FloatArray]:
    """x and y with a NaN wherever ``episode`` changes, so the line does not jump."""
    x = run["x"].to_numpy(dtype=np.float64)
    y = run["y"].to_numpy(dtype=np.float64)
    if "episode" not in run or len(run) < 2:
        return x, y
    cuts = np.flatnonzero(np.diff(run["episode"].to_numpy()) != 0) + 1
    return np.insert(x, cuts, np.nan), np.insert(y, cuts, np.nan)

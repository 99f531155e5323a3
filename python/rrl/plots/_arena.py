"""The arena as the figures draw it: obstacles by layer, the bounds, and the legend."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch, Polygon, Rectangle

from ..errors import InvalidArena
from ._common import _ACTUAL_COLOUR, _HIT_COLOUR, Bounds, FloatArray

_LAYER_STYLE: dict[str, dict[str, Any]] = {
    "both": {"facecolor": "0.35", "edgecolor": "0.15", "hatch": None, "linestyle": "-"},
    "floor": {"facecolor": "0.6", "edgecolor": "0.3", "hatch": None, "linestyle": "-"},
    "tall": {"facecolor": "0.92", "edgecolor": "0.55", "hatch": "///", "linestyle": "--"},
}
_LAYER_LABEL = {
    "both": "wall or full-height obstacle (bumpers and every sonar meet it)",
    "floor": "low obstacle (bumpers and low sonars meet it; the up sonar does not)",
    "tall": "overhang, e.g. a table top (only the up sonar sees it; the car drives under)",
}
_WALLS_ONLY = "wall"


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


def draw_arena(ax: Axes, arena: Any, bounds: Bounds | None = None) -> None:
    """Draw an arena (an :class:`rrl.Arena`, a dict with ``obstacles`` and ``bounds``, or
    a list of obstacle dicts with ``bounds`` given) on ``ax``: obstacles by layer, the
    bounds dotted, equal axes."""
    if bounds is None and not (
        (isinstance(arena, Mapping) and "bounds" in arena) or hasattr(arena, "bounds")
    ):
        raise InvalidArena("draw_arena: a list of obstacles needs its bounds (bounds=...)")
    obstacles, limits = _arena(arena, bounds, pd.DataFrame())
    _draw_arena(ax, obstacles, limits)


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


def _legend_handles(
    obstacles: Sequence[Mapping[str, Any]], markers: Sequence[Any] = ()
) -> list[Any]:
    """Legend entries for the path, ``markers`` (the figure's own: start, end, ...), the
    hits and the obstacle layers present; an arena of walls alone says ``wall``."""
    handles: list[Any] = [
        Line2D([], [], color=_ACTUAL_COLOUR, lw=1.1, label="path"),
        *markers,
        Line2D([], [], ls="", marker="x", color=_HIT_COLOUR, mew=2, label="hit (bumper touching)"),
    ]
    kinds = [(str(o.get("layer", "both")), o.get("kind", o.get("shape"))) for o in obstacles]
    layers = {layer for layer, kind in kinds if kind}
    walls_only = all(kind == "segment" for layer, kind in kinds if layer == "both")
    for layer in ("both", "floor", "tall"):
        if layer in layers:
            style = _LAYER_STYLE[layer]
            if walls_only and layer == "both":
                handles.append(Line2D([], [], color=style["edgecolor"], lw=2.5, label=_WALLS_ONLY))
                continue
            handles.append(
                Patch(
                    facecolor=style["facecolor"],
                    edgecolor=style["edgecolor"],
                    hatch=style["hatch"],
                    label=_LAYER_LABEL[layer],
                )
            )
    return handles

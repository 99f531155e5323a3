"""The live view's artists: the car's outline, the sonar cones and echo arcs, the
learning curve's lines, and their colours (:class:`rrl.live.LiveView` places them)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon, Wedge

from .._rrl import SONAR_NAMES

__all__ = ["CarArtists", "car_outline"]

_CAR_COLOUR = "#2b4c7e"
_HIT_COLOUR = "#d62728"
_BUMPER_IDLE = "0.7"
_BUMPER_LIT = "#ff1f1f"
_CONE_ALPHA = {True: 0.24, False: 0.07}  # heard an echo / read d_max (no echo)
_SONAR_COLOURS = ("#4e79a7", "#f28e2b", "#59a14f", "#b07aa1", "#76b7b2")
_TRAIL_COLOUR = "#1f2a44"


def _to_world(points: npt.ArrayLike, x: float, y: float, heading: float) -> npt.NDArray[np.float64]:
    c, s = math.cos(heading), math.sin(heading)
    p = np.asarray(points, dtype=np.float64)
    out: npt.NDArray[np.float64] = p @ np.array([[c, s], [-s, c]]) + (x, y)
    return out


def car_outline(length: float, width: float) -> npt.NDArray[np.float64]:
    """The car's corners in its own frame: front-left, front-right, rear-right, rear-left."""
    hl, hw = length / 2.0, width / 2.0
    return np.array([[hl, hw], [hl, -hw], [-hl, -hw], [-hl, hw]], dtype=np.float64)


def _sonar_wedges(ax: Any, sonars: Sequence[Mapping[str, Any]]) -> tuple[list[Wedge], list[Wedge]]:
    """Each sonar's cone (out to ``d_max`` until a reading comes) and its echo arc
    (hidden until it hears one); the ``up`` sonar's (tall layer) cone is dashed."""
    cones: list[Wedge] = []
    echoes: list[Wedge] = []
    for i, (name, sc) in enumerate(zip(SONAR_NAMES, sonars, strict=True)):
        colour = _SONAR_COLOURS[i % len(_SONAR_COLOURS)]
        dashed = sc.get("layer") == "tall"
        cone = Wedge(
            (0.0, 0.0),
            float(sc["d_max"]),
            0.0,
            1.0,
            fc=colour,
            ec=colour,
            alpha=0.18,
            lw=0.8,
            ls="--" if dashed else "-",
            zorder=4,
            label=f"sonar {name}",
        )
        echo = Wedge(
            (0.0, 0.0), 1.0, 0.0, 1.0, width=0.05, fc=colour, ec="none", alpha=0.95, zorder=5
        )
        echo.set_visible(False)
        ax.add_patch(cone)
        ax.add_patch(echo)
        cones.append(cone)
        echoes.append(echo)
    return cones, echoes


def _curve_lines(
    ax: Any, ax_hits: Any, block: int, steps: int | None
) -> tuple[Line2D, Line2D, Line2D, Line2D]:
    """The learning curve's axes and lines: mean R and hits per ``block`` steps, and the
    block under way as far as it has come (open markers, joined to the curve)."""
    (reward,) = ax.plot(
        [], [], color=_TRAIL_COLOUR, marker=".", lw=1.4, label=f"mean R per {block} steps"
    )
    (hits,) = ax_hits.plot(
        [], [], color=_HIT_COLOUR, marker=".", lw=1.0, label=f"hits per {block} steps"
    )
    (reward_partial,) = ax.plot([], [], color=_TRAIL_COLOUR, marker="o", mfc="none", ls=":", lw=1.0)
    (hits_partial,) = ax_hits.plot(
        [], [], color=_HIT_COLOUR, marker="o", mfc="none", ls=":", lw=0.8
    )
    ax.set_title(f"learning curve: mean R and hits per {block} steps")
    ax.set_xlabel("step")
    ax.set_ylabel("mean R")
    ax_hits.set_ylabel("hits", color=_HIT_COLOUR)
    ax.set_ylim(-1.05, 1.05)
    ax_hits.set_ylim(0, 10)
    ax.set_xlim(0, steps if steps else 10 * block)
    ax.axhline(0.0, color="0.8", lw=0.6)
    ax.legend(handles=[reward, hits], loc="lower right", fontsize=7)
    return reward, hits, reward_partial, hits_partial


class CarArtists:
    """The car on the arena's axes: its body with a nose mark, its bumpers (grey, red
    while pressed) and each sonar's cone and echo arc; :meth:`place` moves them all."""

    def __init__(self, ax: Any, car: Mapping[str, Any]) -> None:
        self.sonars: Sequence[Mapping[str, Any]] = car["sonars"]
        self.outline = car_outline(float(car["length"]), float(car["width"]))
        front = self.outline[0, 0]
        self.nose = np.array([[front, 0.0], [front - 0.12, 0.07], [front - 0.12, -0.07]])
        self.body = Polygon(self.outline, closed=True, fc=_CAR_COLOUR, ec="0.1", lw=1, zorder=6)
        self.nose_patch = Polygon(self.nose, closed=True, fc="white", ec="none", zorder=7)
        ax.add_patch(self.body)
        ax.add_patch(self.nose_patch)
        # Bumpers: the front and rear edges, drawn thick.
        self.bumper_local = {"front": self.outline[[0, 1]], "rear": self.outline[[2, 3]]}
        self.bumpers: dict[str, Line2D] = {}
        for which, pts in self.bumper_local.items():
            (line,) = ax.plot(
                pts[:, 0], pts[:, 1], color=_BUMPER_IDLE, lw=4, solid_capstyle="butt", zorder=8
            )
            line.set_label(f"bumper {which}")
            self.bumpers[which] = line
        self.cones, self.echoes = _sonar_wedges(ax, self.sonars)

    @property
    def artists(self) -> list[Any]:
        """Everything that moves with the car."""
        return [*self.cones, *self.echoes, self.body, self.nose_patch, *self.bumpers.values()]

    def place(
        self,
        x: float,
        y: float,
        heading: float,
        sonar: Sequence[float],
        bumper_front: bool,
        bumper_rear: bool,
    ) -> None:
        """The car at a pose, its bumpers as pressed, each cone out to its reading."""
        self.body.set_xy(_to_world(self.outline, x, y, heading))
        self.nose_patch.set_xy(_to_world(self.nose, x, y, heading))
        for which, pressed in (("front", bumper_front), ("rear", bumper_rear)):
            pts = _to_world(self.bumper_local[which], x, y, heading)
            line = self.bumpers[which]
            line.set_data(pts[:, 0], pts[:, 1])
            line.set_color(_BUMPER_LIT if pressed else _BUMPER_IDLE)
            line.set_linewidth(6 if pressed else 4)
        for sc, cone, echo, reading in zip(
            self.sonars, self.cones, self.echoes, sonar, strict=True
        ):
            mount = _to_world([[float(sc["mount_x"]), float(sc["mount_y"])]], x, y, heading)[0]
            centre = math.degrees(heading) + float(sc["mount_deg"])
            half = float(sc["cone_deg"]) / 2.0
            heard = reading < float(sc["d_max"]) - 1e-6
            cone.set_alpha(_CONE_ALPHA[heard])
            echo.set_visible(heard)
            for wedge in (cone, echo):
                wedge.set_center((float(mount[0]), float(mount[1])))
                wedge.set_radius(float(reading))
                wedge.set_theta1(centre - half)
                wedge.set_theta2(centre + half)

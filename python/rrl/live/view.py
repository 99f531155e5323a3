"""The live view's drawing: one figure, updated step by step, drawn on the Agg canvas.

:class:`LiveView` keeps a matplotlib :class:`~matplotlib.figure.Figure` that is never a
pyplot figure: it draws frames (:meth:`LiveView.frame`, an RGB array) and knows
nothing of windows. Showing them is a display's job (:mod:`rrl.live.display`), so the
view runs headless and its frames can be checked or saved as they are.

Left, the arena: the car (0.45 x 0.25 m, as configured) at its pose with a nose
mark, its bumpers (grey, red while pressed), each sonar's cone drawn out to the range
it reads (translucent), an echo arc where it hears one (a reading below ``d_max``),
and the trail of the last ``trail`` positions with hits marked. Right, the learning
curve as it fills in: mean R and hits per ``block`` steps, one point per finished block,
and an open marker for the block under way (its hits scaled to a whole block). A cone
that hears nothing (reads ``d_max``) is fainter; the ``up`` sonar's (tall layer) is dashed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .._rrl import ACTION_NAMES, SONAR_NAMES
from ..errors import InvalidConfig
from .artists import _HIT_COLOUR, _TRAIL_COLOUR, CarArtists, _curve_lines, car_outline

__all__ = ["LiveView", "StepRecord", "car_outline"]


@dataclass(frozen=True)
class StepRecord:
    """What the view needs of one control step: the move and what followed it."""

    step: int
    x: float
    y: float
    heading: float
    sonar: tuple[float, ...]
    """The five ranges (m), ``rrl.SONAR_NAMES`` order."""
    bumper_front: bool
    bumper_rear: bool
    hit: bool
    reward: float
    action: int

    @classmethod
    def from_row(cls, row: Mapping[str, Any]) -> StepRecord:
        """A record of one row of a run's metrics (``metrics.parquet``'s columns)."""
        return cls(
            step=int(row["step"]),
            x=float(row["x"]),
            y=float(row["y"]),
            heading=float(row["heading"]),
            sonar=tuple(float(row[f"sonar_{s}"]) for s in SONAR_NAMES),
            bumper_front=bool(row["bumper_front"]),
            bumper_rear=bool(row["bumper_rear"]),
            hit=bool(row["hit"]),
            reward=float(row["reward"]),
            action=int(row["action"]),
        )


class LiveView:
    """A figure of the car in its arena and of the learning curve, updated per step.

    Args:
        arena: the :class:`rrl.Arena` (drawn once).
        car: the car's configuration (``rrl.World(...).config``): ``length``, ``width``
            and ``sonars`` (mount point, yaw, cone, ``d_max``) come from it.
        title: what the arena panel is titled with (the experiment's name).
        steps: the run's length, when known (the curve's x range; the title's "of N").
        block: steps per point of the learning curve.
        trail: how many past positions the trail keeps.
        size: the figure's size in inches; ``dpi``: its resolution.
    """

    def __init__(
        self,
        arena: Any,
        car: Mapping[str, Any],
        *,
        title: str = "rrl",
        steps: int | None = None,
        block: int = 100,
        trail: int = 300,
        size: tuple[float, float] = (11.0, 4.8),
        dpi: int = 100,
    ) -> None:
        from ..plots import draw_arena

        if block < 1 or trail < 1:
            raise InvalidConfig("the live view's block and trail must be at least 1")
        self.title = title
        self.steps = steps
        self.block = block
        self.trail_length = trail
        self.car = car
        self.sonars: Sequence[Mapping[str, Any]] = car["sonars"]
        self.fig = Figure(figsize=size, dpi=dpi, layout="constrained")
        # FigureCanvasAgg's blitting methods are untyped in matplotlib's stubs.
        self.canvas: Any = FigureCanvasAgg(self.fig)
        grid = self.fig.add_gridspec(1, 2, width_ratios=(1.45, 1.0))
        self.ax_arena = self.fig.add_subplot(grid[0, 0])
        self.ax_curve = self.fig.add_subplot(grid[0, 1])
        self.ax_hits = self.ax_curve.twinx()
        draw_arena(self.ax_arena, arena)
        self.ax_arena.set_xlabel("x (m)")
        self.ax_arena.set_ylabel("y (m)")

        self.body = CarArtists(self.ax_arena, car)
        self.car_patch, self.nose_patch = self.body.body, self.body.nose_patch
        self.bumpers, self.cones, self.echoes = self.body.bumpers, self.body.cones, self.body.echoes
        (self.trail,) = self.ax_arena.plot([], [], color=_TRAIL_COLOUR, lw=1.0, alpha=0.6, zorder=3)
        (self.hit_marks,) = self.ax_arena.plot(
            [], [], ls="", marker="x", color=_HIT_COLOUR, mew=1.5, ms=5, zorder=3
        )
        self.status = self.ax_arena.text(
            0.01,
            0.99,
            "",
            transform=self.ax_arena.transAxes,
            va="top",
            ha="left",
            fontsize=8,
            family="monospace",
            zorder=9,
            bbox={"boxstyle": "round", "fc": "white", "ec": "0.7", "alpha": 0.85},
        )
        self.ax_arena.legend(
            handles=[*self.cones, *self.bumpers.values()][: len(self.cones)],
            loc="lower right",
            fontsize=6,
            framealpha=0.7,
        )

        curve = _curve_lines(self.ax_curve, self.ax_hits, block, steps)
        self.reward_line, self.hits_line, self.reward_partial, self.hits_partial = curve
        self.xs: list[float] = []
        self.ys: list[float] = []
        self.hit_xy: list[tuple[float, float]] = []
        self.curve_steps: list[int] = []
        self.curve_reward: list[float] = []
        self.curve_hits: list[int] = []
        self._block_reward = 0.0
        self._block_hits = 0
        self._block_n = 0
        self.n_steps = 0
        self.last: StepRecord | None = None
        self.ax_arena.set_title(" ")  # room for the step line, drawn per frame
        self.title_text = self.ax_arena.text(
            0.5,
            1.01,
            "",
            transform=self.ax_arena.transAxes,
            ha="center",
            va="bottom",
            fontsize=12,
        )
        self._dynamic: list[Any] = [
            *self.cones,
            *self.echoes,
            self.trail,
            self.hit_marks,
            self.car_patch,
            self.nose_patch,
            *self.bumpers.values(),
            self.status,
            self.title_text,
            self.reward_line,
            self.hits_line,
            self.reward_partial,
            self.hits_partial,
        ]
        for artist in self._dynamic:
            artist.set_animated(True)
        self._background: Any = None
        self._set_title()

    # -- state -----------------------------------------------------------------

    def reset_trail(self) -> None:
        """Forget the trail (a new episode); the learning curve goes on."""
        self.xs.clear()
        self.ys.clear()
        self.hit_xy.clear()

    def update(self, rec: StepRecord) -> None:
        """Take one step's record: the car, sensors and curve follow (drawn on the
        next :meth:`frame` / :meth:`draw`)."""
        self.last = rec
        self.n_steps += 1
        self.xs.append(rec.x)
        self.ys.append(rec.y)
        if rec.hit:
            self.hit_xy.append((rec.x, rec.y))
        if len(self.xs) > self.trail_length:
            del self.xs[: len(self.xs) - self.trail_length]
            del self.ys[: len(self.ys) - self.trail_length]
        self._block_reward += rec.reward
        self._block_hits += int(rec.hit)
        self._block_n += 1
        if self._block_n == self.block:
            self.curve_steps.append(self.n_steps)
            self.curve_reward.append(self._block_reward / self.block)
            self.curve_hits.append(self._block_hits)
            self._block_reward, self._block_hits, self._block_n = 0.0, 0, 0
        self._apply(rec)

    def show_pose(
        self,
        x: float,
        y: float,
        heading: float,
        sonar: Sequence[float],
        bumper_front: bool = False,
        bumper_rear: bool = False,
    ) -> None:
        """Place the car without counting a step (the start pose after a reset)."""
        self.body.place(x, y, heading, sonar, bumper_front, bumper_rear)

    # -- drawing ---------------------------------------------------------------

    def _apply(self, rec: StepRecord) -> None:
        self.body.place(rec.x, rec.y, rec.heading, rec.sonar, rec.bumper_front, rec.bumper_rear)
        self.trail.set_data(self.xs, self.ys)
        if self.hit_xy:
            hx, hy = zip(*self.hit_xy[-self.trail_length :], strict=True)
            self.hit_marks.set_data(hx, hy)
        else:
            self.hit_marks.set_data([], [])
        self.reward_line.set_data(self.curve_steps, self.curve_reward)
        self.hits_line.set_data(self.curve_steps, self.curve_hits)
        if self._block_n:
            mean = self._block_reward / self._block_n
            hits = self._block_hits * self.block / self._block_n  # per `block` steps
            xs = [*self.curve_steps[-1:], self.n_steps]
            self.reward_partial.set_data(xs, [*self.curve_reward[-1:], mean])
            self.hits_partial.set_data(xs, [*self.curve_hits[-1:], hits])
        else:
            self.reward_partial.set_data([], [])
            self.hits_partial.set_data([], [])
        top = max(10, math.ceil(1.15 * max(self.curve_hits, default=0)))
        if self.ax_hits.get_ylim()[1] != top:
            self.ax_hits.set_ylim(0, top)
            self._background = None  # the axes changed: redraw what does not move
        if self.steps is None and self.n_steps > self.ax_curve.get_xlim()[1]:
            self.ax_curve.set_xlim(0, 2 * self.n_steps)
            self._background = None
        sonar = " ".join(f"{n[:2]} {r:4.2f}" for n, r in zip(SONAR_NAMES, rec.sonar, strict=True))
        bump = "+".join(w for w, p in (("front", rec.bumper_front), ("rear", rec.bumper_rear)) if p)
        self.status.set_text(
            f"action {ACTION_NAMES[rec.action]}  R {rec.reward:+.2f}  "
            f"bumper {bump or '-'}\nsonar {sonar}"
        )
        self._set_title()

    def _set_title(self) -> None:
        of = f" of {self.steps}" if self.steps else ""
        self.title_text.set_text(f"{self.title}: step {self.n_steps}{of}")

    def draw(self) -> Figure:
        """Draw the figure on its canvas; returns it. What does not move (the arena,
        axes, legends) is drawn once and kept (blitting); each frame restores it and
        draws the car, the sonars, the trail, the texts and the curve over it."""
        if self._background is None:
            self.canvas.draw()  # animated artists are left out of a full draw
            # The layout is fixed after the first draw: a frame must not move the axes.
            self.fig.set_layout_engine("none")
            self._background = self.canvas.copy_from_bbox(self.fig.bbox)
        else:
            self.canvas.restore_region(self._background)
        for artist in self._dynamic:
            if artist.get_visible():
                self.fig.draw_artist(artist)
        return self.fig

    @property
    def artists(self) -> list[Any]:
        """The artists redrawn every frame (the rest is the fixed background)."""
        return list(self._dynamic)

    def frame(self) -> npt.NDArray[np.uint8]:
        """The current frame: (height, width, 3) uint8 RGB."""
        self.draw()
        rgba = np.asarray(self.canvas.buffer_rgba())
        return np.ascontiguousarray(rgba[..., :3])

    def save(self, path: Any) -> None:
        """Write the current frame as an image (PNG by the file's suffix)."""
        from matplotlib.image import imsave

        imsave(path, self.frame())

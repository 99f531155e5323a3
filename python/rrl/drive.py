"""``rrl drive``: a person drives the simulated car from the keyboard, and the drive is
recorded as a demonstration (:mod:`rrl.demonstration`) that a run replays with
``[demonstration] source = "drive.parquet"``.

Six keys, the six actions of MODEL.md §3, laid out as the car moves::

    q  w  e        LF  SF  RF      forward: left, straight, right
    a  s  d        LR  SR  RR      reverse: left, straight, right

Each key press holds its action for one control step; ``x`` (or Escape, or closing the
window) ends the drive. Keys other than these are ignored.

The drive itself (:class:`Drive`) knows nothing of windows: it takes key names and
steps the world. What shows the car is a *display*, anything with ``show(frame)`` and
``close()``; the default one (:class:`MatplotlibDisplay`) draws ``rrl._rrl.render``'s
frames in a matplotlib window and feeds its key presses to the drive. Headless (tests,
scripts), the keys are given as a string and no display is opened. A richer live view
can take the display's place.

The recording is one row per step: the reading the action was chosen on
(``bumper_front``, ``bumper_rear``, the five ``sonar_*`` ranges in metres), the
``action``, the pose it was chosen at (``x``, ``y``, ``heading``) and the teacher's
``reward`` for it (for reading only; a replay computes its own). A drive of N steps
replays as up to N - 1 demonstrated steps: the last row gives the reading after the
last replayed action.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt
import pandas as pd

from . import _rrl
from .demonstration import SONAR_COLUMNS

__all__ = ["KEYS", "Display", "Drive", "MatplotlibDisplay", "drive"]

KEYS: dict[str, int] = {"q": 0, "w": 1, "e": 2, "a": 3, "s": 4, "d": 5}
"""Key → action (MODEL.md §3): the top row forward, the row below reverse."""
STOP_KEYS = ("x", "escape")


class Display(Protocol):
    """What shows the car: ``show`` a rendered frame, ``close`` at the end."""

    def show(self, frame: npt.NDArray[np.uint8]) -> None: ...

    def close(self) -> None: ...


class Drive:
    """The car in ``arena``, driven one key at a time, every step recorded."""

    def __init__(
        self, arena: Any = "room", seed: int = 0, teacher: str = "exploration", **car: Any
    ) -> None:
        self.world = _rrl.World(arena, seed=seed, **car)
        self.teacher = _rrl.Teacher.load(teacher)
        self.rows: list[dict[str, Any]] = []
        self.done = False

    def press(self, key: str) -> bool:
        """Handle one key; whether it moved the car (stop keys end the drive)."""
        key = key.lower()
        if key in STOP_KEYS:
            self.done = True
            return False
        if self.done or key not in KEYS:
            return False
        action = KEYS[key]
        reading = self.world.reading
        x, y, heading = self.world.pose
        out = self.world.step(action)
        self.rows.append(
            {
                "bumper_front": reading.bumper_front,
                "bumper_rear": reading.bumper_rear,
                **dict(zip(SONAR_COLUMNS, reading.sonar, strict=True)),
                "action": action,
                "x": x,
                "y": y,
                "heading": heading,
                "reward": self.teacher.reinforcement(action, out.reading),
            }
        )
        return True

    def frame(self, width: int = 480, height: int = 320) -> npt.NDArray[np.uint8]:
        """The world as an image (``rrl._rrl.render``)."""
        return _rrl.render(self.world, width, height)

    def table(self) -> pd.DataFrame:
        """The recording so far (the format :func:`rrl.demonstration.load_recording` reads)."""
        columns = [
            "bumper_front",
            "bumper_rear",
            *SONAR_COLUMNS,
            "action",
            "x",
            "y",
            "heading",
            "reward",
        ]
        t = pd.DataFrame(self.rows, columns=columns)
        return t.astype({"bumper_front": bool, "bumper_rear": bool, "action": np.int64})

    def save(self, path: str | Path) -> Path:
        """Write the recording as Parquet; returns its path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.table().to_parquet(path, index=False)
        return path


class MatplotlibDisplay:
    """A matplotlib window of the rendered car; its key presses go to ``drive.press``."""

    def __init__(self, drive: Drive) -> None:
        import matplotlib.pyplot as plt

        self._plt = plt
        self.fig, ax = plt.subplots()
        ax.set_axis_off()
        ax.set_title("q w e: LF SF RF   a s d: LR SR RR   x: stop")
        self.image = ax.imshow(drive.frame())
        self.drive = drive

        def on_key(event: Any) -> None:
            if event.key is None:
                return
            if drive.press(event.key):
                self.show(drive.frame())
            if drive.done:
                plt.close(self.fig)

        self.fig.canvas.mpl_connect("key_press_event", on_key)
        self.fig.canvas.mpl_connect("close_event", lambda _e: setattr(drive, "done", True))

    def show(self, frame: npt.NDArray[np.uint8]) -> None:
        self.image.set_data(frame)
        self.fig.canvas.draw_idle()

    def run(self) -> None:
        """Until the drive ends (blocks in matplotlib's event loop)."""
        self._plt.show()

    def close(self) -> None:
        self._plt.close(self.fig)


def drive(
    out: str | Path,
    keys: Iterable[str] | None = None,
    display: Display | None = None,
    arena: Any = "room",
    seed: int = 0,
    **car: Any,
) -> Drive:
    """Record a drive into ``out``: from ``keys`` (headless; ``display``, if given,
    is shown each frame) or, without keys, from a matplotlib window's key presses."""
    d = Drive(arena, seed=seed, **car)
    if keys is None:
        window = MatplotlibDisplay(d)
        window.run()
    else:
        for key in keys:
            if d.press(key) and display is not None:
                display.show(d.frame())
            if d.done:
                break
        if display is not None:
            display.close()
    d.save(out)
    return d

"""Where the live view's frames go: a window when there is a display, else nowhere.

A display takes RGB frames (:meth:`rrl.live.LiveView.frame`) and knows nothing of
what they show. :class:`WindowDisplay` shows them in a matplotlib window (an
interactive backend: TkAgg, QtAgg, macOSX, ...); :class:`FrameRecorder` keeps them,
which is how tests (and a headless machine) see what would have been shown.
:func:`auto_display` picks the window when one can open.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

__all__ = ["Display", "FrameRecorder", "WindowDisplay", "auto_display", "display_problem"]

Frame = npt.NDArray[np.uint8]

_NON_INTERACTIVE = frozenset({"agg", "cairo", "pdf", "pgf", "ps", "svg", "template"})


class Display(Protocol):
    """What :func:`rrl.live.play` shows frames on."""

    def show(self, frame: Frame) -> None:
        """Show one frame (returns once it is on screen, without waiting)."""

    def wait(self, seconds: float) -> None:
        """Let ``seconds`` pass, keeping the window responsive."""

    @property
    def is_open(self) -> bool:
        """False once the window was closed (watching stops, the run goes on)."""

    def close(self) -> None:
        """Close the window, if any."""


def display_problem() -> str | None:
    """Why no window can open here, or None if one can: matplotlib's backend is not
    interactive (``MPLBACKEND=Agg``), or there is no X11/Wayland display on Linux."""
    import matplotlib

    if sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        return "no X11 or Wayland display (DISPLAY and WAYLAND_DISPLAY are unset)"
    backend = str(matplotlib.get_backend()).lower()
    if backend in _NON_INTERACTIVE:
        return f"matplotlib backend {backend!r} is not interactive (try MPLBACKEND=TkAgg)"
    return None


class WindowDisplay:
    """Frames in a matplotlib window (pyplot, an interactive backend)."""

    def __init__(self, title: str = "rrl: live view") -> None:
        import matplotlib.pyplot as plt

        self._plt = plt
        self._fig = plt.figure(title, figsize=(11.0, 4.8))
        self._ax = self._fig.add_axes((0.0, 0.0, 1.0, 1.0))
        self._ax.set_axis_off()
        self._image: Any = None
        self._closed = False
        self._fig.canvas.mpl_connect("close_event", self._on_close)
        plt.ion()
        plt.show(block=False)

    def _on_close(self, _event: Any) -> None:
        self._closed = True

    @property
    def is_open(self) -> bool:
        return not self._closed

    def show(self, frame: Frame) -> None:
        if self._closed:
            return
        if self._image is None:
            self._image = self._ax.imshow(frame, interpolation="nearest")
        else:
            self._image.set_data(frame)
        self._fig.canvas.draw_idle()
        self._fig.canvas.flush_events()

    def wait(self, seconds: float) -> None:
        if self._closed:
            return
        # The canvas' own event loop, not plt.pause: that raises the window every call.
        self._fig.canvas.start_event_loop(max(seconds, 1e-3))

    def close(self) -> None:
        if not self._closed:
            self._plt.close(self._fig)
            self._closed = True


class FrameRecorder:
    """Keeps the frames it is shown (every ``keep_every``-th; the last one always) and
    waits with ``time.sleep`` (or not at all: ``real_time=False``)."""

    def __init__(self, keep_every: int = 1, *, real_time: bool = False) -> None:
        self.keep_every = keep_every
        self.real_time = real_time
        self.frames: list[Frame] = []
        self.shown = 0
        self.waited = 0.0
        self.last: Frame | None = None
        self._open = True

    @property
    def is_open(self) -> bool:
        return self._open

    def show(self, frame: Frame) -> None:
        if self.shown % self.keep_every == 0:
            self.frames.append(frame)
        self.shown += 1
        self.last = frame

    def wait(self, seconds: float) -> None:
        self.waited += seconds
        if self.real_time and seconds > 0:
            time.sleep(seconds)

    def close(self) -> None:
        self._open = False


def auto_display(title: str = "rrl: live view") -> Display | None:
    """A window if one can open here, else None (:func:`display_problem` says why)."""
    if display_problem() is not None:
        return None
    return WindowDisplay(title)

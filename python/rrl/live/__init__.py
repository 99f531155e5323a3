"""The live view: the car, its sonar cones and echoes, its bumpers, its trail and the
learning curve, step by step (``rrl run EXPERIMENT --watch``, ``render_mode="human"``).

Drawing and showing are apart: :class:`LiveView` draws frames on a matplotlib Agg
figure (no window, no pyplot), and a display (:mod:`rrl.live.display`) shows them in a
window when there is one. :func:`play` feeds a view step records at a chosen speed;
:func:`watch` plays a finished :class:`rrl.Run`.

``rrl run --watch`` runs the experiment exactly as without it (the Rust loop, no
Python per step), then plays the run's own log: what the view shows is the run, step
for step, and watching cannot change its results.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import Any

from .display import Display, FrameRecorder, WindowDisplay, auto_display, display_problem
from .view import LiveView, StepRecord, car_outline

__all__ = [
    "Display",
    "FrameRecorder",
    "LiveView",
    "StepRecord",
    "WindowDisplay",
    "auto_display",
    "car_outline",
    "display_problem",
    "play",
    "records",
    "watch",
]

MIN_FRAME_INTERVAL = 0.1
"""When the view falls behind ``speed``, it still draws at least this often (s)."""


def records(metrics: Any) -> Iterable[StepRecord]:
    """One :class:`StepRecord` per row of a run's metrics, in order."""
    for row in metrics.to_dict("records"):
        yield StepRecord.from_row(row)


def play(
    view: LiveView,
    steps: Iterable[StepRecord],
    display: Display,
    *,
    speed: float | None = None,
    clock: Callable[[], float] = time.monotonic,
) -> int:
    """Feed ``steps`` to ``view`` and show its frames on ``display``: ``speed`` steps
    per second (steps are still taken, frames skipped, when drawing cannot keep up),
    or every step's frame as fast as drawing allows (``None``). Stops early when the
    window is closed; returns the steps shown."""
    if speed is not None and speed <= 0:
        raise ValueError(f"speed must be positive steps per second, got {speed}")
    start = clock()
    last_drawn = -float("inf")
    n = 0
    rec: StepRecord | None = None
    for n, rec in enumerate(steps, start=1):
        if not display.is_open:
            return n - 1
        view.update(rec)
        if speed is None:
            display.show(view.frame())
            display.wait(0.0)
            continue
        due = start + n / speed
        now = clock()
        if now <= due or now - last_drawn >= MIN_FRAME_INTERVAL:
            display.show(view.frame())
            last_drawn = clock()
            if last_drawn < due:
                display.wait(due - last_drawn)
    if rec is not None and speed is not None and display.is_open:
        display.show(view.frame())  # the end, whatever was skipped
    return n


def watch(
    run: Any,
    *,
    speed: float | None = None,
    display: Display | None = None,
    block: int = 100,
    hold: bool = True,
) -> LiveView | None:
    """Play a finished :class:`rrl.Run` in a live view on ``display`` (default: a window,
    :func:`auto_display`). Returns the view, or None when no window can open (and no
    display was given). ``hold``: keep a window open at the end until it is closed."""
    shown = display or auto_display(f"rrl: {run.config.name}")
    if shown is None:
        return None
    world = run.world()
    view = LiveView(
        world.arena, world.config, title=run.config.name, steps=len(run.metrics), block=block
    )
    try:
        play(view, records(run.metrics), shown, speed=speed)
        if hold and isinstance(shown, WindowDisplay):
            while shown.is_open:
                shown.wait(0.1)
    finally:
        if display is None:
            shown.close()
    return view

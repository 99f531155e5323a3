"""Measures of runs: per-run measures (:mod:`.behaviour`) and the statistics over
runs that every report uses (:mod:`.stats`: IQM, bootstrap intervals, censored
medians). ``rrl.analysis.measures(run.metrics)`` reads every per-run measure of
one run by name; the reproduction study and the baselines' benches aggregate those
with :func:`iqm_ci` and :func:`censored_median`.
"""

from __future__ import annotations

from .behaviour import (
    CELL,
    CHECKPOINTS,
    FORWARD,
    REVERSE,
    WEDGED_STREAK,
    Bounds,
    FreeCells,
    bump_and_back_up_rate,
    circling,
    coverage,
    departure_step,
    distance_travelled,
    dominant_action,
    first_nonnegative_step,
    lasting_competence,
    level_off_step,
    longest_hit_streak,
    mean_between,
    measures,
    rocking_index,
    room_span,
    running_mean,
    steps_to_competence,
    wedged,
    window_mean,
)
from .stats import bootstrap_ci, censored_median, iqm, iqm_ci, reached

__all__ = [
    "CELL",
    "CHECKPOINTS",
    "FORWARD",
    "REVERSE",
    "WEDGED_STREAK",
    "Bounds",
    "FreeCells",
    "bootstrap_ci",
    "bump_and_back_up_rate",
    "censored_median",
    "circling",
    "coverage",
    "departure_step",
    "distance_travelled",
    "dominant_action",
    "first_nonnegative_step",
    "iqm",
    "iqm_ci",
    "lasting_competence",
    "level_off_step",
    "longest_hit_streak",
    "mean_between",
    "measures",
    "reached",
    "rocking_index",
    "room_span",
    "running_mean",
    "steps_to_competence",
    "wedged",
    "window_mean",
]

"""Per-run measures: numbers read from one run's metrics, as the paper states its
results (MODEL.md §5).

Each function takes the per-step metrics of one run (a DataFrame with the columns of
``rrl.runs.COLUMNS``) and returns a number or a flag, so that a behaviour the paper
describes by eye (circling, bump-and-back-up cycles) is detected from the logs.
:func:`measures` gathers them all, by name; aggregates over runs are in
:mod:`rrl.analysis.stats`.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np
import numpy.typing as npt
import pandas as pd

Bounds = tuple[tuple[float, float], tuple[float, float]]

FORWARD = (0, 1, 2)
REVERSE = (3, 4, 5)


def running_mean(x: pd.Series, window: int = 50) -> pd.Series:
    """Trailing mean over ``window`` steps (shorter at the start)."""
    return x.rolling(window, min_periods=1).mean()


def mean_between(metrics: pd.DataFrame, column: str, start: int, stop: int) -> float:
    """Mean of ``column`` over steps ``start <= step < stop``."""
    part = metrics[(metrics["step"] >= start) & (metrics["step"] < stop)]
    return float(part[column].mean()) if len(part) else float("nan")


def steps_to_competence(metrics: pd.DataFrame, rate: float = 0.02, window: int = 100) -> int | None:
    """First step at which the hit rate over the preceding ``window`` steps is below
    ``rate`` (the study's competence: below 2% over 100 steps); ``None`` if never."""
    hits = metrics["hit"].astype(float).rolling(window).mean()
    ok = np.flatnonzero((hits < rate).to_numpy())
    return int(metrics["step"].iloc[ok[0]]) if len(ok) else None


def lasting_competence(metrics: pd.DataFrame, rate: float = 0.02, window: int = 100) -> int | None:
    """First step from which the hit rate over the preceding ``window`` steps stays below
    ``rate`` to the end of the run; ``None`` if the last window is not below it. A
    stricter reading of competence than ``steps_to_competence``, which a random policy
    meets by chance: a uniformly random policy in ``room`` gets there on 20 of 20
    seeds, median 286 steps (``python benches/ablations.py``)."""
    hits = metrics["hit"].astype(float).rolling(window).mean().to_numpy()
    bad = np.flatnonzero(~(hits < rate))  # NaN (the first window - 1 steps) counts as bad
    last = int(bad[-1]) + 1 if len(bad) else 0
    return int(metrics["step"].iloc[last]) if last < len(metrics) else None


def departure_step(metrics: pd.DataFrame, gap: float = 0.1, window: int = 50) -> int | None:
    """First step at which the running mean of the internal reinforcement R' falls
    ``gap`` below that of the actual R and stays below for ``window`` steps (the
    paper: "the internal reinforcement begins to deviate ... at about 100 steps")."""
    diff = (
        running_mean(metrics["reward"], window) - running_mean(metrics["r_internal"], window)
    ).to_numpy()
    above = diff > gap
    for t in range(len(above) - window + 1):
        if above[t : t + window].all():
            return int(metrics["step"].iloc[t])
    return None


def level_off_step(
    metrics: pd.DataFrame, column: str = "reward", tol: float = 0.1, window: int = 100
) -> int | None:
    """First step after which the running mean of ``column`` stays within ``tol`` of
    its final value (the paper: "by the 600th time-step, this curve has leveled off")."""
    rm = running_mean(metrics[column], window).to_numpy()
    final = rm[-1]
    if len(rm) < window or abs(final - rm[window - 1]) <= tol:
        return None  # the curve never moved: there is nothing to level off
    outside = np.flatnonzero(np.abs(rm - final) > tol)
    if len(outside) == 0:
        return 0
    last = int(outside[-1]) + 1
    return int(metrics["step"].iloc[last]) if last < len(rm) else None


def first_nonnegative_step(metrics: pd.DataFrame, window: int = 100) -> int | None:
    """First step from which the running mean reward stays at or above 0 (the paper's
    exploration: negative average reinforcement for about the first 400 steps)."""
    rm = running_mean(metrics["reward"], window).to_numpy()
    negative = np.flatnonzero(rm < 0)
    if len(negative) == 0:
        return 0
    last = int(negative[-1]) + 1
    return int(metrics["step"].iloc[last]) if last < len(rm) else None


def dominant_action(metrics: pd.DataFrame, last: int = 200) -> tuple[int, float]:
    """The most used action over the last ``last`` steps and its share."""
    counts = metrics["action"].tail(last).value_counts(normalize=True)
    return int(counts.index[0]), float(counts.iloc[0])


def circling(metrics: pd.DataFrame, last: int = 200, share: float = 0.8) -> bool:
    """Policy 2's one-move local minimum: a single forward turn (LF or RF) makes up
    at least ``share`` of the last ``last`` actions."""
    action, frac = dominant_action(metrics, last)
    return action in (0, 2) and frac >= share


def bump_and_back_up_rate(metrics: pd.DataFrame, last: int = 500) -> float:
    """Policy 3A's cycles: over the last ``last`` steps, the fraction of front hits that
    are followed, within the next 4 steps, by a reverse move and after it a forward move
    that hits the front bumper again."""
    m = metrics.tail(last).reset_index(drop=True)
    actions, front = m["action"].to_numpy(), m["bumper_front"].to_numpy()
    hits = np.flatnonzero(front)
    if len(hits) == 0:
        return 0.0
    cycles = 0
    for t in hits:
        window = range(t + 1, min(t + 5, len(m)))
        rev = next((i for i in window if actions[i] in REVERSE), None)
        if rev is not None and any(
            actions[j] in FORWARD and front[j] for j in range(rev + 1, window.stop)
        ):
            cycles += 1
    return cycles / len(hits)


def room_span(metrics: pd.DataFrame, bounds: Bounds, last: int = 100) -> float:
    """Fraction of the arena's longer side spanned by the car's path over the last
    ``last`` steps (the paper: "makes use of the entire length of the room")."""
    (x0, y0), (x1, y1) = bounds
    m = metrics.tail(last)
    if (x1 - x0) >= (y1 - y0):
        return float((m["x"].max() - m["x"].min()) / (x1 - x0))
    return float((m["y"].max() - m["y"].min()) / (y1 - y0))


CELL = 0.5
"""Side (m) of the grid cells that :func:`coverage` counts."""


class FreeCells(Protocol):
    """What :func:`coverage` needs of an arena (``rrl.Arena`` has both)."""

    @property
    def bounds(self) -> Bounds: ...

    def free_cells(self, cell: float = CELL) -> npt.NDArray[np.float32]: ...


def _cell_codes(xy: npt.NDArray[Any], origin: tuple[float, float], cell: float) -> set[int]:
    ij = np.floor((np.asarray(xy, dtype=np.float64) - origin) / cell).astype(np.int64)
    return set((ij[:, 0] * (1 << 32) + ij[:, 1]).tolist())


def coverage(metrics: pd.DataFrame, arena: FreeCells, last: int = 500, cell: float = CELL) -> float:
    """Share of the arena's free ``cell`` x ``cell`` m cells that the car's centre
    visited over the last ``last`` steps. Free cells are ``arena.free_cells(cell)``:
    inside the arena, their centre not inside an obstacle's floor footprint. A car
    rocking in place visits 1-3% of a room; one that explores it, more than half."""
    centres = arena.free_cells(cell)
    if len(centres) == 0:
        return float("nan")
    origin = (float(arena.bounds[0][0]), float(arena.bounds[0][1]))
    free = _cell_codes(centres, origin, cell)
    m = metrics.tail(last)
    visited = _cell_codes(np.column_stack([m["x"], m["y"]]), origin, cell)
    return len(visited & free) / len(free)


def distance_travelled(metrics: pd.DataFrame, last: int | None = None) -> float:
    """Path length (m) of the car's centre over the last ``last`` steps (all when
    ``None``): the sum of the straight segments between the logged poses."""
    m = metrics if last is None else metrics.tail(last + 1)
    return float(np.hypot(np.diff(m["x"].to_numpy()), np.diff(m["y"].to_numpy())).sum())


def rocking_index(metrics: pd.DataFrame, last: int = 200) -> float:
    """Share of the last ``last`` steps spent alternating two opposite moves: step t
    counts when its action undoes step t-1's (the same steering the other way: SF and
    SR, LF and LR, RF and RR, which retrace each other's arc) and repeats step t-2's.
    SF, SR, SF, SR, ... scores 1: the car rocks in place."""
    a = metrics["action"].to_numpy()
    if len(a) < 3:
        return 0.0
    rocking = (a[2:] == (a[1:-1] + 3) % 6) & (a[2:] == a[:-2])
    return float(rocking[-last:].mean())


def longest_hit_streak(metrics: pd.DataFrame, last: int = 500) -> int:
    """The longest run of consecutive steps with a hit among the last ``last`` steps."""
    best = run = 0
    for hit in metrics["hit"].tail(last).to_numpy():
        run = run + 1 if hit else 0
        best = max(best, run)
    return best


WEDGED_STREAK = 50
"""A run is wedged when it hits on at least this many consecutive steps (in the last 500)."""


def wedged(metrics: pd.DataFrame, last: int = 500, streak: int = WEDGED_STREAK) -> bool:
    """Whether the car ended wedged: ``streak`` or more hits in a row in the last
    ``last`` steps (stuck against an obstacle, or repeating a move that hits)."""
    return longest_hit_streak(metrics, last) >= streak


CHECKPOINTS = (100, 300, 600, 2000)
"""Steps at which the study reports the learning curves (IQM over seeds)."""


def window_mean(metrics: pd.DataFrame, column: str, end: int, window: int = 100) -> float:
    """Mean of ``column`` over the ``window`` steps that end at step ``end`` (NaN when
    the run is shorter): the curve's value "at" a step."""
    return mean_between(metrics, column, end - window, end) if len(metrics) >= end else np.nan


def measures(metrics: pd.DataFrame, arena: FreeCells | None = None) -> dict[str, float]:
    """Every number the results report reads from one run, by name. A step that was
    never reached is NaN; columns a controller does not log (R', for a baseline) give
    NaN too. ``arena`` (the run's) adds ``coverage`` and the paper's ``span``."""
    nan = float("nan")

    def step_or_nan(s: int | None) -> float:
        return nan if s is None else float(s)

    has_r = "r_internal" in metrics
    has_pose = "x" in metrics and "y" in metrics
    out = {
        "competence": step_or_nan(steps_to_competence(metrics)),
        "lasting": step_or_nan(lasting_competence(metrics)),
        "departure": step_or_nan(departure_step(metrics)) if has_r else nan,
        "level_off": step_or_nan(level_off_step(metrics)),
        "nonnegative": step_or_nan(first_nonnegative_step(metrics)),
        "hit_rate": float(metrics["hit"].mean()),
        "final_hit": float(metrics["hit"].tail(200).mean()),
        "final_reward": float(metrics["reward"].tail(200).mean()),
        "last100_reward": float(metrics["reward"].tail(100).mean()),
        "last100_hits": float(metrics["hit"].tail(100).sum()),
        "circling": float(circling(metrics)),
        "bump_and_back_up": bump_and_back_up_rate(metrics),
        "dominant_share": dominant_action(metrics)[1],
        "distance": distance_travelled(metrics, last=500) if has_pose else nan,
        "rocking": rocking_index(metrics),
        "hit_streak": float(longest_hit_streak(metrics)),
        "wedged": float(wedged(metrics)),
        "last300_reward": float(metrics["reward"].tail(300).mean()),
    }
    if has_r:  # the first 200 steps: how far R' is from R while the predictor learns
        out["r_internal@200"] = window_mean(metrics, "r_internal", 200, 200)
        out["reward@200"] = window_mean(metrics, "reward", 200, 200)
    for t in CHECKPOINTS:
        out[f"reward@{t}"] = window_mean(metrics, "reward", t)
        out[f"hit@{t}"] = window_mean(metrics, "hit", t)
    if arena is not None and has_pose:
        out["coverage"] = coverage(metrics, arena)
        out["span"] = room_span(metrics, arena.bounds)
    return out

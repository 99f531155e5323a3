"""Statistics over runs: the aggregates every report of rrl uses, defined once.

The interquartile mean (IQM: the mean of the middle 50%, robust to a few runs that fail
or shine) with a percentile bootstrap interval;
and, for "first step at which" measures, the censored median, where a run that never
got there counts as infinitely late instead of being dropped (dropping it would make a
method that often fails look fast). NaN values (a measure a run does not have) are
dropped everywhere except by :func:`censored_median`, where NaN means "never".
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeAlias

import numpy as np
import numpy.typing as npt
import pandas as pd

__all__ = ["bootstrap_ci", "censored_median", "iqm", "iqm_ci", "reached"]

Values: TypeAlias = pd.Series | npt.ArrayLike


def iqm(values: Values) -> float:
    """Interquartile mean: the mean of the middle 50% (robust to outlying runs)."""
    v = np.sort(np.asarray(values, dtype=float))
    v = v[~np.isnan(v)]
    if len(v) == 0:
        return float("nan")
    lo, hi = int(np.floor(0.25 * len(v))), int(np.ceil(0.75 * len(v)))
    return float(v[lo:hi].mean()) if hi > lo else float(v.mean())


def bootstrap_ci(
    values: Values, stat: str = "iqm", reps: int = 2000, level: float = 0.95, seed: int = 0
) -> tuple[float, float]:
    """Percentile bootstrap interval of the IQM (or mean) over runs."""
    v = np.asarray(values, dtype=float)
    v = v[~np.isnan(v)]
    if len(v) == 0:
        return float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    f: Callable[[npt.NDArray[np.float64]], float] = iqm if stat == "iqm" else _mean
    boots = [f(rng.choice(v, size=len(v), replace=True)) for _ in range(reps)]
    a = (1 - level) / 2
    return float(np.quantile(boots, a)), float(np.quantile(boots, 1 - a))


def _mean(a: npt.NDArray[np.float64]) -> float:
    return float(np.mean(a))


def iqm_ci(values: Values) -> tuple[float, float, float]:
    """IQM and its 95% bootstrap interval (NaN values dropped)."""
    v = np.asarray(values, dtype=float)
    lo, hi = bootstrap_ci(v)
    return iqm(v), lo, hi


def censored_median(values: Values) -> float:
    """Median of a "first step at which" over runs, NaN (never) counted as infinite."""
    v = np.asarray(values, dtype=float)
    return float(np.median(np.where(np.isnan(v), np.inf, v))) if len(v) else float("nan")


def reached(values: Values) -> int:
    """How many runs reached a "first step at which" (values that are not NaN)."""
    return int((~np.isnan(np.asarray(values, dtype=float))).sum())

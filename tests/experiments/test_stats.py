"""The statistics over runs (``rrl.analysis.stats``): IQM, bootstrap intervals and
censored medians, as every report aggregates seeds."""

from __future__ import annotations

import numpy as np
import pytest

from rrl.analysis import stats


def test_iqm_and_bootstrap() -> None:
    v = np.array([0.0, 1.0, 2.0, 3.0, 100.0, 4.0, 5.0, 6.0])
    assert stats.iqm(v) == pytest.approx(np.mean([2.0, 3.0, 4.0, 5.0]))
    lo, hi = stats.bootstrap_ci(np.arange(20.0), reps=500)
    assert lo < stats.iqm(np.arange(20.0)) < hi


def test_censored_statistics_count_never_as_late() -> None:
    assert stats.censored_median(np.array([100.0, np.nan, np.nan])) == np.inf
    assert stats.censored_median(np.array([100.0, 200.0, np.nan])) == 200.0
    m, lo, hi = stats.iqm_ci(np.arange(20.0))
    assert lo <= m <= hi and m == pytest.approx(9.5)


def test_iqm_drops_nan_and_is_nan_for_no_values() -> None:
    assert stats.iqm(np.array([np.nan, 1.0, 2.0, 3.0, 4.0])) == pytest.approx(2.5)
    assert np.isnan(stats.iqm(np.array([np.nan])))
    assert all(np.isnan(x) for x in stats.bootstrap_ci(np.array([])))


def test_bootstrap_is_seeded_and_narrows_with_more_runs() -> None:
    rng = np.random.default_rng(0)
    few, many = rng.normal(size=10), rng.normal(size=400)
    assert stats.bootstrap_ci(few, seed=3) == stats.bootstrap_ci(few, seed=3)
    lo_f, hi_f = stats.bootstrap_ci(few, reps=500)
    lo_m, hi_m = stats.bootstrap_ci(many, reps=500)
    assert hi_m - lo_m < hi_f - lo_f


def test_reached_counts_the_runs_that_got_there() -> None:
    assert stats.reached(np.array([100.0, np.nan, 3.0])) == 2
    assert stats.reached([]) == 0
    assert np.isnan(stats.censored_median(np.array([])))

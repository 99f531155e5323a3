"""The tabular Q-learning baseline runs on the same world and teacher, and learns."""

from __future__ import annotations

import numpy as np

from rrl import analysis, baselines


def test_q_learning_metrics_and_determinism() -> None:
    a = baselines.q_learning(steps=300, seed=3)
    b = baselines.q_learning(steps=300, seed=3)
    assert a.equals(b) and len(a) == 300
    assert {"step", "reward", "action", "hit", "x", "y"} <= set(a.columns)
    assert set(a["reward"].unique()) <= {-1.0, 0.8}


def test_q_learning_ends_with_fewer_hits_than_it_started_with() -> None:
    runs = [baselines.q_learning(steps=2000, seed=s) for s in range(4)]
    first = np.mean([m["hit"].head(200).mean() for m in runs])
    last = np.mean([m["hit"].tail(200).mean() for m in runs])
    assert last < 0.5 * first, (first, last)
    assert all(analysis.steps_to_competence(m) is not None for m in runs)

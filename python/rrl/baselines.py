"""Baselines on the same world and teacher: what a user would try instead of rrl.

``q_learning`` is tabular Q-learning (Watkins) on discretised sensor readings, learning
online and continuously like rrl (no episodes), with epsilon-greedy exploration. It
drives the same ``rrl.World`` and ``rrl.Teacher`` and returns metrics with the columns
of an ``rrl.run`` (``step, reward, action, hit, bumper_front, bumper_rear, x, y``), so
``rrl.analysis`` and ``rrl.plots`` read both alike.

The state is the two bumpers and each sonar's range in ``bins`` intervals (edges in
metres), for ``2 * 2 * len(bins)+1 ** 5`` states (972 with the default edges).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import _rrl
from .runs import world_seed


@dataclass(frozen=True)
class QLearningConfig:
    """Settings of the tabular baseline, tuned for a budget of about 2000 steps."""

    alpha: float = 0.3
    """Learning rate of the table."""
    gamma: float = 0.85
    """Discount (the same as rrl's lambda_)."""
    epsilon: float = 0.1
    """Probability of a random action."""
    epsilon_decay_steps: int = 1000
    """Steps over which epsilon falls linearly from 1 to ``epsilon``."""
    bins: tuple[float, ...] = (0.4, 1.0)
    """Edges (m) that cut each sonar's range into intervals."""


def _state(reading: _rrl.Reading, bins: Sequence[float]) -> int:
    """Index of a reading: bumpers, then each sonar's interval, mixed-radix."""
    k = len(bins) + 1
    idx = int(reading.bumper_front) * 2 + int(reading.bumper_rear)
    for d in reading.sonar:
        idx = idx * k + int(np.searchsorted(bins, d))
    return idx


def q_learning(
    arena: str = "room",
    teacher: str = "policy3b",
    steps: int = 2000,
    seed: int = 0,
    config: QLearningConfig | None = None,
) -> pd.DataFrame:
    """Run tabular Q-learning online for ``steps`` control steps; per-step metrics."""
    cfg = config or QLearningConfig()
    world = _rrl.World(arena, seed=world_seed(seed))
    judge = _rrl.Teacher.load(teacher)
    rng = np.random.default_rng(seed)
    n_states = 4 * (len(cfg.bins) + 1) ** 5
    q = np.zeros((n_states, 6))
    s = _state(world.reading, cfg.bins)
    rows = []
    for t in range(steps):
        frac = min(1.0, t / max(1, cfg.epsilon_decay_steps))
        eps = 1.0 + (cfg.epsilon - 1.0) * frac
        a = int(rng.integers(6)) if rng.random() < eps else int(np.argmax(q[s]))
        out = world.step(a)
        r = judge.reinforcement(a, out.reading)
        s2 = _state(out.reading, cfg.bins)
        q[s, a] += cfg.alpha * (r + cfg.gamma * q[s2].max() - q[s, a])  # Watkins
        x, y, heading = out.pose
        rows.append((t, r, a, out.hit, out.bumper_front, out.bumper_rear, x, y, heading))
        s = s2
    cols = ["step", "reward", "action", "hit", "bumper_front", "bumper_rear", "x", "y", "heading"]
    return pd.DataFrame(rows, columns=cols)

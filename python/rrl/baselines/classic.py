"""Classic baselines on the same world and teacher: what a user would try instead of rrl.

Both learn online and continuously like rrl (no episodes), with epsilon-greedy
exploration, drive the same ``rrl.World`` (seeded with ``runs.world_seed(seed)``) and
``rrl.Teacher``, and return metrics with the columns of an ``rrl.run`` (``COLUMNS``:
``step, reward, action, hit, bumper_front, bumper_rear, x, y, heading``), so
``rrl.analysis`` and ``rrl.plots`` read them alike. ``rrl.baselines.sb3`` adds
Stable-Baselines3's DQN and PPO (an optional extra: torch).

``q_learning`` is tabular Q-learning (Watkins) on discretised sensor readings: the two
bumpers and each sonar's range in ``bins`` intervals (edges in metres), for
``2 * 2 * (len(bins) + 1) ** 5`` states (972 with the default edges).

``sarsa_lambda`` is SARSA(lambda) with a linear action-value function on a tile coding
of the five sonar ranges (:mod:`rrl.baselines.tile_coding`) plus the two bumpers as binary features,
with replacing eligibility traces.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pandas as pd

from .. import _rrl
from ..runs import world_seed
from .tile_coding import TileCoder, TileCoding

COLUMNS = ("step", "reward", "action", "hit", "bumper_front", "bumper_rear", "x", "y", "heading")
"""The metrics every baseline returns, one row per control step."""

Row = tuple[int, float, int, bool, bool, bool, float, float, float]


def metrics_row(t: int, r: float, a: int, out: _rrl.StepOutcome) -> Row:
    x, y, heading = out.pose
    return (t, r, a, out.hit, out.bumper_front, out.bumper_rear, x, y, heading)


def random_policy(
    arena: str | _rrl.Arena = "room",
    teacher: str = "policy3b",
    steps: int = 2000,
    seed: int = 0,
    config: None = None,
) -> pd.DataFrame:
    """Uniformly random actions on the same world and teacher: the floor every learner
    must beat (it meets ``analysis.steps_to_competence`` by chance in ``room``)."""
    world = _rrl.World(arena, seed=world_seed(seed))
    judge = _rrl.Teacher.load(teacher)
    rows = []
    for t, a in enumerate(np.random.default_rng(seed).integers(_rrl.N_ACTIONS, size=steps)):
        out = world.step(int(a))
        rows.append(metrics_row(t, judge.reinforcement(int(a), out.reading), int(a), out))
    return pd.DataFrame(rows, columns=list(COLUMNS))


def _epsilon(t: int, final: float, decay_steps: int) -> float:
    """Epsilon at step ``t``: linear from 1 to ``final`` over ``decay_steps``, then flat."""
    frac = min(1.0, t / max(1, decay_steps))
    return 1.0 + (final - 1.0) * frac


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


def discrete_state(reading: _rrl.Reading, bins: Sequence[float]) -> int:
    """Index of a reading: bumpers, then each sonar's interval, mixed-radix."""
    k = len(bins) + 1
    idx = int(reading.bumper_front) * 2 + int(reading.bumper_rear)
    for d in reading.sonar:
        idx = idx * k + int(np.searchsorted(bins, d))
    return idx


def q_learning(
    arena: str | _rrl.Arena = "room",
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
    s = discrete_state(world.reading, cfg.bins)
    rows = []
    for t in range(steps):
        eps = _epsilon(t, cfg.epsilon, cfg.epsilon_decay_steps)
        a = int(rng.integers(6)) if rng.random() < eps else int(np.argmax(q[s]))
        out = world.step(a)
        r = judge.reinforcement(a, out.reading)
        s2 = discrete_state(out.reading, cfg.bins)
        q[s, a] += cfg.alpha * (r + cfg.gamma * q[s2].max() - q[s, a])  # Watkins
        rows.append(metrics_row(t, r, a, out))
        s = s2
    return pd.DataFrame(rows, columns=list(COLUMNS))


@dataclass(frozen=True)
class SarsaLambdaConfig:
    """Settings of SARSA(lambda) on tile-coded sonars, tuned for about 2000 steps.

    Chosen from a small grid (alpha 0.2/0.5/1, lambda 0/0.5/0.8, epsilon 0.02/0.05,
    decay 200/500 steps; then max_range, groups and tiles) on seeds 100-109, apart from
    the seeds results are reported on; most settings were within noise of each other."""

    alpha: float = 0.5
    """Step size, shared out over the active features: divided by the most that can be
    active (one tile per grid, and the two bumpers)."""
    gamma: float = 0.85
    """Discount (the same as rrl's lambda_ and ``QLearningConfig.gamma``)."""
    lambda_: float = 0.8
    """Trace decay: how far back along the path a TD error is credited."""
    epsilon: float = 0.02
    """Probability of a random action once the decay is over."""
    epsilon_decay_steps: int = 500
    """Steps over which epsilon falls linearly from 1 to ``epsilon``."""
    max_range: float = 1.5
    """Ranges (m) are clipped to ``[0, max_range]`` before coding: the car moves
    0.3 m a step, so what lies further away does not decide the next few moves."""
    tiles: int = 4
    """Intervals per sonar in each grid."""
    tilings: int = 8
    """Displaced grids per group of sonars."""
    groups: tuple[tuple[int, ...], ...] = ((0,), (1,), (2,), (3,), (4,), (0, 1, 2))
    """Groups of sonars (0 left, 1 forward, 2 right, 3 up, 4 rear) each tiled jointly:
    every sonar alone, for fast generalisation, and the three front-facing ones
    together, for the turn that clears an obstacle on one side."""


def sonar_tile_coding(cfg: SarsaLambdaConfig) -> TileCoding:
    """The tile coding of the five sonar ranges that ``sarsa_lambda`` learns on."""
    coders = []
    for dims in cfg.groups:
        d = len(dims)
        coder = TileCoder((0.0,) * d, (cfg.max_range,) * d, tiles=cfg.tiles, tilings=cfg.tilings)
        coders.append((tuple(dims), coder))
    return TileCoding(tuple(coders))


def sarsa_lambda(
    arena: str | _rrl.Arena = "room",
    teacher: str = "policy3b",
    steps: int = 2000,
    seed: int = 0,
    config: SarsaLambdaConfig | None = None,
) -> pd.DataFrame:
    """Run SARSA(lambda) online for ``steps`` control steps; per-step metrics.

    Q(s, a) is ``w[a] . phi(s)``, with ``phi`` the binary tile features of the ranges
    and one feature per pressed bumper. Traces are replacing: the
    taken action's trace on each active feature is set to 1, not incremented, so a
    car that dithers in one spot does not pile up credit there."""
    cfg = config or SarsaLambdaConfig()
    world = _rrl.World(arena, seed=world_seed(seed))
    judge = _rrl.Teacher.load(teacher)
    rng = np.random.default_rng(seed)
    coding = sonar_tile_coding(cfg)
    n = coding.n_features + 2  # the tiles, then bumper_front and bumper_rear
    step_size = cfg.alpha / (coding.n_active + 2)  # at most that many are active
    w = np.zeros((6, n))
    e = np.zeros((6, n))

    def features(reading: _rrl.Reading) -> npt.NDArray[np.intp]:
        bumpers = [i for i, b in enumerate((reading.bumper_front, reading.bumper_rear)) if b]
        return np.concatenate(
            [coding.active(reading.sonar), coding.n_features + np.array(bumpers, dtype=np.intp)]
        )

    def choose(phi: npt.NDArray[np.intp], t: int) -> int:
        if rng.random() < _epsilon(t, cfg.epsilon, cfg.epsilon_decay_steps):
            return int(rng.integers(6))
        return int(np.argmax(w[:, phi].sum(axis=1)))

    phi = features(world.reading)
    a = choose(phi, 0)
    rows = []
    for t in range(steps):
        out = world.step(a)
        r = judge.reinforcement(a, out.reading)
        phi2 = features(out.reading)
        a2 = choose(phi2, t + 1)
        delta = r + cfg.gamma * w[a2, phi2].sum() - w[a, phi].sum()
        e *= cfg.gamma * cfg.lambda_
        e[a, phi] = 1.0  # replacing traces
        w += step_size * delta * e
        rows.append(metrics_row(t, r, a, out))
        phi, a = phi2, a2
    return pd.DataFrame(rows, columns=list(COLUMNS))

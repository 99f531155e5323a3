"""The other controllers rrl is compared with, on the same world and teacher.

Every one learns online on the car that never stops (no episodes), drives the same
``rrl.World`` seeded with ``rrl.runs.world_seed(seed)`` and is judged by the same
``rrl.Teacher``, and returns per-step metrics with the columns ``COLUMNS`` (those of
an ``rrl.run`` it can log), so :mod:`rrl.analysis` and :mod:`rrl.plots` read them like
rrl's own runs. Each is a function ``f(arena, teacher, steps, seed, config)``.

- :mod:`.classic`: a uniformly random policy, tabular Q-learning, SARSA(lambda) on a
  tile coding (:mod:`.tile_coding`) of the sonars;
- :mod:`.ablations`: the two ends of the coding spectrum, a localist code with rrl's
  rule and a backprop actor-critic;
- :mod:`.sb3`: Stable-Baselines3's DQN and PPO (the optional ``rrl[sb3]`` extra; not
  imported here, import ``rrl.baselines.sb3``).

The library (``rrl.run``, ``rrl.sweep``, the CLI, ...) never imports this package.
"""

from __future__ import annotations

from .ablations import BackpropConfig, LocalistConfig, backprop, localist, localist_network
from .classic import (
    COLUMNS,
    QLearningConfig,
    Row,
    SarsaLambdaConfig,
    discrete_state,
    metrics_row,
    q_learning,
    random_policy,
    sarsa_lambda,
    sonar_tile_coding,
)
from .tile_coding import TileCoder, TileCoding

__all__ = [
    "COLUMNS",
    "BackpropConfig",
    "LocalistConfig",
    "QLearningConfig",
    "Row",
    "SarsaLambdaConfig",
    "TileCoder",
    "TileCoding",
    "backprop",
    "discrete_state",
    "localist",
    "localist_network",
    "metrics_row",
    "q_learning",
    "random_policy",
    "sarsa_lambda",
    "sonar_tile_coding",
]

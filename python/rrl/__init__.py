"""rrl: rapid reinforcement learning of reactive robot controllers.

The learning controller of Fagg, Lotspeich, Hoff & Bekey in a Rust core:

>>> import rrl
>>> net = rrl.Network(seed=0)          # 22 inputs, 250 features, 6 actions
>>> a = net.step([0.0] * 22)           # first step: nothing to learn from yet
>>> a = net.step([0.0] * 22, reward=0.8)
>>> sorted(net.last_step())
['action', 'f', 'g', 'prediction', 'r_internal', 'votes', 'winners', 'z']
"""

from __future__ import annotations

from ._rrl import PARAMETER_NAMES, STATE_KEYS, Network, __version__
from .config import NetworkConfig
from .errors import (
    CheckpointError,
    InvalidConfig,
    InvalidInput,
    InvalidState,
    NumericalError,
    RrlError,
    ShapeMismatch,
)

ACTIONS: tuple[str, ...] = ("LF", "SF", "RF", "LR", "SR", "RR")
"""SPEC 3's actions, by index: {Left, Straight, Right} x {Forward, Reverse}."""

__all__ = [
    "ACTIONS",
    "PARAMETER_NAMES",
    "STATE_KEYS",
    "CheckpointError",
    "InvalidConfig",
    "InvalidInput",
    "InvalidState",
    "Network",
    "NetworkConfig",
    "NumericalError",
    "RrlError",
    "ShapeMismatch",
    "__version__",
]

"""rrl: rapid reinforcement learning of reactive robot controllers.

The learning controller of Fagg, Lotspeich, Hoff & Bekey in a Rust core:

>>> import rrl
>>> net = rrl.Network(seed=0)          # 22 inputs, 250 features, 6 actions
>>> a = net.step([0.0] * 22)           # first step: nothing to learn from yet
>>> a = net.step([0.0] * 22, reward=0.8)
>>> sorted(net.last_step())
['action', 'f', 'g', 'prediction', 'r_internal', 'votes', 'winners', 'z']

The simulated car is a Gymnasium env, registered on import as ``rrl/CarSonar-v0``:

>>> import gymnasium as gym
>>> env = gym.make("rrl/CarSonar-v0", arena="lab")
>>> obs, info = env.reset(seed=0)
>>> a = net.step(obs)
"""

from __future__ import annotations

import gymnasium as _gym

from . import arenas
from ._rrl import (
    ACTION_DESCRIPTIONS,
    ACTION_NAMES,
    N_ACTIONS,
    N_RAW,
    PARAMETER_NAMES,
    SONAR_NAMES,
    STATE_KEYS,
    Arena,
    Coding,
    Network,
    Reading,
    Snapshot,
    StepOutcome,
    Teacher,
    VecWorld,
    World,
    __version__,
    car_config_names,
    render,
    validate_car_config,
)
from .config import PRESETS, NetworkConfig, Preset
from .envs import ENV_ID, CarEnv, CarVectorEnv
from .errors import (
    BlockedPose,
    CheckpointError,
    FileError,
    InvalidAction,
    InvalidArena,
    InvalidConfig,
    InvalidInput,
    InvalidRun,
    InvalidState,
    MissingArenaFile,
    MissingDependency,
    MissingFile,
    NumericalError,
    RrlError,
    RunExists,
    ShapeMismatch,
    SweepInterrupted,
    TooLarge,
)
from .experiment import ExperimentConfig, load_config
from .runs import Run, load, run
from .sweep import sweep

ACTIONS: tuple[str, ...] = tuple(ACTION_NAMES)
"""MODEL.md §3's actions, by index: {Left, Straight, Right} x {Forward, Reverse}."""

if ENV_ID not in _gym.registry:
    _gym.register(
        id=ENV_ID,
        entry_point="rrl.envs:make_car_env",
        vector_entry_point="rrl.envs:CarVectorEnv",
        max_episode_steps=2000,
    )

__all__ = [
    "ACTIONS",
    "ACTION_DESCRIPTIONS",
    "ACTION_NAMES",
    "ENV_ID",
    "N_ACTIONS",
    "N_RAW",
    "PARAMETER_NAMES",
    "PRESETS",
    "SONAR_NAMES",
    "STATE_KEYS",
    "Arena",
    "BlockedPose",
    "CarEnv",
    "CarVectorEnv",
    "CheckpointError",
    "Coding",
    "ExperimentConfig",
    "FileError",
    "InvalidAction",
    "InvalidArena",
    "InvalidConfig",
    "InvalidInput",
    "InvalidRun",
    "InvalidState",
    "MissingArenaFile",
    "MissingDependency",
    "MissingFile",
    "Network",
    "NetworkConfig",
    "NumericalError",
    "Preset",
    "Reading",
    "RrlError",
    "Run",
    "RunExists",
    "ShapeMismatch",
    "Snapshot",
    "StepOutcome",
    "SweepInterrupted",
    "Teacher",
    "TooLarge",
    "VecWorld",
    "World",
    "__version__",
    "arenas",
    "car_config_names",
    "load",
    "load_config",
    "render",
    "run",
    "sweep",
    "validate_car_config",
]

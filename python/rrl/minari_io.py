"""Recorded drives as Minari datasets (Farama's format for offline RL): an optional
extra (``pip install rrl[minari]``), imported only when used.

A drive (:mod:`rrl.demonstration`) is written as one Minari episode whose observations
are the raw readings, ``[bumper_front, bumper_rear, left, forward, right, up, rear]``
(float32; ``rrl.CarEnv(obs_mode="raw")``'s observation), whose actions are MODEL.md §3's
indices (``Discrete(6)``), and whose rewards are the teacher's R for each action. A
dataset is read back as a drive, ``[demonstration] source = "minari:<dataset_id>"``,
its raw readings coded by the network's own coding. A dataset whose observations are
not the seven raw readings (coded inputs of some network, images) or whose actions are
not ``Discrete(6)`` is refused, naming what does not match. Episodes are read in order
and joined: the step from one episode's last reading to the next one's first is
replayed as if it were one more step.

Datasets live where Minari keeps them (``MINARI_DATASETS_PATH``, by default
``~/.minari/datasets``).
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import _rrl
from .demonstration import SENSOR_COLUMNS, SONAR_COLUMNS, load_recording
from .errors import InvalidConfig

__all__ = ["read_minari", "write_minari"]

PREFIX = "minari:"
"""A demonstration source naming a Minari dataset: ``minari:<dataset_id>``."""


def _minari() -> Any:
    try:
        import minari
    except ImportError:
        raise InvalidConfig(
            "Minari datasets need the optional extra: pip install 'rrl[minari]'"
        ) from None
    return minari


def _spaces() -> tuple[Any, Any]:
    from gymnasium import spaces

    high = np.full(len(SENSOR_COLUMNS), np.inf, np.float32)
    high[:2] = 1.0
    obs = spaces.Box(np.zeros(len(SENSOR_COLUMNS), np.float32), high, dtype=np.float32)
    return obs, spaces.Discrete(6)


def write_minari(
    drive: pd.DataFrame | str | Path,
    dataset_id: str,
    *,
    teacher: str = "exploration",
    description: str | None = None,
) -> Any:
    """Write a drive (a table of :func:`rrl.demonstration.load_recording`'s format, a
    Parquet drive or a run folder) as the Minari dataset ``dataset_id``
    (``namespace/name-v0``); returns the ``MinariDataset``. The rewards are ``teacher``'s
    R for each action, computed from the reading after it."""
    minari = _minari()
    from minari.data_collector import EpisodeBuffer

    table = drive if isinstance(drive, pd.DataFrame) else load_recording(drive)
    if len(table) < 2:
        raise InvalidConfig("a drive needs at least 2 rows to make an episode")
    obs = np.column_stack([table[c].to_numpy(np.float32) for c in SENSOR_COLUMNS])
    actions = table["action"].to_numpy(np.int64)[:-1]
    t = _rrl.Teacher.load(teacher)
    rewards = [
        t.reinforcement(int(a), _rrl.Reading(bool(o[0]), bool(o[1]), [float(x) for x in o[2:]]))
        for a, o in zip(actions, obs[1:], strict=True)
    ]
    n = len(actions)
    buffer = EpisodeBuffer(
        id=0,
        observations=obs,
        actions=actions,
        rewards=rewards,
        terminations=[False] * n,
        truncations=[False] * (n - 1) + [True],
    )
    obs_space, act_space = _spaces()
    with warnings.catch_warnings():
        # Minari's advice (no eval_env: the data's own spaces serve) is not an error.
        warnings.filterwarnings("ignore", category=UserWarning, module="minari")
        return _create(minari, dataset_id, buffer, obs_space, act_space, description)


def _create(
    minari: Any, dataset_id: str, buffer: Any, obs_space: Any, act_space: Any, description: Any
) -> Any:
    return minari.create_dataset_from_buffers(
        dataset_id,
        [buffer],
        observation_space=obs_space,
        action_space=act_space,
        algorithm_name="rrl drive",
        data_format="arrow",  # pyarrow is rrl's own dependency; HDF5 would need h5py
        author="rrl",
        author_email="rrl@localhost",
        code_permalink="rrl: python/rrl/minari_io.py",
        description=description or "A drive of rrl's simulated car (raw readings, 6 actions)",
    )


def read_minari(dataset_id: str) -> pd.DataFrame:
    """The Minari dataset ``dataset_id`` as a drive table (the rows of
    :func:`rrl.demonstration.load_recording`), its episodes joined in order."""
    minari = _minari()
    try:
        ds = minari.load_dataset(dataset_id)
    except Exception as e:  # minari raises its own types for a missing dataset
        raise InvalidConfig(f"Minari dataset {dataset_id!r} does not load: {e}") from None
    obs_shape = getattr(ds.observation_space, "shape", None)
    if obs_shape != (len(SENSOR_COLUMNS),):
        raise InvalidConfig(
            f"Minari dataset {dataset_id!r} has observations of shape {obs_shape}; a drive "
            f"needs the {len(SENSOR_COLUMNS)} raw readings ({', '.join(SENSOR_COLUMNS)}), "
            "not inputs coded for some network"
        )
    n_actions = getattr(ds.action_space, "n", None)
    if n_actions != 6:
        raise InvalidConfig(
            f"Minari dataset {dataset_id!r} has action space {ds.action_space}; a drive "
            f"needs Discrete(6), the actions {', '.join(_rrl.ACTION_NAMES)}"
        )
    readings: list[np.ndarray] = []
    actions: list[np.ndarray] = []
    episodes = list(ds.iterate_episodes())
    for i, ep in enumerate(episodes):
        o = np.asarray(ep.observations, np.float32)
        a = np.asarray(ep.actions, np.int64)
        last = i == len(episodes) - 1
        # Each reading with the action chosen on it; the last episode's final reading
        # closes the drive (its action is never replayed).
        readings.append(o if last else o[: len(a)])
        actions.append(np.append(a, a[-1:]) if last else a)
    obs = np.concatenate(readings)
    table = pd.DataFrame(
        {
            "bumper_front": obs[:, 0] > 0.5,
            "bumper_rear": obs[:, 1] > 0.5,
            **{c: obs[:, 2 + i] for i, c in enumerate(SONAR_COLUMNS)},
            "action": np.concatenate(actions),
        }
    )
    return table

"""What a user would otherwise do with a demonstration: behavioural cloning of the
demonstrated steps into an SB3 PPO policy, then PPO on the car's own steps.

The counterpart of rrl's demonstrated step (MODEL.md §1.3) for
``benches/demonstration.py``. One car that never stops, as in :mod:`rrl.baselines.sb3`:

1. the demonstrated actions (a drive, e.g. the first steps of an ``rrl.run`` driven by
   ``wander``) are replayed on the car, which must retrace the drive's poses (the same
   arena, world seed and car), and the observations are recorded;
2. the policy network of a fresh PPO learns them by maximum likelihood (minibatches
   of the pairs, Adam, a small entropy bonus: what ``imitation``'s BC does);
3. PPO learns online for the rest of the budget, the car going on from where the
   drive left it (SB3's first ``reset`` does not move it back).

The metrics cover every step, demonstrated ones included (``demonstrated`` column),
like an ``rrl.run`` with a ``[demonstration]``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, SupportsFloat

import numpy as np
import pandas as pd

from .._rrl import Arena
from ..envs import CarEnv
from ..envs.common import Obs
from ..errors import InvalidConfig
from ..runs import world_seed
from .sb3 import PPOConfig, StepRecorder, _import_sb3, _metrics, _torch_threads, ppo_model

__all__ = ["BCConfig", "bc_ppo"]

POSE_TOLERANCE = 1e-4
"""How far (m) the replayed car may be from the drive's recorded position."""


@dataclass(frozen=True)
class BCConfig:
    """Behavioural cloning of the demonstrated pairs into PPO's policy network."""

    epochs: int = 50
    """Passes over the demonstrated pairs (300 pairs: 10 minibatches a pass)."""
    batch_size: int = 32
    """Pairs per gradient step (``imitation``'s BC: 32)."""
    learning_rate: float = 1e-3
    """Adam's step size (``imitation``'s BC: 1e-3)."""
    ent_weight: float = 1e-3
    """Weight of the policy's entropy in the loss (``imitation``'s BC: 1e-3): keeps
    some exploration for PPO afterwards."""


class _Continuing(StepRecorder):
    """A recorder whose resets after the first leave the car where it is: PPO's
    ``learn`` resets its env, and the car must go on from the end of the drive."""

    def __init__(self, env: CarEnv, seed: int) -> None:
        super().__init__(env, seed)
        self.last: Obs | None = None

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Obs, dict[str, Any]]:
        if self.last is not None:
            return self.last, {}
        obs, info = super().reset(seed=seed, options=options)
        self.last = obs
        return obs, info

    def step(self, action: Any) -> tuple[Obs, SupportsFloat, bool, bool, dict[str, Any]]:
        out = super().step(action)
        self.last = out[0]
        return out


def bc_ppo(
    arena: str | Arena,
    teacher: str,
    steps: int,
    seed: int,
    drive: pd.DataFrame,
    config: PPOConfig | None = None,
    bc: BCConfig | None = None,
) -> pd.DataFrame:
    """``steps`` steps in all: ``drive``'s actions (its ``action``, ``x`` and ``y``
    columns; an ``rrl.run``'s metrics) replayed and cloned, then PPO. Raises
    :class:`rrl.InvalidConfig` when the drive is longer than ``steps`` or the car does
    not retrace it."""
    cfg, bcc = config or PPOConfig(), bc or BCConfig()
    if len(drive) > steps:
        raise InvalidConfig(f"the drive has {len(drive)} steps, more than the {steps} in all")
    sb3, torch = _import_sb3()
    env = _Continuing(CarEnv(arena, teacher=teacher, obs_mode=cfg.obs_mode), world_seed(seed))
    obs, actions = _replay(env, drive)
    with _torch_threads(torch, cfg.torch_threads):
        model = ppo_model(sb3, env, cfg, seed)
        if len(actions):
            _clone(torch, model.policy, obs, actions, bcc, seed)
        if steps > len(drive):
            model.learn(total_timesteps=steps - len(drive))
    m = _metrics(env, steps)
    return m.assign(demonstrated=m["step"] < len(drive))


def _replay(
    env: _Continuing, drive: pd.DataFrame
) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    """Drive the car through ``drive``'s actions; the observation before each."""
    for col in ("action", "x", "y"):
        if col not in drive.columns:
            raise InvalidConfig(f"the drive has no `{col}` column")
    obs, _ = env.reset()
    seen: list[Obs] = []
    actions = drive["action"].to_numpy(dtype=np.int64)
    expected = drive[["x", "y"]].to_numpy(dtype=np.float64)
    for i, a in enumerate(actions):
        seen.append(obs)
        obs, *_, info = env.step(int(a))
        gap = float(np.hypot(*(np.asarray(info["pose"][:2], np.float64) - expected[i])))
        if gap > POSE_TOLERANCE:
            raise InvalidConfig(
                f"the car does not retrace the drive: {gap:.3g} m off at step {i} "
                "(another arena, world seed or car)"
            )
    width = int(np.asarray(obs).size)
    return np.asarray(seen, dtype=np.float32).reshape(len(seen), width), actions


def _clone(
    torch: Any,
    policy: Any,
    obs: np.ndarray[Any, Any],
    actions: Sequence[int] | np.ndarray[Any, Any],
    bc: BCConfig,
    seed: int,
) -> None:
    """Maximum likelihood of the demonstrated actions under ``policy`` (step 2)."""
    x = torch.tensor(np.array(obs, dtype=np.float32))
    y = torch.tensor(np.array(actions, dtype=np.int64))  # a copy: the drive is read-only
    opt = torch.optim.Adam(policy.parameters(), lr=bc.learning_rate)
    gen = torch.Generator().manual_seed(seed)
    policy.set_training_mode(True)
    for _ in range(bc.epochs):
        order = torch.randperm(len(y), generator=gen)
        for start in range(0, len(y), bc.batch_size):
            idx = order[start : start + bc.batch_size]
            dist = policy.get_distribution(x[idx])
            loss = -dist.log_prob(y[idx]).mean() - bc.ent_weight * dist.entropy().mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
    policy.set_training_mode(False)

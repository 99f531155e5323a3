"""Deep-RL baselines: Stable-Baselines3's DQN and PPO on ``rrl.CarEnv``.

An optional extra (``pip install 'rrl[sb3]'``: torch is a large install), imported
lazily: this module imports without it, and ``dqn``/``ppo`` raise
``rrl.MissingDependency`` (an ``ImportError``) naming the extra when it is missing.

Like :mod:`rrl.baselines.classic`, each learns online on one car that never stops (no
episodes: a ``CarEnv`` made directly never truncates), in the world seeded with
``runs.world_seed(seed)`` and judged by the same teacher, and returns metrics with
``rrl.baselines.COLUMNS``, one row per environment step *of training*: the paper measures
online learning performance, so there is no separate evaluation. The rows are
recorded by a wrapper around the env, exploration included.

SB3's defaults cannot learn within 2000 steps (DQN starts learning after 100 steps
but updates its target network every 10,000; PPO collects 2048 steps before its first
update), so the configs below are tuned for a small budget; each field says why.
Schedules are in steps, not fractions of the budget, so a longer budget keeps them.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, SupportsFloat

import gymnasium as gym
import pandas as pd

from .._rrl import Arena
from ..envs import CarEnv
from ..envs.common import Obs
from ..errors import MissingDependency
from ..runs import world_seed
from .classic import COLUMNS, Row

__all__ = ["DQNConfig", "PPOConfig", "dqn", "ppo"]

INSTALL_HINT = "pip install 'rrl[sb3]'"


@dataclass(frozen=True)
class DQNConfig:
    """SB3 DQN settings for a budget of about 2000 steps (SB3's default in brackets)."""

    learning_rate: float = 1e-3
    """Adam's step size [1e-4]: larger, for few updates."""
    buffer_size: int = 10_000
    """Replay buffer (transitions) [1e6]: holds a 2000-step run whole, and the recent
    past of a longer one."""
    learning_starts: int = 100
    """Steps of random actions before the first update [100]."""
    batch_size: int = 32
    """Transitions per gradient step [32]."""
    gamma: float = 0.85
    """Discount [0.99]: the same as rrl's lambda_ and the tabular baselines'."""
    train_freq: int = 1
    """Steps between updates [4]: one gradient step per environment step."""
    gradient_steps: int = 1
    """Gradient steps per update [1]."""
    target_update_interval: int = 100
    """Steps between copies to the target network [10,000]: with SB3's default the
    target would never move within 2000 steps."""
    exploration_steps: int = 500
    """Steps over which epsilon falls linearly from ``exploration_initial_eps`` to
    ``exploration_final_eps`` [10% of the budget]."""
    exploration_initial_eps: float = 1.0
    """Epsilon at the start [1.0]."""
    exploration_final_eps: float = 0.05
    """Epsilon after the decay [0.05]."""
    net_arch: tuple[int, ...] = (64, 64)
    """Hidden layers of the Q-network [(64, 64)]."""
    obs_mode: str = "coded"
    """``CarEnv``'s observation: ``coded`` is the 22 inputs rrl's network sees."""
    torch_threads: int = 1
    """torch's intra-op threads during the run (restored after): the network is tiny,
    more threads only add overhead, and one keeps runs reproducible."""


@dataclass(frozen=True)
class PPOConfig:
    """SB3 PPO settings for a budget of about 2000 steps (SB3's default in brackets)."""

    learning_rate: float = 1e-3
    """Adam's step size [3e-4]: larger, for few updates."""
    n_steps: int = 64
    """Steps collected per update [2048]: SB3's default is more than the whole budget;
    64 gives about 30 updates in 2000 steps."""
    batch_size: int = 32
    """Minibatch [64]: two per rollout."""
    n_epochs: int = 10
    """Passes over each rollout [10]."""
    gamma: float = 0.85
    """Discount [0.99]: the same as rrl's lambda_ and the tabular baselines'."""
    gae_lambda: float = 0.9
    """GAE's lambda [0.95]."""
    clip_range: float = 0.2
    """PPO's clipping [0.2]."""
    ent_coef: float = 0.01
    """Entropy bonus [0.0]: keeps some exploration while the policy is young."""
    net_arch: tuple[int, ...] = (64, 64)
    """Hidden layers of the policy and of the value network, each [(64, 64)]."""
    obs_mode: str = "coded"
    """``CarEnv``'s observation: ``coded`` is the 22 inputs rrl's network sees."""
    torch_threads: int = 1
    """torch's intra-op threads during the run (restored after); see ``DQNConfig``."""


class StepRecorder(gym.Wrapper[Obs, Any, Obs, Any]):
    """Records ``rrl.baselines.COLUMNS`` for every step, and seeds the world on the first
    reset with the given seed, whatever seed the caller passes."""

    def __init__(self, env: CarEnv, seed: int) -> None:
        super().__init__(env)
        self.rows: list[Row] = []
        self._first_seed: int | None = seed

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Obs, dict[str, Any]]:
        first, self._first_seed = self._first_seed, None
        return self.env.reset(seed=first if first is not None else seed, options=options)

    def step(self, action: Any) -> tuple[Obs, SupportsFloat, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        x, y, heading = (float(v) for v in info["pose"])
        row = (len(self.rows), float(reward), int(action), bool(info["hit"]))
        self.rows.append(
            (*row, bool(info["bumper_front"]), bool(info["bumper_rear"]), x, y, heading)
        )
        return obs, reward, terminated, truncated, info


def _import_sb3() -> Any:
    try:
        import stable_baselines3
        import torch
    except ImportError as exc:
        raise MissingDependency(
            f"the deep-RL baselines need stable-baselines3 and torch: {INSTALL_HINT} ({exc})"
        ) from exc
    return stable_baselines3, torch


@contextmanager
def _torch_threads(torch: Any, n: int) -> Iterator[None]:
    before = torch.get_num_threads()
    torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def _env(arena: str | Arena, teacher: str, seed: int, obs_mode: str) -> StepRecorder:
    car = CarEnv(arena, teacher=teacher, obs_mode=obs_mode)  # never truncates
    return StepRecorder(car, world_seed(seed))


def _metrics(env: StepRecorder, steps: int) -> pd.DataFrame:
    return pd.DataFrame(env.rows[:steps], columns=list(COLUMNS))


def dqn(
    arena: str | Arena = "room",
    teacher: str = "policy3b",
    steps: int = 2000,
    seed: int = 0,
    config: DQNConfig | None = None,
) -> pd.DataFrame:
    """Train SB3's DQN online for ``steps`` environment steps; per-step metrics."""
    cfg = config or DQNConfig()
    sb3, torch = _import_sb3()
    env = _env(arena, teacher, seed, cfg.obs_mode)
    with _torch_threads(torch, cfg.torch_threads):
        model = sb3.DQN(
            "MlpPolicy",
            env,
            learning_rate=cfg.learning_rate,
            buffer_size=cfg.buffer_size,
            learning_starts=cfg.learning_starts,
            batch_size=cfg.batch_size,
            gamma=cfg.gamma,
            train_freq=cfg.train_freq,
            gradient_steps=cfg.gradient_steps,
            target_update_interval=cfg.target_update_interval,
            exploration_fraction=min(1.0, cfg.exploration_steps / max(1, steps)),
            exploration_initial_eps=cfg.exploration_initial_eps,
            exploration_final_eps=cfg.exploration_final_eps,
            policy_kwargs={"net_arch": list(cfg.net_arch)},
            seed=seed,
            device="cpu",
            verbose=0,
        )
        model.learn(total_timesteps=steps)
    return _metrics(env, steps)


def ppo(
    arena: str | Arena = "room",
    teacher: str = "policy3b",
    steps: int = 2000,
    seed: int = 0,
    config: PPOConfig | None = None,
) -> pd.DataFrame:
    """Train SB3's PPO online for ``steps`` environment steps; per-step metrics (PPO
    collects whole rollouts, so it may step up to ``n_steps - 1`` more; those rows are
    dropped)."""
    cfg = config or PPOConfig()
    sb3, torch = _import_sb3()
    env = _env(arena, teacher, seed, cfg.obs_mode)
    with _torch_threads(torch, cfg.torch_threads):
        model = ppo_model(sb3, env, cfg, seed)
        model.learn(total_timesteps=steps)
    return _metrics(env, steps)


def ppo_model(sb3: Any, env: gym.Env[Any, Any], cfg: PPOConfig, seed: int) -> Any:
    """SB3's PPO on ``env`` with the settings of ``cfg``."""
    return sb3.PPO(
        "MlpPolicy",
        env,
        learning_rate=cfg.learning_rate,
        n_steps=cfg.n_steps,
        batch_size=cfg.batch_size,
        n_epochs=cfg.n_epochs,
        gamma=cfg.gamma,
        gae_lambda=cfg.gae_lambda,
        clip_range=cfg.clip_range,
        ent_coef=cfg.ent_coef,
        policy_kwargs={"net_arch": list(cfg.net_arch)},
        seed=seed,
        device="cpu",
        verbose=0,
    )

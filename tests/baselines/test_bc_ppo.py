"""Behavioural cloning then PPO (``rrl.baselines.bc_ppo``), the comparison for rrl's
demonstrated step: the drive is replayed on the same car, cloned, and PPO goes on."""

from __future__ import annotations

import numpy as np
import pytest

import rrl

pytest.importorskip("stable_baselines3")

from rrl.baselines import bc_ppo as bp
from rrl.baselines.sb3 import PPOConfig
from rrl.runs import world_seed


def drive(steps: int, seed: int = 1000) -> rrl.Run:
    return rrl.run(
        "exploration",
        seed=seed,
        steps=steps,
        demonstration__source="wander",
        demonstration__steps=steps,
    )


def test_the_drive_is_replayed_then_ppo_drives_the_rest_of_the_budget() -> None:
    d = drive(100)
    m = bp.bc_ppo(d.config.arena_spec(), "exploration", 200, 1000, d.metrics, PPOConfig(n_steps=32))
    assert len(m) == 200 and int(m["demonstrated"].sum()) == 100
    assert m["action"].head(100).tolist() == d.metrics["action"].tolist()
    np.testing.assert_allclose(m["x"].head(100), d.metrics["x"], atol=1e-5)
    # PPO goes on from where the drive left the car: its first step starts there.
    step = float(np.hypot(m["x"][100] - m["x"][99], m["y"][100] - m["y"][99]))
    assert step < 0.5


def test_a_drive_of_another_world_is_refused_naming_the_step() -> None:
    d = drive(20)
    maze = rrl.arenas.family("maze", seed=3)
    with pytest.raises(rrl.InvalidConfig, match=r"does not retrace the drive: .* at step 0"):
        bp.bc_ppo(maze, "exploration", 40, 1000, d.metrics)


def test_a_drive_longer_than_the_budget_or_without_actions_is_refused() -> None:
    d = drive(30)
    with pytest.raises(rrl.InvalidConfig, match="more than the 20"):
        bp.bc_ppo(d.config.arena_spec(), "exploration", 20, 1000, d.metrics)
    with pytest.raises(rrl.InvalidConfig, match="`action`"):
        bp.bc_ppo(d.config.arena_spec(), "exploration", 40, 1000, d.metrics.drop(columns="action"))


def test_cloning_makes_the_demonstrated_actions_the_policys_likeliest() -> None:
    import stable_baselines3 as sb3
    import torch

    from rrl.envs import CarEnv

    d = drive(300)
    env = bp._Continuing(
        CarEnv(d.config.arena_spec(), teacher="exploration", obs_mode="coded"), world_seed(1000)
    )
    obs, actions = bp._replay(env, d.metrics)
    model = bp.ppo_model(sb3, env, PPOConfig(), 0)

    def agreement() -> float:
        with torch.no_grad():
            dist = model.policy.get_distribution(torch.as_tensor(obs))
            best = dist.distribution.probs.argmax(dim=1).numpy()
        return float((best == actions).mean())

    before = agreement()
    bp._clone(torch, model.policy, obs, actions, bp.BCConfig(), 0)
    assert agreement() > max(0.6, before + 0.2)


def test_with_no_demonstrated_steps_it_is_ppo_alone() -> None:
    d = drive(1)
    m = bp.bc_ppo(d.config.arena_spec(), "exploration", 64, 1000, d.metrics.head(0))
    assert len(m) == 64 and not m["demonstrated"].any()

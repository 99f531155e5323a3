"""Closed-loop runs: metrics, determinism, save/load, Python teachers, learning."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rrl
from rrl.runs import COLUMNS, load


def test_run_metrics_have_one_row_per_step_and_the_documented_columns() -> None:
    r = rrl.run("collision", seed=1, steps=300)
    m = r.metrics
    assert list(m.columns) == list(COLUMNS) and len(m) == 300
    assert set(m["action"].unique()) <= set(range(6))
    assert set(m["reward"].unique()) <= {-1.0, 0.8}  # policy 3B
    assert (m["reward"] == -1.0).equals(m["hit"])
    assert (m["hit"] == (m["bumper_front"] | m["bumper_rear"])).all()
    assert m["r_internal"].iloc[0] == 0.0  # nothing learned on the first step
    assert isinstance(r.network, rrl.Network) and r.config.seed == 1


def test_same_seed_same_run_and_different_seed_differs() -> None:
    a = rrl.run("collision", seed=4, steps=200).metrics
    b = rrl.run("collision", seed=4, steps=200).metrics
    c = rrl.run("collision", seed=5, steps=200).metrics
    assert a.equals(b)
    assert not a.equals(c)


def test_save_load_round_trip(tmp_path: Path) -> None:
    r = rrl.run("collision", seed=2, steps=150, record_g=True)
    assert r.g is not None and r.g.shape == (150, r.config.network.n_features)
    r.save(tmp_path / "run")
    back = load(tmp_path / "run")
    assert back.config == r.config
    assert back.metrics.equals(r.metrics)
    for k, v in r.network.state().items():
        np.testing.assert_array_equal(back.network.state()[k], v, err_msg=k)
    assert back.g is not None and np.array_equal(back.g, r.g)
    with pytest.raises(rrl.RrlError, match="not a run directory"):
        load(tmp_path)


def policy3b(action: int, reading: rrl.Reading) -> float:
    return -1.0 if reading.hit else 0.8


def test_a_python_teacher_gives_the_same_run_as_the_rust_one() -> None:
    rust = rrl.run("collision", seed=3, steps=120).metrics
    py = rrl.run("collision", seed=3, steps=120, teacher=policy3b).metrics
    assert rust.equals(py)


def test_episodes_reset_the_car_and_the_traces() -> None:
    m = rrl.run("collision", seed=0, steps=100, episode_steps=40).metrics
    assert list(m["episode"].unique()) == [0, 1, 2]
    assert (m.loc[m["step"].isin([0, 40, 80]), "r_internal"] == 0).all()


def test_staged_teacher_switches_when_the_hit_rate_is_low() -> None:
    m = rrl.run("staged", seed=1, steps=600).metrics
    stages = m["stage"].to_numpy()
    assert stages[0] == 0 and (stages == 1).any(), "the schedule never switched"
    t = int(np.argmax(stages == 1))
    assert t >= 100 and m["hit"].iloc[t - 100 : t].mean() < 0.05
    assert (stages[t:] == 1).all()
    assert set(m["reward"].iloc[t:].unique()) <= {-1.0, 0.3, 0.1, -0.8}  # exploration
    assert set(m["reward"].iloc[:t].unique()) <= {-1.0, 0.8}  # policy 3B


def test_a_python_teacher_cannot_replace_a_staged_schedule() -> None:
    with pytest.raises(rrl.InvalidConfig, match="stages"):
        rrl.run("staged", steps=10, teacher=policy3b)


def test_a_loaded_run_continues_like_the_original(tmp_path: Path) -> None:
    r = rrl.run("collision", seed=6, steps=100)
    r.save(tmp_path / "run")
    back = load(tmp_path / "run")
    x = np.linspace(0, 1, 22, dtype=np.float32)
    assert [r.network.step(x, 0.8) for _ in range(20)] == [
        back.network.step(x, 0.8) for _ in range(20)
    ]


def random_policy_hit_rate(seeds: range, steps: int = 1000) -> float:
    """Mean hit rate of uniformly random actions in `room` (about 0.14)."""
    rates = []
    for seed in seeds:
        world = rrl.World("room", seed=seed)
        rng = np.random.default_rng(seed)
        rates.append(np.mean([world.step(int(rng.integers(6))).hit for _ in range(steps)]))
    return float(np.mean(rates))


def learned_hit_rates(seeds: range, preset: str = "paper") -> list[float]:
    """Hit rate over the last 200 of 1000 steps of policy 3B in `room`, per seed."""
    return [
        float(
            rrl.run("collision", seed=s, steps=1000, preset=preset).metrics["hit"].tail(200).mean()
        )
        for s in seeds
    ]


def test_learning_beats_a_random_policy_on_at_least_8_of_10_seeds() -> None:
    # The statistical learning test: 1000 steps of policy 3B in `room` with the paper's
    # parameters; the hit rate over the last 200 steps must be well below a random
    # policy's (half of it or less) in 8 of 10 seeds. 8 pass since glancing contacts
    # slide (7 before: a car wedged across a corner stayed there; DEVIATIONS.md).
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(10))
    assert sum(h <= 0.5 * random_rate for h in learned) >= 8, (random_rate, learned)


def test_learning_beats_a_random_policy_on_most_of_40_seeds() -> None:
    # The same criterion over 40 seeds: 33 of 40 runs end with a hit rate at most half
    # a random policy's (runs are deterministic, so this is a fixed measurement).
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(40))
    assert 0.10 < random_rate < 0.2, random_rate
    assert sum(h <= 0.5 * random_rate for h in learned) >= 30, (random_rate, learned)


def test_with_the_robust_preset_learning_beats_a_random_policy_on_8_of_10_seeds() -> None:
    # The default preset: 10 of seeds 0-9 pass, and 40 of seeds 0-39.
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(10), preset="robust")
    assert sum(h <= 0.5 * random_rate for h in learned) >= 8, (random_rate, learned)


def test_with_the_fast_predictor_preset_learning_beats_a_random_policy_on_8_of_10_seeds() -> None:
    # Issue 4's test with the shipped `fast-predictor` preset (the paper's parameters,
    # mu = 0.05; rrl.PRESETS says why): 10 of seeds 0-9 pass, and 40 of seeds 0-39.
    random_rate = random_policy_hit_rate(range(10))
    learned = learned_hit_rates(range(10), preset="fast-predictor")
    assert sum(h <= 0.5 * random_rate for h in learned) >= 8, (random_rate, learned)

"""The baselines run on the same world and teacher, learn, and keep one metrics contract."""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd
import pytest

import rrl
from rrl import analysis, baselines
from rrl.baselines import sb3 as baselines_sb3
from rrl.baselines.tile_coding import TileCoder, TileCoding
from rrl.runs import world_seed


def check_contract(m: pd.DataFrame, steps: int) -> None:
    assert tuple(m.columns) == baselines.COLUMNS and len(m) == steps
    assert m["step"].tolist() == list(range(steps))
    assert set(m["reward"].unique()) <= {-1.0, 0.8}
    assert m["action"].between(0, 5).all()
    assert (m["hit"] == (m["bumper_front"] | m["bumper_rear"])).all()
    assert (m.loc[m["hit"], "reward"] == -1.0).all()  # policy 3B


def test_q_learning_metrics_and_determinism() -> None:
    a = baselines.q_learning(steps=300, seed=3)
    b = baselines.q_learning(steps=300, seed=3)
    assert a.equals(b)
    check_contract(a, 300)


def test_q_learning_ends_with_fewer_hits_than_it_started_with() -> None:
    runs = [baselines.q_learning(steps=2000, seed=s) for s in range(4)]
    first = np.mean([m["hit"].head(200).mean() for m in runs])
    last = np.mean([m["hit"].tail(200).mean() for m in runs])
    assert last < 0.5 * first, (first, last)
    assert all(analysis.steps_to_competence(m) is not None for m in runs)


def test_sarsa_lambda_metrics_and_determinism() -> None:
    a = baselines.sarsa_lambda(steps=300, seed=3)
    b = baselines.sarsa_lambda(steps=300, seed=3)
    assert a.equals(b)
    assert not a.equals(baselines.sarsa_lambda(steps=300, seed=4))
    check_contract(a, 300)


def test_sarsa_lambda_hits_far_less_than_the_same_agent_without_learning() -> None:
    # With alpha = 0 the greedy action is always LF, which keeps hitting the walls
    # (10-50% of the last 500 steps); a learner that works ends below 3%.
    frozen = baselines.SarsaLambdaConfig(alpha=0.0)
    learnt = [baselines.sarsa_lambda(steps=2000, seed=s) for s in range(4)]
    static = [baselines.sarsa_lambda(steps=2000, seed=s, config=frozen) for s in range(4)]
    last = np.mean([m["hit"].tail(500).mean() for m in learnt])
    ref = np.mean([m["hit"].tail(500).mean() for m in static])
    assert last < 0.03 and last < 0.2 * ref, (last, ref)


@pytest.mark.parametrize(
    ("x", "expected"),
    [
        ([0.1, 0.9], [3, 29]),  # the module's doctest
        ([0.0, 0.0], [0, 25]),
        ([1.0, 1.0], [24, 49]),  # the top corner, in the extra interval
        ([-5.0, 7.0], [4, 29]),  # clipped to the box: same as (0, 1)
    ],
)
def test_tile_coder_indices(x: list[float], expected: list[int]) -> None:
    coder = TileCoder(low=(0.0, 0.0), high=(1.0, 1.0), tiles=4, tilings=2)
    assert coder.active(x).tolist() == expected


def test_tile_coder_generalises_locally() -> None:
    coder = TileCoder(low=(0.0,) * 3, high=(3.0,) * 3, tiles=4, tilings=8)
    rng = np.random.default_rng(0)
    for x in rng.uniform(0, 3, (50, 3)):
        tiles = coder.active(x)
        assert len(tiles) == 8 and len(set(tiles.tolist())) == 8
        assert ((tiles >= 0) & (tiles < coder.n_features)).all()
        near = coder.active(x + 0.01)
        far = coder.active((x + 1.5) % 3.0)
        assert np.sum(tiles == near) >= 5 and np.sum(tiles == far) == 0


def test_tile_coding_offsets_each_coder() -> None:
    a = TileCoder((0.0,), (1.0,), tiles=2, tilings=2)
    b = TileCoder((0.0, 0.0), (1.0, 1.0), tiles=2, tilings=3)
    coding = TileCoding((((1,), a), ((0, 2), b)))
    assert coding.n_features == 6 + 27 and coding.n_active == 5
    idx = coding.active([0.2, 0.7, 0.9])
    assert idx[:2].tolist() == a.active([0.7]).tolist()
    assert idx[2:].tolist() == (b.active([0.2, 0.9]) + 6).tolist()


@pytest.mark.parametrize(
    "kwargs",
    [
        {"low": (0.0,), "high": (0.0,), "tiles": 2, "tilings": 2},
        {"low": (0.0,), "high": (1.0, 1.0), "tiles": 2, "tilings": 2},
        {"low": (), "high": (), "tiles": 2, "tilings": 2},
        {"low": (0.0,), "high": (1.0,), "tiles": 0, "tilings": 2},
        {"low": (0.0,), "high": (1.0,), "tiles": 2, "tilings": 0},
    ],
)
def test_tile_coder_rejects_bad_settings(kwargs: dict[str, object]) -> None:
    with pytest.raises(rrl.InvalidConfig):
        TileCoder(**kwargs)  # type: ignore[arg-type]


def test_sb3_recorder_seeds_the_world_as_the_other_baselines_do() -> None:
    car = rrl.CarEnv("room")
    env = baselines_sb3.StepRecorder(car, world_seed(7))
    env.reset(seed=123)  # SB3 passes its own seed: the first reset ignores it
    assert car.world.pose == rrl.World("room", seed=world_seed(7)).pose
    env.step(np.int64(1))
    check_contract(pd.DataFrame(env.rows, columns=list(baselines.COLUMNS)), 1)
    assert env.rows[0][2] == 1 and env.rows[0][6:] == pytest.approx(car.world.pose)


def test_sb3_baselines_name_the_extra_when_it_is_missing(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)
    with pytest.raises(rrl.MissingDependency, match=r"rrl\[sb3\]"):
        baselines_sb3.dqn(steps=10)


@pytest.mark.parametrize("method", ["dqn", "ppo"])
def test_sb3_baselines_metrics_and_determinism(method: str) -> None:
    pytest.importorskip("stable_baselines3")
    run = getattr(baselines_sb3, method)
    a = run(steps=150, seed=2)  # DQN updates from step 100; PPO after each 64 steps
    b = run(steps=150, seed=2)
    check_contract(a, 150)
    assert a.equals(b)

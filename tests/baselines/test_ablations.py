"""The localist and backprop controllers of the study: contract, determinism, the
localist network's one-hot code, and learning."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
import pytest

from rrl import analysis
from rrl.baselines import ablations

Controller = Callable[..., pd.DataFrame]
CONTROLLERS = [ablations.localist, ablations.backprop]


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize(("arena", "teacher"), [("room", "policy3b"), ("lab", "policy1")])
def test_metrics_have_the_baseline_columns_and_one_row_per_step(
    controller: Controller, arena: str, teacher: str
) -> None:
    m = controller(arena=arena, teacher=teacher, steps=150, seed=2)
    assert tuple(m.columns[: len(ablations.COLUMNS)]) == ablations.COLUMNS
    assert len(m) == 150 and list(m["step"]) == list(range(150))
    assert set(m["action"].unique()) <= set(range(6))
    assert (m["hit"] == (m["bumper_front"] | m["bumper_rear"])).all()
    hit_reward = -1.0 if teacher in ("policy3b", "policy1") else None
    assert (m["reward"] == hit_reward).equals(m["hit"])
    assert np.isfinite(m.drop(columns=["hit", "bumper_front", "bumper_rear"])).all().all()


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_same_seed_same_run_and_different_seed_differs(controller: Controller) -> None:
    a = controller(steps=200, seed=4)
    assert a.equals(controller(steps=200, seed=4))
    assert not a.equals(controller(steps=200, seed=5))


def test_the_localist_run_has_exactly_one_active_feature_per_step() -> None:
    m = ablations.localist(steps=400, seed=1)
    assert (m["n_winners"] == 1).all() and (m["n_active"] == 1).all()
    assert m["state"].nunique() >= 3  # the car visits several states
    assert (m["r_internal"] != 0.0).any()  # and the predictor learns


def test_the_localist_network_codes_each_state_by_its_own_feature_and_w_stays_put() -> None:
    cfg = ablations.LocalistConfig()
    n = cfg.n_states
    net = ablations.localist_network(cfg, seed=0)
    rng = np.random.default_rng(0)
    reward = None
    for s in rng.integers(n, size=300):
        x = np.zeros(n, np.float32)
        x[s] = 1.0
        net.step(x, reward)
        report = net.last_step()
        assert np.flatnonzero(report["winners"]).tolist() == [s]
        assert np.flatnonzero(report["g"]).tolist() == [s]
        # G is the one-hot code: its one value is W_ss = 1 within an f32 rounding (the
        # core normalises a column by multiplying with its sum's reciprocal)
        np.testing.assert_allclose(report["g"][s], 1.0, rtol=2**-23)
        reward = float(rng.choice([-1.0, 0.8]))
    state = net.state()
    assert (state["w_in"][~np.eye(n, dtype=bool)] == 0.0).all()
    np.testing.assert_allclose(np.diag(state["w_in"]), 1.0, rtol=2**-23)
    assert not np.allclose(state["w_out"], 1.0 / 6)  # W' did learn
    assert np.count_nonzero(state["pred_w"]) > 0  # and so did the predictor


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_ends_with_fewer_hits_than_it_started_with(controller: Controller) -> None:
    runs = [controller(steps=2000, seed=s) for s in range(4)]
    first = np.mean([m["hit"].head(200).mean() for m in runs])
    last = np.mean([m["hit"].tail(200).mean() for m in runs])
    assert last < 0.5 * first, (first, last)
    assert sum(analysis.steps_to_competence(m) is not None for m in runs) >= 3

"""rrl.Network: the step, its breakdown, determinism, inputs of every accepted kind."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import rrl

REPORT_KEYS = {"z", "f", "winners", "g", "votes", "r_internal", "prediction", "action"}


def inputs(t: int) -> np.ndarray:
    rng = np.random.default_rng(t)
    return rng.uniform(0, 1, 22).astype(np.float32)


def run(net: rrl.Network, steps: int) -> list[int]:
    actions, reward = [], None
    for t in range(steps):
        a = net.step(inputs(t), reward)
        reward = 0.8 if a < 3 else -1.0
        actions.append(a)
    return actions


def test_step_returns_an_action_and_last_step_has_the_breakdown() -> None:
    net = rrl.Network(seed=1)
    with pytest.raises(rrl.RrlError, match="no step"):
        net.last_step()
    a = net.step(inputs(0))
    assert isinstance(a, int) and 0 <= a < 6
    rep = net.last_step()
    assert set(rep) == REPORT_KEYS
    assert rep["action"] == a
    assert rep["r_internal"] == 0.0  # nothing to learn from on the first step
    for key, dtype in [("z", np.float32), ("f", np.float32), ("g", np.float32), ("winners", bool)]:
        assert rep[key].shape == (250,) and rep[key].dtype == dtype
    assert rep["votes"].shape == (6,)
    assert int(np.argmax(rep["votes"])) == a
    assert np.all(rep["f"][rep["winners"]] > 0)
    net.step(inputs(1), 0.8)
    assert net.last_step()["r_internal"] != 0.0


def test_same_seed_same_run_and_copy_continues_identically() -> None:
    a, b = rrl.Network(seed=7), rrl.Network(seed=7)
    assert run(a, 100) == run(b, 100)
    c = copy.deepcopy(a)
    assert run(a, 50) == run(c, 50)
    for k, v in a.state().items():
        np.testing.assert_array_equal(v, c.state()[k], err_msg=k)
    assert run(rrl.Network(seed=8), 100) != run(rrl.Network(seed=7), 100)


@pytest.mark.parametrize(
    "x",
    [
        np.full(22, 0.5, np.float32),
        np.full(22, 0.5, np.float64),
        [0.5] * 22,
        tuple([0.5] * 22),
        np.full(44, 0.5, np.float32)[::2],  # non-contiguous
    ],
    ids=["f32", "f64", "list", "tuple", "strided"],
)
def test_every_array_like_gives_the_same_step(x: object) -> None:
    ref = rrl.Network(seed=3)
    ref.step(np.full(22, 0.5, np.float32))
    net = rrl.Network(seed=3)
    net.step(x)  # type: ignore[arg-type]
    np.testing.assert_array_equal(net.last_step()["z"], ref.last_step()["z"])


def test_act_does_not_learn() -> None:
    net = rrl.Network(seed=2)
    run(net, 20)
    before = net.state()
    net.act(inputs(99))
    after = net.state()
    for k in before:
        np.testing.assert_array_equal(before[k], after[k], err_msg=k)


def test_reset_traces_clears_traces_keeps_weights() -> None:
    net = rrl.Network(seed=4)
    run(net, 30)
    w = net.state()["w_in"]
    net.reset_traces()
    s = net.state()
    assert not s["has_prev"] and s["p"] == 0
    for k in ("elig_in", "elig_out", "pred_trace", "g"):
        assert not s[k].any(), k
    np.testing.assert_array_equal(s["w_in"], w)


def test_learning_keeps_the_spec_invariants() -> None:
    net = rrl.Network(seed=5)
    run(net, 300)
    s = net.state()
    np.testing.assert_allclose(s["w_in"].sum(axis=0), 1.0, atol=1e-4)
    np.testing.assert_allclose(s["w_out"].sum(axis=1), 1.0, atol=1e-4)
    assert (s["w_in"] >= 0).all() and not s["w_in"][~s["mask_in"]].any()
    m = net.plasticity()
    assert ((m > 0) & (m <= 1)).all()


def test_both_layouts_give_the_same_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """W and e stored dense or packed (RRL_LAYOUT) give the same actions and state bits."""
    runs = []
    for layout in ("dense", "packed"):
        monkeypatch.setenv("RRL_LAYOUT", layout)
        net = rrl.Network(seed=3)
        assert net.layout == layout
        rng = np.random.default_rng(0)
        actions = [
            net.step(rng.random(22, dtype=np.float32), 0.8 if t % 5 else -1.0) for t in range(300)
        ]
        runs.append((actions, net.state()))
    (a0, s0), (a1, s1) = runs
    assert a0 == a1
    for key in s0:
        np.testing.assert_array_equal(s0[key], s1[key], err_msg=key)


def test_sizes_and_params_are_honoured() -> None:
    net = rrl.Network(n_inputs=5, n_features=30, n_actions=3, seed=0, alpha=0.2, lambda_=0.5)
    assert (net.n_inputs, net.n_features, net.n_actions) == (5, 30, 3)
    assert net.config["alpha"] == pytest.approx(0.2)
    assert net.config["lambda_"] == pytest.approx(0.5)
    assert 0 <= net.step([0.1] * 5) < 3
    assert "n_features=30" in repr(net)


def test_networks_are_not_picklable() -> None:
    import pickle

    with pytest.raises(rrl.RrlError, match="not picklable"):
        pickle.dumps(rrl.Network())


def test_action_names_come_from_the_core_once() -> None:
    # MODEL.md §3: LF, SF, RF, LR, SR, RR; the package and its figures use the core's list.
    from rrl.plots import _common

    assert rrl.ACTIONS == tuple(rrl.ACTION_NAMES) == ("LF", "SF", "RF", "LR", "SR", "RR")
    assert len(rrl.ACTION_DESCRIPTIONS) == rrl.N_ACTIONS
    assert rrl.ACTION_DESCRIPTIONS[1] == "straight forward"
    assert _common.ACTION_NAMES == rrl.ACTIONS
    assert _common.ACTION_LABELS == tuple(rrl.ACTION_DESCRIPTIONS)

"""state() / set_state(): exactly MODEL.md §1.1's keys, round trips, and named errors."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import rrl

SHAPES = {
    "w_in": ((22, 250), np.float32),
    "mask_in": ((22, 250), np.bool_),
    "w_out": ((250, 6), np.float32),
    "mask_out": ((250, 6), np.bool_),
    "elig_in": ((22, 250), np.float32),
    "elig_out": ((250, 6), np.float32),
    "max_z": ((250,), np.float32),
    "pred_w": ((250,), np.float32),
    "pred_trace": ((250,), np.float32),
    "solid": ((250,), np.float32),
    "g": ((250,), np.float32),
    "p": ((), np.float32),
    "has_prev": ((), np.bool_),
    "action": ((), np.int64),
}


def trained(seed: int = 0, steps: int = 50) -> rrl.Network:
    net = rrl.Network(seed=seed)
    rng = np.random.default_rng(seed)
    r = None
    for _ in range(steps):
        a = net.step(rng.uniform(0, 1, 22).astype(np.float32), r)
        r = 0.8 if a != 4 else -1.0
    return net


def test_state_has_exactly_the_spec_keys_shapes_and_dtypes() -> None:
    s = trained().state()
    assert list(s) == list(SHAPES) == rrl.STATE_KEYS
    for k, (shape, dtype) in SHAPES.items():
        assert s[k].shape == shape and s[k].dtype == dtype, k


def test_fresh_state_follows_eq_6_and_7() -> None:
    s = rrl.Network(seed=3).state()
    b = s["mask_in"].sum(axis=0)
    assert (b >= 1).all()
    np.testing.assert_allclose(s["w_in"], np.where(s["mask_in"], 1.0 / b, 0.0), rtol=1e-6)
    assert s["mask_out"].all()  # p_out = 1
    np.testing.assert_allclose(s["w_out"], 1.0 / 6, rtol=1e-6)
    assert s["action"] == -1 and not s["has_prev"]
    assert 0.25 < s["mask_in"].mean() < 0.45  # p_in = 0.35


def test_set_state_round_trip_continues_identically() -> None:
    a = trained(1)
    b = rrl.Network(seed=99)
    b.set_state(a.state())
    # Same state; the generators differ, so compare the deterministic part only.
    for k, v in a.state().items():
        np.testing.assert_array_equal(b.state()[k], v, err_msg=k)


def test_set_state_accepts_python_scalars() -> None:
    net = trained(2)
    s: dict[str, Any] = net.state()
    s["p"], s["has_prev"], s["action"] = float(s["p"]), bool(s["has_prev"]), int(s["action"])
    net.set_state(s)


def broken(key: str, value: Any) -> dict[str, Any]:
    s: dict[str, Any] = trained(3).state()
    s[key] = value(s) if callable(value) else value
    return s


def add_off_mask(s: dict[str, Any]) -> np.ndarray:
    w = s["w_in"].copy()
    w[~s["mask_in"]] = 0.01
    return w


CASES = [
    ("w_in", lambda s: s["w_in"][:, :10], rrl.ShapeMismatch, "`w_in` has shape \\[22, 10\\]"),
    ("w_in", lambda s: s["w_in"].astype(np.float64), rrl.InvalidState, "`w_in` has dtype"),
    ("mask_in", lambda s: s["mask_in"].astype(np.float32), rrl.InvalidState, "`mask_in` has dtype"),
    ("w_in", [[0.1] * 250] * 22, rrl.InvalidState, "`w_in` must be a numpy array"),
    ("w_in", add_off_mask, rrl.InvalidState, "`w_in` is invalid: non-zero weight off its mask"),
    ("w_out", lambda s: s["w_out"] * 2, rrl.InvalidState, "`w_out` is invalid: a row"),
    ("w_in", lambda s: -s["w_in"], rrl.InvalidState, "`w_in` is invalid: negative weight"),
    ("pred_w", lambda s: np.full(250, np.nan, np.float32), rrl.InvalidState, "`pred_w`"),
    ("action", 6, rrl.InvalidState, "`action`"),
    ("p", np.zeros(3, np.float32), rrl.ShapeMismatch, "`p` must be a scalar"),
    ("bogus", 1, rrl.InvalidState, "unknown state key `bogus`"),
]


@pytest.mark.parametrize(("key", "value", "exc", "match"), CASES)
def test_set_state_names_the_offending_key(key: str, value: Any, exc: type, match: str) -> None:
    net = trained(4)
    before = net.state()
    with pytest.raises(exc, match=match):
        net.set_state(broken(key, value))
    for k, v in before.items():
        np.testing.assert_array_equal(net.state()[k], v, err_msg=k)


def test_missing_key_is_named() -> None:
    s: dict[str, Any] = trained().state()
    del s["solid"]
    with pytest.raises(rrl.InvalidState, match="`solid` is missing"):
        rrl.Network().set_state(s)


def test_empty_mask_column_is_refused() -> None:
    s: dict[str, Any] = trained().state()
    s["mask_in"][:, 0] = False
    s["w_in"][:, 0] = 0
    s["elig_in"][:, 0] = 0
    with pytest.raises(rrl.InvalidState, match="`mask_in` is invalid: a feature has no input"):
        rrl.Network().set_state(s)


def trained_with(seed: int = 0, steps: int = 30, **params: Any) -> rrl.Network:
    net = rrl.Network(seed=seed, **params)
    rng = np.random.default_rng(seed)
    for t in range(steps):
        net.step(rng.uniform(0, 1, 22).astype(np.float32), 0.8 if t % 3 else -1.0)
    return net


LAYOUTS = {
    "fortran": np.asfortranarray,
    "transposed twice": lambda a: np.ascontiguousarray(a.T).T,
    "strided": lambda a: np.repeat(a, 2, axis=-1)[..., ::2],
    "reversed twice": lambda a: np.ascontiguousarray(a[::-1])[::-1],
}


@pytest.mark.parametrize("layout", list(LAYOUTS))
def test_arrays_in_any_memory_order_are_read_in_their_logical_order(layout: str) -> None:
    # Column-major arrays (e.g. from pandas) were read in memory order: an F-ordered
    # `w_in` was refused for a false reason, an F-ordered `elig_in` accepted transposed.
    for params in ({}, {"p_in": 1.0}):
        src = trained_with(5, **params)
        s: dict[str, Any] = src.state()
        relaid = {k: LAYOUTS[layout](v) if v.ndim else v for k, v in s.items()}
        net = rrl.Network(seed=9, **params)
        net.set_state(relaid)
        for k, v in s.items():
            np.testing.assert_array_equal(net.state()[k], v, err_msg=f"{layout} {k} {params}")


@pytest.mark.parametrize("key", ["mask_in", "mask_out", "has_prev"])
def test_bool_arrays_holding_bytes_other_than_0_and_1_are_refused(key: str) -> None:
    # `.view(np.bool_)` of other bytes was accepted (undefined behaviour in Rust), and
    # the network then stepped, saved, and its checkpoint did not load.
    net = trained_with(2)
    before = net.state()
    s: dict[str, Any] = net.state()
    raw = np.array(s[key]).view(np.uint8)
    raw[raw == 1] = 2
    s[key] = raw.view(np.bool_)
    if key == "has_prev":
        # A 0-d array goes through numpy's own bool conversion: 2 reads as True.
        net.set_state(s)
        assert net.state()["has_prev"]
        return
    with pytest.raises(rrl.InvalidState, match=f"`{key}`.*0 or 1"):
        net.set_state(s)
    for k, v in before.items():
        np.testing.assert_array_equal(net.state()[k], v, err_msg=k)
    rrl.Network.from_bytes(net.to_bytes())  # still a network that saves and loads


def test_a_state_that_is_not_a_dict_of_names_is_invalid_state() -> None:
    import types

    net = trained_with(1)
    s: dict[Any, Any] = net.state()
    net.set_state(types.MappingProxyType(s))  # any mapping will do
    for bad in ([1, 2], "w_in", {**s, 1: np.zeros(3)}, None):
        with pytest.raises(rrl.InvalidState):
            net.set_state(bad)  # type: ignore[arg-type]

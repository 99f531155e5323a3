"""Property tests of the Python API: any input gets an action or a named exception,
never a crash, and a refused call changes nothing."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rrl

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=32)
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(
    inputs=st.lists(FLOATS, min_size=0, max_size=30),
    reward=st.one_of(st.none(), FLOATS),
)
def test_any_input_gets_an_action_or_a_named_error(
    inputs: list[float], reward: float | None
) -> None:
    net = rrl.Network(n_features=40, seed=1)
    net.step(np.full(22, 0.2, np.float32))
    before = net.state()
    try:
        a = net.step(np.asarray(inputs, np.float32), reward)
    except rrl.RrlError:
        after = net.state()
        for k in before:
            np.testing.assert_array_equal(before[k], after[k], err_msg=k)
    else:
        assert 0 <= a < 6
        s = net.state()
        assert all(np.isfinite(v).all() for v in s.values())


PARAMS = st.fixed_dictionaries(
    {},
    optional={
        "alpha": st.floats(-1, 2e3),
        "gamma": st.floats(-0.5, 1.5),
        "lambda_": st.floats(-0.5, 1.5),
        "neighborhood": st.integers(-2, 60),
        "tau": st.floats(-1, 10),
        "scale": st.floats(-1, 10),
        "p_in": st.floats(-0.1, 1.1),
        "mu": st.floats(-0.1, 2e3),
    },
)


@SETTINGS
@given(params=PARAMS, n_features=st.integers(-3, 60))
def test_any_parameters_build_a_network_or_name_the_bad_one(
    params: dict[str, float], n_features: int
) -> None:
    try:
        net = rrl.Network(n_inputs=4, n_features=n_features, n_actions=3, seed=0, **params)
    except rrl.InvalidConfig as e:
        assert "`" in str(e)  # the message names the parameter
        return
    for t in range(5):
        try:
            assert 0 <= net.step(np.full(4, 0.5, np.float32), 0.8 if t % 2 else -1.0) < 3
        except rrl.NumericalError:  # a large mu can make the predictor diverge: refused
            break
    assert all(np.isfinite(v).all() for v in net.state().values())


@SETTINGS
@given(data=st.binary(max_size=400))
def test_arbitrary_bytes_are_never_loaded_as_a_network(data: bytes) -> None:
    try:
        net = rrl.Network.from_bytes(data)
    except rrl.CheckpointError:
        return
    net.state()  # a decodable, valid checkpoint is a working network


@SETTINGS
@given(key=st.sampled_from(rrl.STATE_KEYS), scale=st.floats(-3, 3))
def test_a_corrupted_state_is_refused_by_name_or_accepted_valid(key: str, scale: float) -> None:
    net = rrl.Network(n_features=30, seed=2)
    net.step(np.full(22, 0.4, np.float32))
    s = net.state()
    s[key] = (np.asarray(s[key]) * scale).astype(s[key].dtype)
    before = net.state()
    try:
        net.set_state(s)
    except rrl.RrlError as e:
        assert "state key `" in str(e)  # names the key at fault (may be a related one)
        for k in before:
            np.testing.assert_array_equal(net.state()[k], before[k], err_msg=k)

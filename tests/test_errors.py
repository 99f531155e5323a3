"""Bad input gets a named exception; nothing panics and nothing changes."""

from __future__ import annotations

import numpy as np
import pytest

import rrl
from rrl import _rrl


@pytest.mark.parametrize(
    ("params", "exc", "match"),
    [
        ({"alpha": -0.1}, rrl.InvalidConfig, r"`alpha`: must be finite and in \[0, 1000\]"),
        ({"mu": 1e4}, rrl.InvalidConfig, "`mu`"),
        ({"n_features": 10**12}, rrl.InvalidConfig, "n_inputs \\* n_features <= 2\\^28"),
        ({"gamma": 1.5}, rrl.InvalidConfig, "`gamma`: must be in \\[0, 1\\]"),
        ({"lambda_": 2.0}, rrl.InvalidConfig, "`lambda_`"),
        ({"p_in": -0.01}, rrl.InvalidConfig, "`p_in`"),
        ({"noise_a": float("nan")}, rrl.InvalidConfig, "`noise_a`"),
        ({"mu": float("inf")}, rrl.InvalidConfig, "`mu`"),
        ({"neighborhood": 250}, rrl.InvalidConfig, "`neighborhood`"),
        ({"n_features": 0}, rrl.InvalidConfig, "`n_features`"),
        ({"tau": "1"}, rrl.InvalidConfig, "`tau`: expected a number"),
        ({"neighborhood": 2.5}, rrl.InvalidConfig, "`neighborhood`: expected an integer"),
        ({"alhpa": 0.1}, rrl.InvalidConfig, "unknown parameter `alhpa`"),
    ],
)
def test_bad_parameters_name_themselves(params: dict[str, object], exc: type, match: str) -> None:
    with pytest.raises(exc, match=match):
        rrl.Network(**params)  # type: ignore[arg-type]
    assert issubclass(exc, ValueError) and issubclass(exc, rrl.RrlError)


@pytest.mark.parametrize(
    ("x", "reward", "exc", "match"),
    [
        (np.zeros(21, np.float32), None, rrl.ShapeMismatch, "21 elements, expected n_inputs = 22"),
        (np.zeros((2, 11), np.float32), None, rrl.ShapeMismatch, "1-D"),
        (np.r_[np.zeros(5), np.nan, np.zeros(16)], None, rrl.InvalidInput, "element 5"),
        ([0.0] * 21 + [float("inf")], None, rrl.InvalidInput, "element 21"),
        (np.zeros(22), float("nan"), rrl.InvalidInput, "reward"),
        (np.zeros(22), 1e300, rrl.InvalidInput, "reward"),
        ("not numbers", None, rrl.InvalidInput, "sequence of numbers"),
        (np.full(22, np.finfo(np.float32).max), None, rrl.InvalidInput, "exceeds 10 "),
        (np.full(22, 10.5), None, rrl.InvalidInput, "element 0 exceeds 10 "),
        (np.zeros(22), 1e7, rrl.InvalidInput, "reward exceeds"),
    ],
)
def test_bad_inputs_raise_and_change_nothing(
    x: object, reward: float | None, exc: type, match: str
) -> None:
    net = rrl.Network(seed=0)
    net.step(np.full(22, 0.3, np.float32))
    before = net.state()
    with pytest.raises(exc, match=match):
        net.step(x, reward)  # type: ignore[arg-type]
    after = net.state()
    for k in before:
        np.testing.assert_array_equal(before[k], after[k], err_msg=k)


def test_every_core_error_maps_to_a_named_class() -> None:
    kinds = dict(_rrl._error_kinds())
    assert set(kinds.values()) <= {
        "InvalidConfig",
        "ShapeMismatch",
        "InvalidInput",
        "InvalidState",
        "NumericalError",
        "CheckpointError",
    }
    assert "RrlError" not in kinds.values(), "a core error falls back to the base class"
    for name in kinds.values():
        assert issubclass(getattr(rrl, name), rrl.RrlError)


def test_a_diverging_predictor_is_refused_and_the_state_stays_valid() -> None:
    # A predictor rate far above the paper's makes the TD predictor diverge: the step
    # that would overflow is refused, nothing is corrupted.
    net = rrl.Network(seed=0, mu=100.0)
    x = np.full(22, 1.0, np.float32)
    raised = False
    for t in range(200):
        try:
            net.step(x, 0.8 if t % 2 else -1.0)
        except rrl.NumericalError as e:
            assert "diverged" in str(e)
            raised = True
            break
    assert raised, "the predictor did not diverge with mu = 100"
    s = net.state()
    for k, v in s.items():
        assert np.isfinite(v).all(), k
    net.set_state(s)  # still a valid state
    # The diverged predictor keeps refusing (R' is huge for any input) without change.
    with pytest.raises(rrl.NumericalError):
        net.step(np.zeros(22, np.float32), 0.8)
    for k, v in net.state().items():
        np.testing.assert_array_equal(v, s[k], err_msg=k)

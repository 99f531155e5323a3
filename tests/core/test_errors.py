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
        "TooLarge",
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
    # The refused step, tried again, is refused again and changes nothing.
    with pytest.raises(rrl.NumericalError):
        net.step(x, 0.8 if t % 2 else -1.0)
    for k, v in net.state().items():
        np.testing.assert_array_equal(v, s[k], err_msg=k)


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"n_features": 2.5}, "`n_features`: expected an integer"),
        ({"n_features": 2**70}, "`n_features`"),
        ({"n_inputs": -3}, "`n_inputs`"),
        ({"n_actions": True}, "`n_actions`: expected an integer, got a bool"),
        ({"n_features": "250"}, "`n_features`: expected an integer"),
        ({"seed": 2.5}, "`seed`"),
        ({"seed": 2**64}, "`seed`"),
        ({"seed": -1}, "`seed`"),
        ({"alpha": 1e-50}, "`alpha`: .*too small"),
        ({"mu": -1e-45}, "`mu`"),
        ({"alpha": 2**1100}, "`alpha`"),
        ({"alpha": 1e300}, "`alpha`"),
        ({"neighborhood": 2**80}, "`neighborhood`"),
    ],
)
def test_sizes_seeds_and_rates_of_the_wrong_type_or_scale_are_invalid_config(
    params: dict[str, object], match: str
) -> None:
    # They raised TypeError or OverflowError (the docs say InvalidConfig), or became 0
    # silently (1e-50 is below f32's smallest normal number).
    with pytest.raises(rrl.InvalidConfig, match=match):
        rrl.Network(**params)  # type: ignore[arg-type]


def test_numbers_of_numpy_types_are_accepted_as_sizes_seeds_and_rates() -> None:
    net = rrl.Network(
        n_inputs=np.int64(22), n_features=np.uint16(100), seed=np.int32(3), alpha=np.float32(0.2)
    )
    assert net.n_features == 100 and net.config["alpha"] == np.float32(0.2)
    assert rrl.Network(alpha=0.0).config["alpha"] == 0.0


class _NoFloat:
    pass


@pytest.mark.parametrize(
    ("x", "reward", "match"),
    [
        (np.zeros(22), 1e300, "reward exceeds"),
        (np.zeros(22), -1e7, "reward exceeds"),
        (np.zeros(22), "0.8", "reward must be a number"),
        (np.zeros(22), True, "reward must be a number"),
        (np.zeros(22), np.float64("nan"), "reward is NaN"),
        (np.zeros(22), _NoFloat(), "reward must be a number"),
        (np.full(22, 1e300), None, "element 0 exceeds 10 "),
        (np.r_[np.zeros(3), -1e30, np.zeros(18)], None, "element 3 exceeds"),
        ([0.0] * 4 + [1e300] + [0.0] * 17, None, "element 4 exceeds"),
        (np.zeros(22, "datetime64[s]"), None, "inputs must be numbers.*datetime64"),
        (np.zeros(22, "timedelta64[s]"), None, "inputs must be numbers"),
        (np.zeros(22, np.complex64), None, "inputs must be numbers.*complex"),
        (np.array(["0.5"] * 22), None, "inputs must be numbers"),
        (np.array([0.5] * 22, dtype=object), None, "inputs must be numbers"),
        ([0.5] * 21 + [1j], None, "sequence of numbers"),
    ],
)
def test_inputs_and_rewards_that_are_not_numbers_or_too_large_are_refused(
    x: object, reward: object, match: str
) -> None:
    # 1e300 is finite: it was called "NaN or infinite" after its f32 conversion, and
    # datetime64, complex and string arrays were converted and stepped.
    net = rrl.Network(seed=0)
    net.step(np.full(22, 0.3, np.float32))
    before = net.state()
    with pytest.raises(rrl.InvalidInput, match=match):
        net.step(x, reward)  # type: ignore[arg-type]
    for k, v in net.state().items():
        np.testing.assert_array_equal(before[k], v, err_msg=k)


def test_rewards_and_inputs_of_numpy_and_integer_types_are_accepted() -> None:
    a, b = rrl.Network(seed=1), rrl.Network(seed=1)
    x = np.full(22, 0.5, np.float32)
    a.step(x)
    b.step(np.ones(22, np.int64) // 2 + x.astype(np.float16))
    for r in (np.float32(0.8), np.float64(-1.0), 1, np.int8(0)):
        assert a.step(x, r) == b.step(x, float(r))  # type: ignore[arg-type]


def test_a_faulty_reading_is_invalid_input_not_invalid_config() -> None:
    coding = rrl.Coding()
    for sonar in ([float("nan"), 1, 1, 1, 1], [1, 1, 1, 1, -0.5], [1, float("inf"), 1, 1, 1]):
        with pytest.raises(rrl.InvalidInput, match="sonar"):
            coding.encode(rrl.Reading(sonar=sonar))  # type: ignore[arg-type]


_CHILD = """
import resource, sys
resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
import numpy as np
import rrl
cases = [
    lambda: rrl.Network(n_inputs=1, n_features=2**28, n_actions=1),
    lambda: rrl.Network(n_inputs=2**14, n_features=2**14, n_actions=6),
    lambda: rrl.Network(n_inputs=8, n_features=2**25, n_actions=8),
    lambda: rrl.VecWorld(10**9),
    lambda: rrl.run("collision", steps=10**8, record_g=False),
]
for i, make in enumerate(cases):
    try:
        make()
        print(i, "built")
    except rrl.RrlError as e:
        print(i, type(e).__name__, isinstance(e, MemoryError))
big = rrl.Network(n_inputs=2**10, n_features=2**15, n_actions=6)
held = []
try:
    while True:
        held.append(big.copy())
except rrl.RrlError as e:
    print("copy", type(e).__name__)
del held
print("state", len(big.state()), len(big.to_bytes()) > 0)
"""


def test_sizes_too_large_for_memory_raise_too_large_instead_of_aborting() -> None:
    # Under a 3 GiB address-space limit these aborted the interpreter ("memory
    # allocation failed", rc 134); the docs promise TooLarge.
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-c", _CHILD], capture_output=True, text=True, timeout=600
    )
    assert out.returncode == 0, out.stderr[-2000:]
    lines = out.stdout.splitlines()
    for i in range(4):
        assert f"{i} TooLarge True" in lines, out.stdout
    assert lines[4] in ("4 built", "4 TooLarge True"), out.stdout
    assert "copy TooLarge" in lines and "state 14 True" in lines, out.stdout
    assert issubclass(rrl.TooLarge, rrl.InvalidConfig) and issubclass(rrl.TooLarge, MemoryError)

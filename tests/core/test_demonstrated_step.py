"""MODEL.md §1.3's demonstrated step through Python: ``net.step(x, r, action=a)``."""

from __future__ import annotations

import numpy as np
import pytest

import rrl
from rrl import _rrl


def _inputs(k: int) -> np.ndarray:
    return (((np.arange(22) * 7 + 3 * k) % 11) / 10.0).astype(np.float32)


def _same(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> bool:
    return a.keys() == b.keys() and all(
        np.asarray(a[k]).tobytes() == np.asarray(b[k]).tobytes() for k in a
    )


def test_the_given_action_is_taken() -> None:
    net = rrl.Network(seed=1)
    for a in (4, 0, 5):
        assert net.step(_inputs(a), 0.3, action=a) == a
        assert net.last_step()["action"] == a
    assert isinstance(_rrl.DEMONSTRATION_REWARD, float)


@pytest.mark.parametrize(
    ("action", "exc", "match"),
    [
        (6, rrl.InvalidAction, "demonstrated action 6"),
        (-1, rrl.InvalidAction, "demonstrated action -1"),
        (True, rrl.InvalidAction, "bool"),
        ("SF", rrl.InvalidAction, "integer"),
    ],
)
def test_a_refused_action_leaves_the_state_bit_identical(
    action: object, exc: type, match: str
) -> None:
    net = rrl.Network(seed=2)
    net.step(_inputs(0), None)
    net.step(_inputs(1), 0.8, action=2)
    before, blob = net.state(), net.to_bytes()
    with pytest.raises(exc, match=match):
        net.step(_inputs(2), 0.3, action=action)  # type: ignore[arg-type]
    assert _same(net.state(), before)
    assert net.to_bytes() == blob  # the generator too


def test_a_demonstration_reward_without_an_action_is_refused() -> None:
    net = rrl.Network(seed=0)
    with pytest.raises(rrl.InvalidInput, match="without an action"):
        net.step(_inputs(0), None, demonstration_reward=1.0)


def test_a_demonstration_only_run_moves_the_networks_choice_to_the_demonstrated_action() -> None:
    situations = [_inputs(0), _inputs(4), _inputs(8)]
    shown = [1, 3, 5]

    def agreement(net: rrl.Network) -> int:
        return sum(
            net.act(x) == a for _ in range(50) for x, a in zip(situations, shown, strict=True)
        )

    net = rrl.Network(seed=5)
    before = agreement(net)
    for t in range(600):
        net.step(situations[t % 3], None, action=shown[t % 3], demonstration_reward=1.0)
    after = agreement(net)
    assert after > before
    assert after >= 120, after

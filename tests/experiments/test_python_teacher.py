"""Teachers written in Python (``rrl.python_teacher``): what they may return, and what
a config's ``teacher.python`` may name."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rrl
from rrl.python_teacher import import_teacher, teacher_reward


@pytest.mark.parametrize("value", [0.8, -1, np.float32(0.5), np.int64(2), 1e6])
def test_any_finite_real_within_the_bound_is_a_reward(value: object) -> None:
    assert teacher_reward(value, 7) == pytest.approx(float(value))  # type: ignore[arg-type]


@pytest.mark.parametrize("value", [True, np.bool_(False), "0.8", None, math.nan, math.inf, 2e6])
def test_anything_else_is_refused_naming_the_step(value: object) -> None:
    with pytest.raises(rrl.InvalidInput, match="at step 41"):
        teacher_reward(value, 41)


def test_a_named_teacher_is_imported_only_if_it_is_a_callable() -> None:
    assert import_teacher(None) is None
    assert import_teacher("math:copysign") is math.copysign
    for spec, why in (
        ("math", "module:function"),
        ("math:nothing_here", "cannot be imported"),
        ("no_such_module_here:f", "cannot be imported"),
        ("math:pi", "not callable"),
    ):
        with pytest.raises(rrl.InvalidConfig, match=why):
            import_teacher(spec)

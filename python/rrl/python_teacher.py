"""Teachers written in Python: ``rrl.run(..., teacher=f)`` or a config's
``teacher.python = "module:function"``.

A Python teacher ``f(action, reading) -> float`` cannot run inside the Rust loop, so
such a run takes :func:`python_loop`: the same closed loop (sense, network step, act,
teacher) written step by step in Python, logging the same columns; it is about ten
times slower. Each reward it returns is checked (:func:`teacher_reward`), so that a
teacher's bug is reported at the step it happens, not as a network error later.
"""

from __future__ import annotations

import importlib
import numbers
from collections.abc import Callable
from typing import Any

import numpy as np

from . import _rrl
from .errors import InvalidConfig, InvalidInput
from .experiment import ExperimentConfig

__all__ = ["PythonTeacher", "import_teacher", "python_loop", "teacher_reward"]

PythonTeacher = Callable[[int, _rrl.Reading], float]
"""``f(action, reading) -> R``: the teacher's reinforcement for a move."""


def import_teacher(spec: str | None) -> PythonTeacher | None:
    """The callable a config's ``teacher.python`` (``module:function``) names, imported;
    ``None`` for none. The caller decides first whether importing is allowed."""
    if spec is None:
        return None
    module, _, name = spec.partition(":")
    if not module or not name:
        raise InvalidConfig(f"teacher.python must be `module:function`, got {spec!r}")
    try:
        fn = getattr(importlib.import_module(module), name)
    except (ImportError, AttributeError) as e:
        raise InvalidConfig(f"teacher.python {spec!r} cannot be imported: {e}") from None
    if not callable(fn):
        raise InvalidConfig(f"teacher.python {spec!r} is not callable")
    return fn  # type: ignore[no-any-return]


def python_loop(
    world: _rrl.World, net: _rrl.Network, teacher: PythonTeacher, cfg: ExperimentConfig
) -> dict[str, Any]:
    """The same closed loop as the Rust one, step by step in Python."""
    keys = ("reward", "r_internal", "prediction", "action", "hit", "bumper_front")
    log: dict[str, list[Any]] = {k: [] for k in (*keys, "bumper_rear", "x", "y", "heading")}
    log.update(sonar=[], stage=[], episode=[], n_winners=[])
    x = world.encode()
    reward: float | None = None
    episode = 0
    for t in range(cfg.steps):
        if cfg.episode_steps and t > 0 and t % cfg.episode_steps == 0:
            episode += 1
            world.reset()
            x = world.encode()
            net.reset_traces()
            reward = None
        action = net.step(x, reward)
        report = net.last_step()
        out = world.step(action)
        reward = teacher_reward(teacher(action, out.reading), t)
        px, py, heading = out.pose
        for k, v in (
            ("reward", reward),
            ("r_internal", report["r_internal"]),
            ("prediction", report["prediction"]),
            ("action", action),
            ("hit", out.hit),
            ("bumper_front", out.bumper_front),
            ("bumper_rear", out.bumper_rear),
            ("x", px),
            ("y", py),
            ("heading", heading),
            ("stage", 0),
            ("episode", episode),
            ("n_winners", int(report["winners"].sum())),
        ):
            log[k].append(v)
        log["sonar"].extend(out.reading.sonar)
        x = world.encode()
    return log


def teacher_reward(r: object, t: int) -> float:
    """A Python teacher's R: any real number (numpy's too), finite and within the
    network's bound; anything else is refused naming the step."""
    bound = 1e6  # rrl_core::MAX_REWARD: the network refuses larger rewards
    if isinstance(r, bool | np.bool_) or not isinstance(r, numbers.Real):
        raise InvalidInput(f"the Python teacher returned {r!r} at step {t}; expected a number")
    value = float(r)
    if not np.isfinite(value) or abs(value) > bound:
        raise InvalidInput(
            f"the Python teacher returned {r!r} at step {t}; expected a finite number "
            "of magnitude at most 1e6"
        )
    return value

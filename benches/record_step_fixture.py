"""Record the closed-loop inputs and rewards behind ``step/paper`` (rrl-core's benches).

rrl-core must not depend on rrl-sim, so its benches replay a run recorded here: the
paper's collision experiment (``experiments/collision.toml`` under ``preset = "paper"``,
policy 3B: hit -> -1.0, otherwise +0.8, in the room, seed 0), 2000 steps, the same
closed loop as ``rrl.run`` (``python_teacher.python_loop``). For each step it stores
the raw reading the network was given (front bumper, rear bumper, then the five sonar
ranges in metres) and the reward passed with it (NaN for the first step's ``None``),
as little-endian float32, 8 values a step, in
``crates/rrl-core/benches/data/collision_paper_2000.f32``; and the actions the
network chose, one byte a step, in ``collision_paper_2000.actions``. The bench codes
the readings with ``SensorCoding::default()`` (MODEL.md §2) and checks that a network
of the same seed replays the same actions.

Run from the repository root with the extension installed (``maturin develop
--release``)::

    python benches/record_step_fixture.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rrl import _rrl
from rrl.experiment import load_config
from rrl.runs import world_seed

STEPS = 2000
OUT = Path(__file__).resolve().parent.parent / "crates/rrl-core/benches/data"


def main() -> None:
    cfg = load_config("experiments/collision.toml", preset="paper", steps=STEPS)
    assert cfg.teacher.policy == "policy3b" and cfg.episode_steps in (None, 0)
    world = _rrl.World(cfg.arena_spec(), seed=world_seed(cfg.seed), **cfg.car.keywords())
    net = _rrl.Network(seed=cfg.seed, **cfg.network_keywords())
    rows = np.zeros((STEPS, 8), np.float32)
    actions = np.zeros(STEPS, np.uint8)
    reward: float | None = None
    for t in range(STEPS):
        raw = world.read_raw()
        x = world.encode()
        rows[t, :7] = raw
        rows[t, 7] = np.nan if reward is None else reward
        action = net.step(x, reward)
        actions[t] = action
        out = world.step(action)
        reward = -1.0 if out.hit else 0.8  # policy 3B
    OUT.mkdir(parents=True, exist_ok=True)
    rows.astype("<f4").tofile(OUT / "collision_paper_2000.f32")
    actions.tofile(OUT / "collision_paper_2000.actions")
    hits = int((rows[1:, 7] < 0).sum())
    print(f"{STEPS} steps, {hits} hits, action counts {np.bincount(actions, minlength=6)}")


if __name__ == "__main__":
    main()

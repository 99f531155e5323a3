"""Steps per second of the Gymnasium envs, driven from Python with random actions.

``rrl.CarEnv`` (one car, ``lab``) and ``rrl.CarVectorEnv`` (N cars stepped in Rust in
one call, GIL released) — the numbers a user of Gymnasium-style training loops sees,
Python overhead included. Run from the repository root, after ``pip install .``::

    python benches/env_speed.py

Results go to ``benches/results/env_speed.json``.
"""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import numpy as np

import rrl


def single(steps: int = 20_000) -> float:
    env = rrl.CarEnv(arena="lab")  # CarEnv never truncates itself
    env.reset(seed=0)
    actions = np.random.default_rng(0).integers(0, 6, steps)
    t0 = time.perf_counter()
    for a in actions:
        env.step(int(a))
    return steps / (time.perf_counter() - t0)


def vector(n: int, calls: int) -> float:
    env = rrl.CarVectorEnv(num_envs=n, arena="lab", max_episode_steps=10**9)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 6, (calls, n))
    t0 = time.perf_counter()
    for a in actions:
        env.step(a)
    return n * calls / (time.perf_counter() - t0)


def main() -> None:
    result = {"CarEnv steps/s": single()}
    for n in (1, 16, 256):
        result[f"CarVectorEnv N={n} car-steps/s"] = vector(n, max(200, 40_000 // n))
    print("| env | steps per second |")
    print("|---|---|")
    for k, v in result.items():
        print(f"| {k} | {v:,.0f} |")
    out = {"results": result, "machine": platform.platform(), "rrl": rrl.__version__}
    path = Path(__file__).parent / "results" / "env_speed.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()

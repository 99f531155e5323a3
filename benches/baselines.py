"""The baselines of the reproduction study on policy 3B in ``room``, as the results quote them.

Every method gets the same environment steps on the same seeds (2000 steps x seeds
0-9), and a longer budget (20,000 steps x
seeds 0-4) shows where each gets with more experience. A uniformly random policy is
the floor: what the competence measure gives by chance (settings tuned on seeds
100-109 for SARSA(lambda), 100-104 for DQN and PPO). For each run: steps to
competence (``rrl.analysis.steps_to_competence``: the first step where the hit rate
over the previous 100 steps is below 2%; None if never), the final hit rate and
reward (means over the last 200 steps), the hit rate over the whole run (the online
cost of learning: every hit while it learns counts), and the wall and CPU time per environment
step (training included; wall time depends on what else the machine runs). Run
from the repository root, after ``pip install '.[sb3]'``::

    nice python benches/baselines.py                  # everything, ~20 min on 1 core
    nice python benches/baselines.py --methods dqn    # re-measure one, keep the rest

Results go to ``benches/results/baselines.json``. Without stable-baselines3 the deep
baselines are skipped (and any earlier results for them kept).
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib.metadata
import json
import platform
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

import rrl
from rrl import analysis, baselines
from rrl.baselines import sb3 as baselines_sb3

ARENA, TEACHER = "room", "policy3b"
SHORT, LONG = (2000, tuple(range(10))), (20_000, tuple(range(5)))
PATH = Path(__file__).parent / "results" / "baselines.json"


Method = tuple[Callable[..., pd.DataFrame], Any, bool]  # run, config, needs SB3
METHODS: dict[str, Method] = {
    "random": (baselines.random_policy, None, False),
    "q_learning": (baselines.q_learning, baselines.QLearningConfig(), False),
    "sarsa_lambda": (baselines.sarsa_lambda, baselines.SarsaLambdaConfig(), False),
    "dqn": (baselines_sb3.dqn, baselines_sb3.DQNConfig(), True),
    "ppo": (baselines_sb3.ppo, baselines_sb3.PPOConfig(), True),
}


def measure(name: str, steps: int, seeds: tuple[int, ...]) -> dict[str, Any]:
    run, config, _ = METHODS[name]
    stc, hit, reward, online, us, cpu_us = [], [], [], [], [], []
    for seed in seeds:
        t0, c0 = time.perf_counter(), time.process_time()
        m = run(arena=ARENA, teacher=TEACHER, steps=steps, seed=seed, config=config)
        us.append((time.perf_counter() - t0) / steps * 1e6)
        cpu_us.append((time.process_time() - c0) / steps * 1e6)
        assert len(m) == steps
        stc.append(analysis.steps_to_competence(m))
        hit.append(float(m["hit"].tail(200).mean()))
        reward.append(float(m["reward"].tail(200).mean()))
        online.append(float(m["hit"].mean()))
        print(f"{name} {steps} seed {seed}: competence {stc[-1]}, final hit {hit[-1]:.3f}")
    reached = [s for s in stc if s is not None]
    return {
        "method": name,
        "settings": dataclasses.asdict(config) if config is not None else {},
        "steps": steps,
        "seeds": list(seeds),
        "steps_to_competence": stc,
        "final_hit_rate": hit,
        "final_reward": reward,
        "hit_rate": online,
        "us_per_step": us,
        "cpu_us_per_step": cpu_us,
        "summary": {
            "steps_to_competence_median": statistics.median(reached) if reached else None,
            "reached_competence": f"{len(reached)}/{len(seeds)}",
            "final_hit_rate_mean": float(np.mean(hit)),
            "final_hit_rate_median": float(np.median(hit)),
            "final_reward_mean": float(np.mean(reward)),
            "hit_rate_mean": float(np.mean(online)),
            "us_per_step_mean": float(np.mean(us)),
            "cpu_us_per_step_mean": float(np.mean(cpu_us)),
        },
    }


def versions() -> dict[str, str]:
    out = {"rrl": rrl.__version__, "python": platform.python_version()}
    for dist in ("numpy", "stable-baselines3", "torch"):
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            pass
    return out


def table(results: list[dict[str, Any]]) -> str:
    lines = [
        "| method | steps | seeds | steps to competence (median, reached) "
        "| final hit rate mean / median | final reward | hit rate, whole run "
        "| us per step (wall, CPU) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        s = r["summary"]
        med = s["steps_to_competence_median"]
        lines.append(
            f"| {r['method']} | {r['steps']} | {len(r['seeds'])} "
            f"| {'never' if med is None else f'{med:g}'} ({s['reached_competence']}) "
            f"| {s['final_hit_rate_mean']:.1%} / {s['final_hit_rate_median']:.1%} "
            f"| {s['final_reward_mean']:.3f} | {s['hit_rate_mean']:.1%} "
            f"| {s['us_per_step_mean']:.0f}, {s['cpu_us_per_step_mean']:.0f} |"
        )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--methods", nargs="+", choices=list(METHODS), default=list(METHODS))
    args = parser.parse_args()
    try:
        import stable_baselines3  # noqa: F401

        have_sb3 = True
    except ImportError:
        have_sb3 = False
    old = json.loads(PATH.read_text())["results"] if PATH.exists() else []
    results = {(r["method"], r["steps"]): r for r in old}
    for name in args.methods:
        if METHODS[name][2] and not have_sb3:
            print(f"skipping {name}: stable-baselines3 is not installed")
            continue
        for steps, seeds in (SHORT, LONG):
            results[name, steps] = measure(name, steps, seeds)
    order = {name: i for i, name in enumerate(METHODS)}
    ordered = sorted(results.values(), key=lambda r: (r["steps"], order[r["method"]]))
    print(table(ordered))
    out = {
        "arena": ARENA,
        "teacher": TEACHER,
        "competence": "hit rate over the previous 100 steps < 2%",
        "final": "means over the last 200 steps",
        "hit_rate": "mean hit over the whole run",
        "tuning_seeds": "100-109 (SARSA(lambda)), 100-104 (DQN, PPO); reported seeds are apart",
        "results": ordered,
        "machine": platform.platform(),
        "versions": versions(),
    }
    PATH.parent.mkdir(exist_ok=True)
    PATH.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()

"""How far does longer learning take the baselines on the exploration task?

Tabular Q-learning and SARSA(lambda) (rrl.baselines) learn the paper's exploration
teacher for 30,000 steps (15 times the paper's budget, exploration decaying over the
first half) in `room` and in arenas of each family, on tuning seeds; the reward,
coverage and hits of the last 1000 steps show whether the exploration targets of
docs/RESULTS.md ("Beyond the tuned room") are within reach of this car at all.

Run: python benches/exploration_ceiling.py [--steps 30000] [--seeds 2]
Writes benches/results/exploration_ceiling.json.
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

import rrl
from rrl import analysis, baselines

PLACES = ("room", *rrl.arenas.FAMILIES)
OUT = Path(__file__).parent / "results" / "exploration_ceiling.json"


def one(job: tuple[str, str, int, int]) -> dict[str, object]:
    method, place, seed, steps = job
    arena = rrl.Arena.load(place) if place == "room" else rrl.arenas.family(place, seed)
    if method == "sarsa":
        cfg = replace(baselines.SarsaLambdaConfig(), epsilon_decay_steps=steps // 2)
        m = baselines.sarsa_lambda(arena, "exploration", steps, seed, cfg)
    else:
        cfg_q = replace(baselines.QLearningConfig(), epsilon=0.02, epsilon_decay_steps=steps // 2)
        m = baselines.q_learning(arena, "exploration", steps, seed, cfg_q)
    tail = m.tail(1000)
    return {
        "method": method,
        "place": place,
        "seed": seed,
        "reward_last1000": float(tail["reward"].mean()),
        "hit_rate_last1000": float(tail["hit"].mean()),
        "coverage_last500": analysis.coverage(m, arena),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=30_000)
    ap.add_argument("--seeds", type=int, default=2, help="tuning seeds 0..n-1")
    args = ap.parse_args()
    seeds = list(rrl.arenas.TUNE_SEEDS)[: args.seeds]
    jobs = [(m, p, s, args.steps) for m in ("q", "sarsa") for p in PLACES for s in seeds]
    with ProcessPoolExecutor(2) as pool:
        rows = list(pool.map(one, jobs))
    for method in ("q", "sarsa"):
        for place in PLACES:
            mine = [r for r in rows if r["method"] == method and r["place"] == place]
            reward = np.mean([float(str(r["reward_last1000"])) for r in mine])
            cover = np.mean([float(str(r["coverage_last500"])) for r in mine])
            print(f"{method:6s} {place:10s} reward {reward:+.3f}  coverage {100 * cover:.0f}%")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({"steps": args.steps, "runs": rows}, indent=2) + "\n")


if __name__ == "__main__":
    main()

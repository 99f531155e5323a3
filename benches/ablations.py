"""The two coding ablations of the study: the localist and the backprop controller.

Each of ``rrl.baselines.localist`` and ``rrl.baselines.backprop`` (default configs) on
policy 3B in ``room``, 2000 steps, seeds 0..19. Per seed: steps to competence
(``rrl.analysis.steps_to_competence``: first step at which the hit rate over the
preceding 100 steps is below 2%; ``None`` if never), final hit rate and final reward
(means over the last 200 steps), and wall time per step (the whole call, including
building the metrics frame). For reference, on the same seeds and with the same code,
it also runs rrl itself (``rrl.run("collision")``, the loop in Rust), the tabular
``rrl.baselines.q_learning``, the localist network on ``q_learning``'s 972 states, and
a uniformly random policy (which does not learn: it shows what the competence criterion
gives by chance).

Run from the repository root, after ``pip install .``, on a shared machine niced::

    nice python benches/ablations.py                    # ~1-3 min on 2 busy cores
    nice python benches/ablations.py --no-references    # the two controllers only

Results go to ``benches/results/ablations_controllers.json``.
"""

from __future__ import annotations

import argparse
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
from rrl.baselines import ablations

STEPS = 2000
SEEDS = range(20)
Controller = Callable[[int], pd.DataFrame]


def rrl_metrics(seed: int) -> pd.DataFrame:
    return rrl.run("collision", seed=seed, steps=STEPS).metrics


def random_policy(seed: int) -> pd.DataFrame:
    return baselines.random_policy(steps=STEPS, seed=seed)


CONTROLLERS: dict[str, Controller] = {
    "localist": lambda s: ablations.localist("room", "policy3b", STEPS, s),
    "backprop": lambda s: ablations.backprop("room", "policy3b", STEPS, s),
}
REFERENCES: dict[str, Controller] = {
    "rrl": rrl_metrics,
    "q_learning": lambda s: baselines.q_learning("room", "policy3b", STEPS, s),
    "localist_972_states": lambda s: ablations.localist(
        "room", "policy3b", STEPS, s, ablations.LocalistConfig(bins=(0.4, 1.0))
    ),
    "random_policy": random_policy,
}


def median_never_last(values: list[int | None]) -> float | None:
    """Median over every seed, ``None`` (never) counting as later than any step; ``None``
    when that median is "never"."""
    m = float(np.median([np.inf if v is None else v for v in values]))
    return None if np.isinf(m) else m


def measure(controller: Controller) -> dict[str, Any]:
    per_seed = []
    for seed in SEEDS:
        t0 = time.perf_counter()
        m = controller(seed)
        wall = time.perf_counter() - t0
        tail = m.tail(200)
        per_seed.append(
            {
                "seed": seed,
                "steps_to_competence": analysis.steps_to_competence(m),
                "steps_to_lasting_competence": analysis.lasting_competence(m),
                "final_hit_rate": float(tail["hit"].mean()),
                "final_reward": float(tail["reward"].mean()),
                "us_per_step": wall / len(m) * 1e6,
            }
        )
    reached = [r["steps_to_competence"] for r in per_seed if r["steps_to_competence"] is not None]
    lasting = [r["steps_to_lasting_competence"] for r in per_seed]
    hits = [r["final_hit_rate"] for r in per_seed]
    rewards = [r["final_reward"] for r in per_seed]
    summary = {
        "steps_to_competence_median": statistics.median(reached) if reached else None,
        "steps_to_competence_median_all_seeds": median_never_last(
            [r["steps_to_competence"] for r in per_seed]
        ),
        "fraction_reaching_competence": len(reached) / len(per_seed),
        "steps_to_lasting_competence_median_all_seeds": median_never_last(lasting),
        "fraction_reaching_lasting_competence": sum(x is not None for x in lasting) / len(lasting),
        "final_hit_rate_mean": float(np.mean(hits)),
        "final_hit_rate_median": float(np.median(hits)),
        "final_reward_mean": float(np.mean(rewards)),
        "final_reward_median": float(np.median(rewards)),
        "us_per_step_median": statistics.median(r["us_per_step"] for r in per_seed),
    }
    return {"summary": summary, "per_seed": per_seed}


def fmt(median: float | None) -> str:
    return "none" if median is None else f"{median:g}"


def row(name: str, s: dict[str, Any]) -> str:
    stc = s["steps_to_competence_median"]
    return (
        f"| {name} | {fmt(stc)} "
        f"| {s['fraction_reaching_competence']:.0%} "
        f"| {fmt(s['steps_to_lasting_competence_median_all_seeds'])} "
        f"| {s['fraction_reaching_lasting_competence']:.0%} "
        f"| {s['final_hit_rate_mean']:.1%} / {s['final_hit_rate_median']:.1%} "
        f"| {s['final_reward_mean']:.3f} | {s['us_per_step_median']:.0f} |"
    )


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--no-references", action="store_true", help="skip the references")
    args = p.parse_args()
    result: dict[str, Any] = {
        "setting": {"arena": "room", "teacher": "policy3b", "steps": STEPS, "seeds": list(SEEDS)},
        "definitions": {
            "steps_to_competence": "first step where the hit rate over the preceding 100 "
            "steps is < 2% (rrl.analysis.steps_to_competence); null if never; the median "
            "is over the seeds that reach it",
            "steps_to_lasting_competence": "first step from which that 100-step hit rate "
            "stays < 2% to the end of the run; null if the last window is not",
            "*_median_all_seeds": "median over all 20 seeds, never counting as later than "
            "any step (null when the median seed never gets there)",
            "final_hit_rate": "mean of hit over the last 200 steps",
            "final_reward": "mean teacher reward over the last 200 steps",
            "us_per_step": "wall time of the whole call / steps, median over seeds",
        },
        "controllers": {},
        "references": {},
    }
    jobs = [("controllers", CONTROLLERS)] + (
        [] if args.no_references else [("references", REFERENCES)]
    )
    print(
        "| controller | steps to competence (median) | reaching it | lasting competence "
        "(median, all seeds) | reaching it | final hit rate mean / median "
        "| final reward (mean) | µs/step |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for group, controllers in jobs:
        for name, controller in controllers.items():
            result[group][name] = measure(controller)
            print(row(name, result[group][name]["summary"]), flush=True)
    result.update(
        machine=platform.platform(), python=platform.python_version(), rrl=rrl.__version__
    )
    path = Path(__file__).parent / "results" / "ablations_controllers.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

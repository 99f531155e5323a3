"""Learning by demonstration (MODEL.md §1.3): ``wander`` drives the first steps, the
network the rest, under the paper's exploration teacher and the default preset.

For ``room`` and every arena family, over 10 seeds: wander on its own (all 1000 steps
driven), and the network after 0, 100, 300 and 1000 demonstrated steps (1000 steps in
all). Per run: mean reward over the last 300 steps, coverage of the last 500
(``rrl.analysis.coverage``) and hits in the last 100. Per setting: the IQM over seeds
of the reward, the median coverage, and how many seeds have at most 2 hits in the last
100; plus the mean reward curve (in windows of 50 steps).

    python benches/demonstration.py            # report seeds -> benches/results/demonstration.json
    python benches/demonstration.py --tune     # tuning seeds (printed only)
    python benches/demonstration.py --method bc-ppo   # -> demonstration_bc_ppo.json (rrl[sb3])
    python benches/demonstration.py --doc docs/RESULTS.md   # both files -> its section

``--method bc-ppo`` runs what a user would otherwise do (``rrl.baselines.bc_ppo``):
wander's same demonstrated steps cloned into an SB3 PPO policy, then PPO for the rest
of the 1000 steps. ``--doc`` runs nothing: it writes the section "Learning by
demonstration" of that document (and ``docs/figures/demonstration.png``) from the two
result files.

Room runs use network seeds ``REPORT_SEEDS[:10]`` (``TUNE_SEEDS[:10]`` with
``--tune``); a family's run i draws arena ``seed[i]`` and uses network seed ``seed[i]``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

import rrl
from rrl import analysis
from rrl.analysis.stats import iqm

STEPS = 1000
DEMO_STEPS = (0, 100, 300, 1000)
WINDOW = 50
N_SEEDS = 10


def _overrides(
    arena: str, seed: int, steps: int, demo: int, extra: dict[str, Any]
) -> dict[str, Any]:
    """``rrl.run``'s overrides: ``steps`` steps in ``room`` or arena ``seed`` of a
    family, wander driving the first ``demo``."""
    over: dict[str, Any] = {"seed": seed, "steps": steps}
    if arena != "room":
        over.update(arena__family=arena, arena__seed=seed)
    if demo > 0:
        over.update({"demonstration__source": "wander", "demonstration__steps": demo, **extra})
    return over


def _measures(m: Any, world_arena: Any, arena: str, seed: int, demo: int) -> dict[str, Any]:
    """One run's numbers: final reward, coverage, late hits, the reward curve."""
    reward = m["reward"].to_numpy()
    return {
        "arena": arena,
        "seed": seed,
        "demonstrated": demo,
        "final_reward": float(reward[-300:].mean()),
        "coverage": float(analysis.coverage(m, world_arena, last=500)),
        "hits_last_100": int(m["hit"].tail(100).sum()),
        "curve": [float(x) for x in reward.reshape(-1, WINDOW).mean(axis=1)],
    }


def one(args: tuple[str, int, int, dict[str, Any]]) -> dict[str, Any]:
    """One run: arena (``room`` or a family), seed, demonstrated steps, overrides."""
    arena, seed, demo, extra = args
    r = rrl.run("exploration", **_overrides(arena, seed, STEPS, demo, extra))
    world_arena = rrl._rrl.Arena.load(r.config.arena_spec())
    return _measures(r.metrics, world_arena, arena, seed, demo)


def one_bc_ppo(args: tuple[str, int, int, dict[str, Any]]) -> dict[str, Any]:
    """The same run by behavioural cloning then PPO: wander's first ``demo`` steps
    (those of the rrl run with that demonstration) replayed and cloned, then PPO."""
    from rrl.baselines.bc_ppo import bc_ppo

    arena, seed, demo, _ = args
    drive = rrl.run("exploration", **_overrides(arena, seed, max(demo, 1), demo, {}))
    world_arena = rrl._rrl.Arena.load(drive.config.arena_spec())
    m = bc_ppo(world_arena, "exploration", STEPS, seed, drive.metrics.head(demo))
    return _measures(m, world_arena, arena, seed, demo)


def summary(runs: list[dict[str, Any]]) -> dict[str, Any]:
    rewards = [r["final_reward"] for r in runs]
    return {
        "iqm_final_reward": float(iqm(rewards)),
        "median_coverage": float(np.median([r["coverage"] for r in runs])),
        "seeds_at_most_2_hits": int(sum(r["hits_last_100"] <= 2 for r in runs)),
        "curve": [float(x) for x in np.mean([r["curve"] for r in runs], axis=0)],
        "runs": [{k: v for k, v in r.items() if k != "curve"} for r in runs],
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--tune", action="store_true", help="tuning seeds, print only")
    p.add_argument("--arenas", nargs="*", default=["room", *rrl.arenas.FAMILIES])
    p.add_argument("--demo", nargs="*", type=int, default=list(DEMO_STEPS))
    p.add_argument("--seeds", type=int, default=N_SEEDS)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument(
        "--set", nargs="*", default=[], help="overrides, section.field=value (tuning only)"
    )
    p.add_argument("--method", choices=("rrl", "bc-ppo"), default="rrl")
    p.add_argument("--out", default=None, help="result file (default: by method)")
    p.add_argument("--doc", default=None, help="write this document's section; run nothing")
    a = p.parse_args(argv)
    results_dir = Path(__file__).parent / "results"
    if a.doc is not None:
        return write_doc(Path(a.doc), results_dir)
    name = "demonstration.json" if a.method == "rrl" else "demonstration_bc_ppo.json"
    a.out = a.out or str(results_dir / name)
    seeds = list((rrl.arenas.TUNE_SEEDS if a.tune else rrl.arenas.REPORT_SEEDS)[: a.seeds])
    extra = {k.replace(".", "__"): v for k, v in rrl.experiment.parse_sets(a.set).items()}
    jobs = [(ar, s, d, extra) for ar in a.arenas for d in a.demo for s in seeds]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(a.workers) as pool:
        results = list(pool.map(one if a.method == "rrl" else one_bc_ppo, jobs, chunksize=4))
    out: dict[str, Any] = {
        "what": "exploration teacher, default preset, 1000 steps; wander drives the first "
        "`demonstrated` steps (1000 = wander alone)"
        if a.method == "rrl"
        else "exploration teacher, 1000 steps; wander's first `demonstrated` steps replayed "
        "and cloned into SB3 PPO's policy (BCConfig), then PPO (PPOConfig) for the rest",
        "method": a.method,
        "seeds": "tune" if a.tune else "report",
        "seed_list": seeds,
        "overrides": extra,
        "arenas": {},
    }
    for ar in a.arenas:
        per: dict[str, Any] = {}
        for d in a.demo:
            per[str(d)] = summary(
                [r for r in results if r["arena"] == ar and r["demonstrated"] == d]
            )
        wander = per.get(str(STEPS))
        learned = per.get("300")
        if learned:
            per["targets_300"] = {
                "iqm_final_reward_ge_0.20": learned["iqm_final_reward"] >= 0.20,
                "median_coverage_ge_0.50": learned["median_coverage"] >= 0.50,
                "at_least_8_seeds_at_most_2_hits": learned["seeds_at_most_2_hits"] >= 8,
            }
        if wander and learned:
            gap = learned["iqm_final_reward"] - wander["iqm_final_reward"]
            per["network_minus_wander"] = gap
            per["beats_wander"] = gap > 0
        out["arenas"][ar] = per
        line = "  ".join(
            f"{d}: R {s['iqm_final_reward']:+.3f} cov {s['median_coverage']:.2f} "
            f"ok {s['seeds_at_most_2_hits']}/{len(seeds)}"
            for d, s in ((d, per[str(d)]) for d in a.demo)
        )
        print(f"{ar:10s} {line}", flush=True)
    out["wall_time"] = time.perf_counter() - t0
    if not a.tune:
        Path(a.out).parent.mkdir(parents=True, exist_ok=True)
        Path(a.out).write_text(json.dumps(out, indent=1) + "\n")
        print(f"wrote {a.out}")
    return 0


def write_doc(doc: Path, results_dir: Path) -> int:
    """The section "Learning by demonstration" of ``doc`` and its figure, from both
    result files (``rrl.study.demonstration``)."""
    from rrl.plots.demonstration_curves import demonstration_curves
    from rrl.study import demonstration

    ours = json.loads((results_dir / "demonstration.json").read_text())
    theirs = json.loads((results_dir / "demonstration_bc_ppo.json").read_text())
    figure = doc.parent / "figures" / "demonstration.png"
    demonstration_curves(ours, theirs, figure)
    text = demonstration.section(ours, theirs, figure.relative_to(doc.parent))
    doc.write_text(demonstration.replace_section(doc.read_text(), text))
    print(f"wrote the section of {doc} and {figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

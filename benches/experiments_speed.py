"""Speed of the experiments layer (targets in BENCHMARKS.md).

1. One 2000-step run of ``experiments/collision.toml`` in ``room``, in process
   (``rrl.run``; the loop runs in Rust): target <= 50 ms.
2. A 1000-run sweep of 2000 steps each on every core (``rrl.sweep``, process pool,
   each run saved as a run directory): target <= 60 s on this 2-core machine.

Run from the repository root, after ``pip install .``::

    python benches/experiments_speed.py            # both; ~1 min
    python benches/experiments_speed.py --runs 200 # a shorter sweep

Results go to ``benches/results/experiments_speed.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import tempfile
import time
from pathlib import Path

import rrl


def single_runs(repeats: int) -> list[float]:
    rrl.run("collision", steps=2000, seed=0)  # warm-up
    times = []
    for seed in range(repeats):
        t0 = time.perf_counter()
        rrl.run("collision", steps=2000, seed=seed)
        times.append(time.perf_counter() - t0)
    return times


def one_sweep(runs: int) -> float:
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        frame = rrl.sweep("collision", seeds=runs, steps=2000, out=out, progress=False)
        elapsed = time.perf_counter() - t0
    assert len(frame) == runs
    return elapsed


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=1000, help="runs in the sweep (1000)")
    p.add_argument("--repeats", type=int, default=30, help="single runs timed (30)")
    args = p.parse_args()
    single = single_runs(args.repeats)
    sweep_s = one_sweep(args.runs)
    result = {
        "single_run_2000_steps_s": {
            "median": statistics.median(single),
            "min": min(single),
            "max": max(single),
            "repeats": len(single),
        },
        "sweep": {"runs": args.runs, "steps": 2000, "seconds": sweep_s, "workers": os.cpu_count()},
        "machine": platform.platform(),
        "python": platform.python_version(),
        "rrl": rrl.__version__,
    }
    print("| measurement | value | target |")
    print("|---|---|---|")
    med = statistics.median(single) * 1e3
    print(f"| one 2000-step run of `room` (median of {len(single)}) | {med:.1f} ms | <= 50 ms |")
    workers = os.cpu_count()
    print(f"| {args.runs}-run sweep x 2000 steps, {workers} workers | {sweep_s:.1f} s | <= 60 s |")
    path = Path(__file__).parent / "results" / "experiments_speed.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

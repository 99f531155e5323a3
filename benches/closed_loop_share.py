"""How long a 2000-step closed-loop run takes, and the simulator's share of it.

``rrl.run("experiments/collision.toml")`` (the default preset, ``robust``: 500
features) timed by its own ``wall_time`` (the Rust loop alone, ``_rrl.run_loop``), the
median of ``ROUNDS`` runs; then the simulator alone: a world of the same seed stepped
through the same 2000 actions from Python (``World.step``, which includes one Python
call per step, so it overstates the simulator a little), and ``World.encode`` too.

    RRL_KERNEL=avx2 python benches/closed_loop_share.py
    python benches/closed_loop_share.py --preset paper   # Appendix D's 250 features
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import rrl
from rrl import _rrl
from rrl.experiment import load_config
from rrl.runs import world_seed

ROUNDS = 7
CONFIG = "experiments/collision.toml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--preset", help="network preset (default: the config's, robust)")
    preset = ap.parse_args().preset
    over = {} if preset is None else {"preset": preset}
    walls, sims = [], []
    for _ in range(ROUNDS):
        run = rrl.run(CONFIG, **over)
        walls.append(run.wall_time)
        cfg = load_config(CONFIG, **over)
        world = _rrl.World(cfg.arena_spec(), seed=world_seed(cfg.seed), **cfg.car.keywords())
        actions = [int(a) for a in run.metrics["action"]]
        t0 = time.perf_counter()
        for a in actions:
            world.step(a)
            world.encode()
        sims.append(time.perf_counter() - t0)
    kernel = os.environ.get("RRL_KERNEL", "widest")
    w, s = statistics.median(walls), statistics.median(sims)
    print(
        f"{kernel}: run {w * 1e3:.1f} ms (min {min(walls) * 1e3:.1f}), "
        f"simulator from Python {s * 1e3:.1f} ms (min {min(sims) * 1e3:.1f}), "
        f"{cfg.network_keywords().get('n_features', 250)} features"
    )


if __name__ == "__main__":
    main()

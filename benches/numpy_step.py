"""The same network step in numpy: the comparison a user would otherwise write.

MODEL.md §1.2 vectorised with numpy in float32 at the paper's size (22 inputs x 250
features x 6 actions), timed per step beside ``rrl.Network.step`` driven from Python
and the Rust criterion figure (``cargo bench -p rrl-core --bench step``).

Run from the repository root, after ``pip install .``::

    python benches/numpy_step.py            # prints a Markdown table, writes JSON
    RRL_KERNEL=portable python benches/numpy_step.py --fresh

Results go to ``benches/results/numpy_step.json``. ``--fresh`` (which prints its
table and the raw seconds, and writes no file) measures the regime of
the paper's runs instead: 3000 steps from a freshly made network (no warm-up), numpy
and rrl alike, at the paper's size and at 1,000 features, and prints rrl's speed-up
over numpy for each (the kernel is the one ``RRL_KERNEL`` names, else the widest), and
what the timing loop costs by itself (a step that does nothing).
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import rrl

N_IN, N_ACT = 22, 6
N_FEAT = 250
P = rrl.NetworkConfig.paper()
STEPS = 20_000


class NumpyNetwork:
    """MODEL.md §1.2, one step at a time, in numpy float32."""

    def __init__(self, seed: int, n_feat: int = 250) -> None:
        global N_FEAT
        N_FEAT = n_feat
        self.rng = np.random.default_rng(seed)
        f32 = np.float32
        self.mask_in = self.rng.random((N_IN, N_FEAT)) < P.p_in
        empty = ~self.mask_in.any(axis=0)
        self.mask_in[self.rng.integers(0, N_IN, empty.sum()), np.flatnonzero(empty)] = True
        self.w_in = (self.mask_in / self.mask_in.sum(axis=0)).astype(f32)
        self.mask_out = np.ones((N_FEAT, N_ACT), bool)
        self.w_out = (self.mask_out / self.mask_out.sum(axis=1, keepdims=True)).astype(f32)
        self.e_in = np.zeros((N_IN, N_FEAT), f32)
        self.e_out = np.zeros((N_FEAT, N_ACT), f32)
        self.max_z = np.zeros(N_FEAT, f32)
        self.pred_w = np.zeros(N_FEAT, f32)
        self.pred_trace = np.zeros(N_FEAT, f32)
        self.solid = np.zeros(N_FEAT, f32)
        self.g = np.zeros(N_FEAT, f32)
        self.p = f32(0)
        self.has_prev = False
        self.kappa = f32(np.exp(-1 / P.tau))
        self.kappa_out = f32(np.exp(-1 / P.tau_out))

    def window_max(self, x: np.ndarray, r: int) -> np.ndarray:
        padded = np.pad(x, r)
        return np.lib.stride_tricks.sliding_window_view(padded, 2 * r + 1).max(axis=1)

    def step(self, x: np.ndarray, reward: float) -> int:
        f32 = np.float32
        z = x @ self.w_in + self.rng.uniform(-P.noise_f, P.noise_f, N_FEAT).astype(f32)  # eq. 1
        theta = np.maximum(self.max_z, z) - f32(P.offset)  # A.2
        with np.errstate(divide="ignore", invalid="ignore"):
            low = theta * (z / theta) ** f32(P.scale)
        f = np.where(z <= 0, f32(0), np.where(z >= theta, z, low)).astype(f32)  # A.1
        win = (f > 0) & (f >= self.window_max(f, P.neighborhood))  # eq. 2
        near = self.window_max(np.where(win, f, f32(0)), P.local_neighborhood)
        g = np.where(win, f, f32(P.gamma) * near).astype(f32)  # eq. 3
        p_new = f32(g @ self.pred_w)  # B.7
        if self.has_prev:
            r = f32(reward + P.lambda_ * p_new - self.p)  # eq. 20
            self.pred_w += f32(P.mu) * r * self.pred_trace  # B.5
            self.solid += max(r, f32(0)) * self.g  # eq. 21
            m = np.exp(-f32(P.accum_rate) * self.solid)  # eq. 23
            w = np.maximum(self.w_in + f32(P.alpha) * r * self.e_in * m, f32(0))  # eq. 24
            self.w_in = w / w.sum(axis=0)  # eq. 12
            w = np.maximum(self.w_out + f32(P.alpha_out) * r * self.e_out * m[:, None], f32(0))
            self.w_out = w / w.sum(axis=1, keepdims=True)  # eq. 13
        votes = g @ self.w_out + self.rng.uniform(-P.noise_a, P.noise_a, N_ACT).astype(f32)
        action = int(np.argmax(votes))  # eq. 5
        self.e_in = self.kappa * self.e_in + (1 - self.kappa) * np.outer(x, g) * self.w_in
        hot = np.zeros(N_ACT, f32)
        hot[action] = 1
        self.e_out = (
            self.kappa_out * self.e_out + (1 - self.kappa_out) * np.outer(g, hot) * self.w_out
        )
        self.pred_trace = g + f32(P.upsilon) * self.pred_trace  # B.8
        self.p = f32(g @ self.pred_w)
        self.g, self.max_z, self.has_prev = g, np.maximum(self.max_z, z), True
        return action


def inputs(n: int) -> np.ndarray:
    rng = np.random.default_rng(42)
    x = rng.random((n, N_IN), dtype=np.float32)
    x[:, :2] = rng.random((n, 2)) < 0.1
    return x


def time_steps(step: Callable[[np.ndarray, float], int], xs: np.ndarray) -> float:
    """Seconds per step over ``len(xs)`` steps after a warm-up of 500."""
    for t in range(500):
        step(xs[t], 0.8)
    t0 = time.perf_counter()
    for t in range(len(xs)):
        step(xs[t], -1.0 if t % 7 == 0 else 0.8)
    return (time.perf_counter() - t0) / len(xs)


def time_fresh(step: Callable[[np.ndarray, float], int], xs: np.ndarray) -> float:
    """Seconds per step over ``len(xs)`` steps of a fresh network (no warm-up)."""
    t0 = time.perf_counter()
    for t in range(len(xs)):
        step(xs[t], -1.0 if t % 7 == 0 else 0.8)
    return (time.perf_counter() - t0) / len(xs)


def fresh(steps: int = 3000, rounds: int = 5) -> None:
    """The fresh-network regime: the median of ``rounds`` alternated runs of each."""
    xs = inputs(steps)
    kernel = os.environ.get("RRL_KERNEL", "widest")
    print(f"kernel {kernel}, {steps} steps from a fresh network, median of {rounds}")
    print("| features | numpy µs/step | rrl µs/step | rrl min | speed-up (medians) |")
    print("|---|---|---|---|---|")
    out = {}
    loop = []
    for n_feat in (250, 1000):
        ours, theirs = [], []
        for r in range(rounds):
            loop.append(time_fresh(nothing, xs))
            mu = 0.01 * 250 / n_feat
            net = rrl.Network(seed=r, n_features=n_feat, mu=mu)
            ours.append(time_fresh(net.step, xs))
            theirs.append(time_fresh(NumpyNetwork(r, n_feat).step, xs))
        a, b = statistics.median(ours), statistics.median(theirs)
        cells = f"{b * 1e6:.1f} | {a * 1e6:.2f} | {min(ours) * 1e6:.2f} | {b / a:.0f}x"
        print(f"| {n_feat} | {cells} |")
        out[n_feat] = {"rrl": ours, "numpy": theirs}
    # What the loop costs by itself: a step that is a Python function doing nothing.
    print(f"the timing loop alone: {statistics.median(loop) * 1e6:.2f} µs per step")
    out["loop"] = loop
    print(json.dumps(out))


def nothing(x: np.ndarray, reward: float) -> int:
    """A step that does nothing: what ``time_fresh``'s loop costs by itself."""
    return 0


def main() -> None:
    if "--fresh" in sys.argv:
        fresh()
        return
    xs = inputs(STEPS)
    results = {
        "numpy (float32, vectorised MODEL.md §1.2)": time_steps(NumpyNetwork(0).step, xs),
        "rrl.Network.step from Python": time_steps(rrl.Network(seed=0).step, xs),
    }
    print("| implementation | µs per step | steps/s |")
    print("|---|---|---|")
    for name, sec in results.items():
        print(f"| {name} | {sec * 1e6:.1f} | {1 / sec:,.0f} |")
    out = {
        "steps": STEPS,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "machine": platform.platform(),
        "seconds_per_step": results,
    }
    path = Path(__file__).parent / "results" / "numpy_step.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()

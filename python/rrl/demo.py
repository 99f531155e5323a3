"""A self-contained demo: the network learns a reactive mapping from synthetic sensor
readings, with only rewards and punishments from a teacher.

Each step the "robot" finds itself in one of four situations, with sensor readings
coded as in MODEL.md §2 (two bumpers, five sonars x 4 Gaussian units):

* open space: every sonar far; any forward move is fine;
* front bumper pressed: only a reverse move is fine;
* rear bumper pressed: only a forward move is fine;
* wall close ahead: any turn is fine, going straight is not.

The teacher gives +0.8 for a fine move and -1.0 otherwise (policy 3B's values), one
step late, exactly as the network's ``step(inputs, reward)`` expects. The printed curve
is the mean reward per block of steps; a random policy earns about -0.06.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ._rrl import Network

SONARS = ("left", "forward", "right", "up", "rear")
D_MAX = 3.0
UNITS = 4

FORWARD = {0, 1, 2}
REVERSE = {3, 4, 5}
TURNS = {0, 2, 3, 5}
SITUATIONS: tuple[tuple[str, float, set[int]], ...] = (
    ("open space", 0.55, FORWARD),
    ("front bumper", 0.15, REVERSE),
    ("rear bumper", 0.10, FORWARD),
    ("wall ahead", 0.20, TURNS),
)


def encode(bumper_front: bool, bumper_rear: bool, sonar: npt.ArrayLike) -> npt.NDArray[np.float32]:
    """MODEL.md §2's coding: bumpers, then K=4 Gaussian units per sonar over [0, d_max]."""
    d = np.asarray(sonar, dtype=np.float64)
    centres = np.arange(UNITS) * D_MAX / (UNITS - 1)
    sigma = D_MAX / (2 * (UNITS - 1))
    units = np.exp(-((d[:, None] - centres[None, :]) ** 2) / (2 * sigma**2))
    return np.concatenate([[float(bumper_front), float(bumper_rear)], units.ravel()]).astype(
        np.float32
    )


def situation(rng: np.random.Generator) -> tuple[int, npt.NDArray[np.float32]]:
    """Draw a situation and its coded sensor vector."""
    probs = np.array([s[1] for s in SITUATIONS])
    k = int(rng.choice(len(SITUATIONS), p=probs / probs.sum()))
    sonar = rng.uniform(1.5, D_MAX, size=5)
    front = rear = False
    if k == 1:
        front, sonar[1] = True, rng.uniform(0.15, 0.3)
    elif k == 2:
        rear, sonar[4] = True, rng.uniform(0.15, 0.3)
    elif k == 3:
        sonar[1] = rng.uniform(0.3, 0.8)
    return k, encode(front, rear, sonar)


@dataclass
class DemoResult:
    """Rewards per step and the situation each step was in."""

    rewards: npt.NDArray[np.float32]
    situations: npt.NDArray[np.int64]

    def curve(self, block: int) -> npt.NDArray[np.float64]:
        """Mean reward per block of ``block`` steps."""
        n = len(self.rewards) // block
        return np.asarray(self.rewards[: n * block].reshape(n, block).mean(axis=1), np.float64)


def run(steps: int = 2000, seed: int = 0) -> DemoResult:
    """Run the closed loop: sense, act, be judged one step later."""
    rng = np.random.default_rng(seed)
    net = Network(seed=seed)
    rewards = np.zeros(steps, np.float32)
    kinds = np.zeros(steps, np.int64)
    reward: float | None = None
    for t in range(steps):
        k, x = situation(rng)
        action = net.step(x, reward)
        reward = 0.8 if action in SITUATIONS[k][2] else -1.0
        rewards[t], kinds[t] = reward, k
    return DemoResult(rewards, kinds)


def main(steps: int = 2000, seed: int = 0, block: int = 100) -> DemoResult:
    """Print the learning curve as a small text chart."""
    result = run(steps, seed)
    print(f"rrl demo: {steps} steps, seed {seed}; mean reward per {block} steps")
    print("(teacher: +0.8 for a fitting move, -1.0 otherwise; random policy ~ -0.06)")
    for i, r in enumerate(result.curve(block)):
        bar = "#" * round((r + 1.0) / 1.8 * 40)
        print(f"steps {i * block:5d}-{(i + 1) * block - 1:5d}  {r:+.3f}  {bar}")
    for k, (name, _, _) in enumerate(SITUATIONS):
        late = result.situations[-block * 5 :] == k
        ok = float(np.mean(result.rewards[-block * 5 :][late] > 0)) if late.any() else float("nan")
        print(f"  last {block * 5} steps, {name:13s}: {ok:6.1%} fitting moves")
    return result


def sim_demo(
    steps: int = 2000,
    seed: int = 0,
    block: int = 100,
    out: Path | None = None,
    overwrite: bool = False,
) -> Path:
    """The main demo: collision avoidance (policy 3B) in the simulated room of the
    paper's Figure 8, with the default preset (``robust``) and, beside it, the paper's
    parameters on the same seed. Prints both learning curves and what to look for,
    writes the ``robust`` run's directory with its figures (refusing to replace a
    different run unless ``overwrite``), and returns its path."""
    from .config import DEFAULT_PRESET
    from .runs import run

    mine = run("collision", seed=seed, steps=steps)
    paper = run("collision", seed=seed, steps=steps, preset="paper")
    print(f"rrl demo: collision avoidance in `room`, policy 3B (hit -1.0, else +0.8), seed {seed}")
    print(
        f"`{DEFAULT_PRESET}` (the default) beside `paper` (Appendix D), {steps} steps each, "
        f"{(mine.wall_time + paper.wall_time) * 1e3:.0f} ms in all"
    )
    print(f"{'':13s}  {DEFAULT_PRESET:^22s}  {'paper':^22s}")
    columns = f"{'reward':>7s} {'R-prime':>7s} {'hits':>5s}"
    print(f"{'steps':>13s}  {columns}   {columns}")
    for start in range(0, steps - block + 1, block):
        cells = []
        for r in (mine, paper):
            part = r.metrics.iloc[start : start + block]
            cells.append(
                f"{part['reward'].mean():+.3f} {part['r_internal'].mean():+.3f} "
                f"{int(part['hit'].sum()):5d}"
            )
        print(f"{start:5d}-{start + block - 1:5d}  {cells[0]}   {cells[1]}")
    print(LOOK_FOR.format(figures=(out or Path("runs/demo")) / "figures"))

    def figures(folder: Path) -> None:
        try:
            from . import plots

            arena = mine.world().arena
            plots.save_all(
                mine.metrics,
                mine.network.state(),
                arena,
                arena.bounds,
                folder / "figures",
                title=plots.run_title(mine.config),
            )
        except Exception as e:  # matplotlib missing, or a figure failing: keep the run
            print(f"(no figures: {e})")

    path = mine.save(out or Path("runs/demo"), overwrite=overwrite, extra=figures)
    print(f"wrote {path} (config.json, metrics.parquet, network.npz, figures/)")
    return path


LOOK_FOR = """What to look for:
- hits per 100 steps fall to 0 within the first one or two hundred steps and stay
  there (a car that does not know the room hits on 10-20 of 100 steps);
- R' (the internal reinforcement) leaves R once the predictor starts to anticipate:
  a car that stops hitting earns R = +0.8 every step, and R' falls towards 0 because
  that is now expected (eq. 20); learning then slows down, as the paper says;
- `paper` learns too, more slowly, and some of its runs never stop hitting: they
  settle into bump-and-back-up cycles (this seed is one; docs/RESULTS.md has 20 seeds,
  and `rrl run collision --preset paper --seed N` runs one).
- under policy 3B every move that does not hit earns the same +0.8, so a car that has
  learned often settles into a small loop, or rocks back and forth in place: the paths
  figure shows which, with the coverage of the floor and the rocking index (the share of
  the last 200 steps spent undoing the previous move). `rrl run exploration` rewards
  straight runs instead.
{figures} has the curves with the hits, the car's paths (first and last 100
steps), the actions chosen and the learned feature detectors."""

"""IR-SIM baseline for rrl-sim's criterion bench `sim/step/lab`: the same car in the same arena.

Run from the repository root (needs Python >= 3.11 for `tomllib`; ir-sim is an optional
benchmarking dependency, not in pyproject.toml):

    pip install ir-sim
    MPLBACKEND=Agg python benches/irsim_lab.py

It prints Markdown table rows to stdout and writes `benches/results/irsim_lab.json`.
Exits 2 if `irsim` is not importable.

What is timed. rrl's `World::step(action)` holds one of six actions (left/straight/right x
forward/reverse) for one control step of 1 s at 0.3 m/s, then reads bumpers and the five
sonars. IR-SIM integrates an explicit Euler step of `world.step_time` per `env.step()` and
runs every sensor on every `env.step()`, so one control step here is `round(1 s / dt)` calls
of `env.step([v, steer])` with the same action, plus reading the bumpers (accumulated over
the sub-steps from the contact sensor) and the five sonars (nearest of each lidar's beams).
The primary run uses IR-SIM's default dt = 0.1 s (10 internal steps per control step); a
second run uses dt = 1 s (1 internal step, one sensor pass per control step as in rrl, but
the 0.3 m move is one unchecked Euler jump). Both report seconds per control step (mean,
median), control steps per second, and seconds per internal `env.step()` (mean, median).
Warm-up 1 s, then at least 2000 control steps or 20 s of timing, whichever comes first.
Scene building, YAML generation and action drawing are not timed. Actions: uniform over the
six, from numpy's PCG64 seeded with `--seed`.

Scene mapping (read from `crates/rrl-sim/arenas/lab.toml`, turned into IR-SIM YAML):
- walls -> `linestring` obstacles (closed polylines repeat the first point);
- boxes -> `rectangle` obstacles (length = size x, width = size y, heading = rotation);
- circles (table and chair legs) -> `circle` obstacles;
- `tall` boxes (table top, chair seats), which rrl's car drives under, -> `unobstructed`
  rectangles: no collision, and IR-SIM's lidars skip them too (IR-SIM has no layers);
- start: the arena's first fixed start pose (1.5, 2.5, 0).
Car: `kinematics: {name: acker, wheelbase: 0.3}`, a 0.45 x 0.25 m `rectangle` with
`wheelbase: 0.3`, so IR-SIM's state is the rear axle and the body centre is 0.15 m ahead of
it (rrl's pose is the body centre, its axles at +-0.15 m); |v| = 0.3 m/s, |steer| <= 25 deg,
`collision_mode: contact` (the car stops at obstacles and can drive away, as in rrl; IR-SIM's
default `stop` mode freezes it at the first touch). The car's ground friction is 1.0 so that
contact mode's traction limit (friction * g * dt) lets a reversal reach 0.3 m/s at once.

Sonar mapping: each rrl sonar is a 30 deg cone of 5 rays, evenly from -15 to +15 deg about
its axis, range [0.15, 3] m, reading = nearest echo. Here each one is its own `lidar2d` with
`number: 5`, `angle_range: 30 deg`, `range_min: 0.15`, `range_max: 3.0`, mounted by `offset`
at rrl's mount pose (shifted +0.15 m in x into IR-SIM's rear-axle frame): left (0, +0.125,
90 deg), forward (0.225, 0, 0), right (0, -0.125, -90 deg), up (0.205, 0, 0), rear (-0.225,
0, 180 deg) in rrl's body frame. So 5 lidars x 5 beams = the same 25 rays. Reading = min of
the 5 beams. Not modelled by IR-SIM: the specular (22.5 deg) and thin-target echo loss, and
layers (the up sonar hears the floor obstacles here, not the table top).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.metadata
import itertools
import json
import math
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

# The car (rrl-sim's CarConfig::default()).
LENGTH, WIDTH, WHEELBASE = 0.45, 0.25, 0.30
STEERING = math.radians(25.0)
SPEED = 0.3
CONTROL_STEP = 1.0  # seconds of simulated time per control step
REAR_AXLE_X = -WHEELBASE / 2  # rear axle in rrl's body frame; IR-SIM's state sits there

# rrl's sonars: (name, mount x, mount y, axis in degrees), body frame (x forward, y left).
SONARS = [
    ("left", 0.0, WIDTH / 2, 90.0),
    ("forward", LENGTH / 2, 0.0, 0.0),
    ("right", 0.0, -WIDTH / 2, -90.0),
    ("up", LENGTH / 2 - 0.02, 0.0, 0.0),
    ("rear", -LENGTH / 2, 0.0, 180.0),
]
CONE_DEG, N_RAYS, D_MIN, D_MAX = 30.0, 5, 0.15, 3.0

# Actions 0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR as IR-SIM acker commands [v, steer].
ACTIONS = [
    np.array([[sign * SPEED], [steer * STEERING]])
    for sign in (1.0, -1.0)
    for steer in (1.0, 0.0, -1.0)
]


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--arena", type=Path, default=ROOT / "crates/rrl-sim/arenas/lab.toml")
    parser.add_argument("--out", type=Path, default=ROOT / "benches/results/irsim_lab.json")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument(
        "--step-times", type=float, nargs="+", default=[0.1, 1.0], help="IR-SIM dt per run (s)"
    )
    parser.add_argument("--min-steps", type=int, default=2000, help="stop after this many")
    parser.add_argument("--max-seconds", type=float, default=20.0, help="or after this long")
    parser.add_argument("--warmup-seconds", type=float, default=1.0)
    return parser.parse_args()


def import_irsim() -> Any:
    """Import irsim headless; its import-time backend probing prints to stdout, sent to stderr."""
    os.environ.setdefault("MPLBACKEND", "Agg")
    try:
        with contextlib.redirect_stdout(sys.stderr):
            import irsim
    except ImportError as err:
        print(
            f"irsim is not importable ({err}); install it with: pip install ir-sim", file=sys.stderr
        )
        sys.exit(2)
    return irsim


def world_yaml(arena: dict[str, Any], dt: float) -> dict[str, Any]:
    """The IR-SIM world dict for an rrl arena (TOML already parsed) and step time `dt`."""

    def obstacle(shape: dict[str, Any], state: list[float], layer: str) -> dict[str, Any]:
        # A `tall` obstacle (table top, chair seat) does not stop rrl's car, which drives
        # under it; IR-SIM has no layers, so it becomes `unobstructed` (lidars skip it too).
        return {"shape": shape, "state": state, "unobstructed": layer == "tall"}

    obstacles = []
    for wall in arena.get("walls", []):
        points = [[float(x), float(y)] for x, y in wall["points"]]
        if wall.get("closed", False):
            points.append(list(points[0]))
        shape = {"name": "linestring", "vertices": points}
        obstacles.append(obstacle(shape, [0.0, 0.0, 0.0], wall.get("layer", "both")))
    for box in arena.get("boxes", []):
        (cx, cy), (sx, sy) = box["center"], box["size"]
        shape = {"name": "rectangle", "length": sx, "width": sy}
        state = [cx, cy, math.radians(box.get("rotation_deg", 0.0))]
        obstacles.append(obstacle(shape, state, box.get("layer", "floor")))
    for circle in arena.get("circles", []):
        (cx, cy), shape = circle["center"], {"name": "circle", "radius": circle["radius"]}
        obstacles.append(obstacle(shape, [cx, cy, 0.0], circle.get("layer", "floor")))

    # The walls' bounding box is the world's extent.
    corners = [p for wall in arena["walls"] for p in wall["points"]]
    xs, ys = [float(p[0]) for p in corners], [float(p[1]) for p in corners]

    start = arena["starts"][0]
    heading = math.radians(start.get("heading_deg", 0.0))
    rear_x = start["x"] + REAR_AXLE_X * math.cos(heading)
    rear_y = start["y"] + REAR_AXLE_X * math.sin(heading)
    lidars = [
        {
            "name": "lidar2d",
            "range_min": D_MIN,
            "range_max": D_MAX,
            "angle_range": math.radians(CONE_DEG),
            "number": N_RAYS,
            "offset": [mx - REAR_AXLE_X, my, math.radians(deg)],
        }
        for _, mx, my, deg in SONARS
    ]
    robot = {
        "kinematics": {"name": "acker", "wheelbase": WHEELBASE},
        "shape": {"name": "rectangle", "length": LENGTH, "width": WIDTH, "wheelbase": WHEELBASE},
        "state": [rear_x, rear_y, heading, 0.0],
        "vel_max": [SPEED, STEERING],
        "vel_min": [-SPEED, -STEERING],
        "friction": 1.0,
        "sensors": lidars,
    }
    world = {  # IR-SIM names the world after the YAML file
        "width": max(xs) - min(xs),
        "height": max(ys) - min(ys),
        "offset": [min(xs), min(ys)],
        "step_time": dt,
        "collision_mode": "contact",
    }
    return {"world": world, "robot": [robot], "obstacle": obstacles}


def control_step(env: Any, robot: Any, command: np.ndarray, n_sub: int, stamps: list[int]):
    """Hold `command` for `n_sub` env steps; return (bumper_front, bumper_rear, 5 sonar ranges).

    Appends a perf_counter_ns stamp after each internal step (the caller stamps the start).
    """
    front = rear = False
    for _ in range(n_sub):
        env.step(command)
        if robot.contact.in_contact:  # a bumper: front or rear by the contact point's side
            x, y, theta = robot.state[0, 0], robot.state[1, 0], robot.state[2, 0]
            for report in robot.contact.reports:
                px, py = report.point[0] - x, report.point[1] - y
                along = px * math.cos(theta) + py * math.sin(theta) + REAR_AXLE_X
                if along > 1e-3 or (along >= -1e-3 and command[0, 0] > 0):
                    front = True
                else:
                    rear = True
        stamps.append(time.perf_counter_ns())
    sonars = [float(lidar.range_data.min()) for lidar in robot.sensors]
    return front, rear, sonars


def run(irsim: Any, arena: dict[str, Any], dt: float, args: argparse.Namespace) -> dict[str, Any]:
    import yaml  # an ir-sim dependency

    n_sub = max(1, round(CONTROL_STEP / dt))
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{arena.get('name', 'arena')}.yaml"
        path.write_text(yaml.safe_dump(world_yaml(arena, dt), sort_keys=False))
        env = irsim.make(
            str(path), display=False, disable_all_plot=True, log_level="WARNING", seed=args.seed
        )
    robot = env.robot
    assert robot.kinematics == "acker" and len(robot.sensors) == len(SONARS)
    actions = np.random.default_rng(args.seed).integers(0, len(ACTIONS), size=10**6)

    # Warm up, then time control steps.
    k, stamps = 0, []
    deadline = time.perf_counter() + args.warmup_seconds
    while time.perf_counter() < deadline:
        control_step(env, robot, ACTIONS[actions[k]], n_sub, stamps)
        k += 1
    warmup_steps = k

    step_ns, sub_ns, hits, moved = [], [], 0, 0.0
    start = time.perf_counter_ns()
    end = start + int(args.max_seconds * 1e9)
    while len(step_ns) < args.min_steps and time.perf_counter_ns() < end:
        before = robot.state[:2, 0].copy()
        stamps = [time.perf_counter_ns()]
        front, rear, _ = control_step(env, robot, ACTIONS[actions[k]], n_sub, stamps)
        stamps.append(time.perf_counter_ns())
        step_ns.append(stamps[-1] - stamps[0])
        sub_ns.extend(b - a for a, b in itertools.pairwise(stamps[:-1]))
        hits += front or rear
        moved += float(np.linalg.norm(robot.state[:2, 0] - before))
        k += 1
    timed_s = (time.perf_counter_ns() - start) / 1e9
    env.end(0)

    mean_s = statistics.fmean(step_ns) / 1e9
    return {
        "step_time_s": dt,
        "internal_steps_per_control_step": n_sub,
        "warmup_control_steps": warmup_steps,
        "control_steps": len(step_ns),
        "timed_seconds": round(timed_s, 3),
        "control_step_mean_s": mean_s,
        "control_step_median_s": statistics.median(step_ns) / 1e9,
        "control_steps_per_second": 1.0 / mean_s,
        "internal_step_mean_s": statistics.fmean(sub_ns) / 1e9,
        "internal_step_median_s": statistics.median(sub_ns) / 1e9,
        "control_steps_with_bumper_hit": hits,
        "rear_axle_path_m_per_control_step": moved / len(step_ns),
    }


def machine() -> dict[str, Any]:
    cpu = platform.processor() or "unknown"
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    return {
        "platform": platform.platform(),
        "cpu": cpu,
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "shapely": importlib.metadata.version("shapely"),
    }


def main() -> None:
    import tomllib  # Python >= 3.11

    args = parse_args()
    irsim = import_irsim()
    arena = tomllib.loads(args.arena.read_text())
    version = importlib.metadata.version("ir-sim")

    runs = [run(irsim, arena, dt, args) for dt in args.step_times]

    import matplotlib.pyplot as plt

    result = {
        "bench": "irsim/step/lab",
        "compares_with": "rrl-sim criterion sim/step/lab",
        "irsim_version": version,
        "arena": str(
            args.arena.relative_to(ROOT) if args.arena.is_relative_to(ROOT) else args.arena
        ),
        "seed": args.seed,
        "control_step_sim_seconds": CONTROL_STEP,
        "sonars": {"lidars": len(SONARS), "beams_each": N_RAYS, "cone_deg": CONE_DEG},
        "figures_open": len(plt.get_fignums()),  # 0: nothing was rendered
        "machine": machine(),
        "runs": runs,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=2) + "\n")

    print(
        "| simulator | dt (s) x steps | ms / control step (mean, median) | control steps/s "
        "| ms / env.step (mean, median) |"
    )
    print("|---|---|---|---|---|")
    for r in runs:
        print(
            f"| IR-SIM {version} | {r['step_time_s']:g} x {r['internal_steps_per_control_step']} "
            f"| {r['control_step_mean_s'] * 1e3:.3f}, {r['control_step_median_s'] * 1e3:.3f} "
            f"| {r['control_steps_per_second']:.1f} "
            f"| {r['internal_step_mean_s'] * 1e3:.3f}, {r['internal_step_median_s'] * 1e3:.3f} |"
        )


if __name__ == "__main__":
    main()

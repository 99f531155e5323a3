"""The ``rrl`` argument parser: one sub-command per job, each bound to its function in
:mod:`rrl.cli.commands`, with the examples every ``rrl --help`` ends with. What ships
(experiments, presets, arenas, teachers) is listed from the package itself
(:func:`catalogue`), so the help cannot fall behind it."""

from __future__ import annotations

import argparse
import re
import textwrap

from .. import __version__
from .commands import (
    cmd_demo,
    cmd_drive,
    cmd_export,
    cmd_import,
    cmd_plot,
    cmd_reproduce,
    cmd_run,
    cmd_sweep,
)

EPILOG = """examples:
  rrl demo                                     learn collision avoidance in `room`, write figures
  rrl run collision --seed 3 --out runs/c3     one run of the shipped `collision` experiment
  rrl run exploration --set network.alpha=0.2 --set arena.name=lab
  rrl sweep policies --seeds 20                policies 1, 2, 3A, 3B, 20 seeds each
  rrl sweep collision --seeds 10 --grid network.alpha=0.05,0.1,0.2
  rrl plot runs/c3                             figures of a run (or of a sweep folder)
  rrl reproduce                                the paper's experiments beside its numbers
"""

WIDTH = 88


_REFERENCE = re.compile(r"\s*\((?:[A-E]\.\d+|eq\. [^)]*|docs/[^)]*|rrl\.[^)]*)\)")
"""A parenthesised pointer into the paper or the code (``(B.5)``, ``(docs/RESULTS.md,
...)``): left out of the help, which must read without them."""


def _first_sentence(text: str) -> str:
    flat = _REFERENCE.sub("", " ".join(text.split()))
    end = flat.find(". ")
    return flat if end < 0 else flat[: end + 1]


def _experiment_summary(name: str) -> str:
    """The first sentence of a shipped experiment file's opening comment."""
    from ..experiment.load import EXPERIMENTS_DIR

    lines = []
    for line in (EXPERIMENTS_DIR / f"{name}.toml").read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("# "))
    return _first_sentence(" ".join(lines)) or name


def _entries(rows: list[tuple[str, str]]) -> list[str]:
    width = max(len(k) for k, _ in rows) + 2
    out = []
    for key, text in rows:
        wrapped = textwrap.wrap(text, WIDTH - width - 2) or [""]
        out.append(f"  {key.ljust(width)}{wrapped[0]}")
        out += [" " * (width + 2) + w for w in wrapped[1:]]
    return out


def catalogue() -> str:
    """What ships, for ``rrl run --help`` and ``rrl sweep --help``: the experiments (by
    the first sentence of their files), the presets (by what each is for), the arenas,
    the arena families and the teachers, read from the package."""
    from .. import _rrl
    from ..config import DEFAULT_PRESET, PRESETS
    from ..experiment import shipped_experiments

    experiments = [(n, _experiment_summary(n)) for n in shipped_experiments()]
    presets = [
        (n + (" (default)" if n == DEFAULT_PRESET else ""), _first_sentence(p.why))
        for n, p in PRESETS.items()
    ]
    arenas = [(n, _rrl.Arena.load(n).description) for n in _rrl.Arena.names()]
    families = ", ".join(_rrl.Arena.families())
    teachers = ", ".join(_rrl.Teacher.names())
    lines = ["shipped experiments (CONFIG: a name below, or the path of a TOML file):"]
    lines += _entries(experiments)
    lines += ["", "presets (--preset NAME; --set network.FIELD=... still wins):"]
    lines += _entries(presets)
    lines += ["", "arenas (--set arena.name=NAME, or the path of an arena TOML file):"]
    lines += _entries(arenas)
    lines += textwrap.wrap(
        f"seeded arena families (--set arena.family=NAME --set arena.seed=N): {families}",
        WIDTH,
        initial_indent="",
        subsequent_indent="  ",
    )
    lines += textwrap.wrap(
        f"teachers (--set teacher.policy=NAME): {teachers}", WIDTH, subsequent_indent="  "
    )
    return "\n".join(lines) + "\n"


def add_config(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "config",
        metavar="CONFIG",
        help="a shipped experiment's name (listed below) or the path of an experiment TOML file",
    )
    p.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="SECTION.FIELD=VALUE",
        help="override a config field (repeatable), e.g. network.alpha=0.2 or "
        "arena.name=lab; a misspelt field is named with the closest valid one",
    )
    p.add_argument("--steps", type=int, help="control steps (overrides the config)")
    p.add_argument(
        "--preset",
        metavar="NAME",
        help="network parameters to start from (listed below; default robust); "
        "--set network.* still wins",
    )
    p.add_argument(
        "--allow-python",
        action="store_true",
        help="let the config's teacher.python import and run its Python code "
        "(refused otherwise: a config file must not run code you did not allow)",
    )


def _sub(
    sub: argparse._SubParsersAction[argparse.ArgumentParser],
    name: str,
    summary: str,
    description: str,
    epilog: str | None = None,
) -> argparse.ArgumentParser:
    return sub.add_parser(
        name,
        help=summary,
        description=textwrap.fill(description, WIDTH),
        epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


def parser() -> argparse.ArgumentParser:
    """The argument parser, one sub-command per job."""
    p = argparse.ArgumentParser(
        prog="rrl",
        description=textwrap.fill(
            "Rapid reinforcement learning of reactive robot controllers (Fagg, Lotspeich, "
            "Hoff & Bekey): a teacher gives only rewards and punishments, and a simulated "
            "radio-controlled car with five sonars and two bumpers learns a reactive "
            "control policy. `rrl COMMAND --help` explains each command.",
            WIDTH,
        ),
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"rrl {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    shipped = catalogue()

    r = _sub(
        sub,
        "run",
        "run one experiment and save its run directory",
        "Runs one experiment (a shipped one or a TOML file) for its steps, learning "
        "online, prints what the car did, and writes a run directory: the resolved "
        "config, the per-step metrics (Parquet), the trained network and the figures.",
        shipped,
    )
    add_config(r)
    r.add_argument("--seed", type=int, help="seed (overrides the config)")
    r.add_argument(
        "--out",
        help="run directory (default runs/<name>-<preset>-seed<seed>[-steps<n>][-<sets>])",
    )
    r.add_argument(
        "--overwrite",
        action="store_true",
        help="replace the run in --out if it holds a different one (all its files go)",
    )
    r.add_argument("--no-plots", action="store_true", help="do not draw the figures")
    r.add_argument("--gif", action="store_true", help="also write an animated GIF of the car")
    r.add_argument(
        "--watch",
        action="store_true",
        help="show the run in a live view (the car, its sonar cones and echoes, bumpers, "
        "trail and the learning curve); the run's results are the same as without it",
    )
    r.add_argument(
        "--watch-speed",
        type=float,
        metavar="STEPS_PER_S",
        help="--watch: control steps shown per second (default: as fast as drawing allows)",
    )
    r.set_defaults(func=cmd_run)

    s = _sub(
        sub,
        "sweep",
        "run an experiment over seeds and a parameter grid",
        "Runs an experiment for seeds 0..N-1 at every point of a parameter grid, on every "
        "core, and writes one run directory per run and summary.csv. A sweep that is "
        "stopped (Ctrl-C) or run again resumes: finished runs are kept.",
        shipped,
    )
    add_config(s)
    s.add_argument("--seeds", type=int, default=20, help="seeds 0..N-1 per grid point (20)")
    s.add_argument(
        "--grid",
        action="append",
        metavar="SECTION.FIELD=V1,V2,...",
        help="a grid axis (repeatable); default: the config's [grid] table",
    )
    s.add_argument(
        "--out", help="sweep folder (default runs/sweep-<config>-<preset>[-steps<n>][-<sets>])"
    )
    s.add_argument("--workers", type=int, help="processes (default: every core)")
    s.add_argument(
        "--backend",
        choices=("process", "ray"),
        default="process",
        help="where the runs go: `process`, a pool of processes on this machine (the "
        "default); `ray`, a Ray cluster (needs `pip install ray`)",
    )
    s.add_argument(
        "--ray-address",
        metavar="ADDRESS",
        help="with --backend ray: the cluster to join, e.g. ray://host:10001 (default: "
        "start a Ray on this machine)",
    )
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=cmd_sweep)

    pl = _sub(
        sub,
        "plot",
        "draw the figures of a run or a sweep folder",
        "Draws the figures of a run directory (reinforcement, hits, actions, paths, "
        "feature detectors) or, for a sweep folder, the reinforcement of all its runs "
        "by grid point. A damaged run is named and skipped.",
    )
    pl.add_argument("path", help="a run directory or a sweep folder")
    pl.add_argument("--out", help="where to write (default <path>/figures)")
    pl.add_argument("--gif", action="store_true", help="also an animated GIF (runs only)")
    pl.set_defaults(func=cmd_plot)

    rp = _sub(
        sub,
        "reproduce",
        "run the paper's experiments and write a report beside its numbers",
        "Runs the paper's experiments (policies 1, 2, 3A, 3B and exploration) over "
        "seeds with one preset and writes a report (report.md, claims.json, figures) "
        "that sets every result beside the paper's and says whether it is matched. "
        "--full runs the whole study behind docs/RESULTS.md instead: both presets, the "
        "ablations, a sensitivity sweep, every arena and the baselines (7720 runs: "
        "about half an hour on two cores with the sb3 extra). Everything goes under "
        "runs/ unless --out or --doc say otherwise; a second call resumes. A progress "
        "bar counts the runs on a terminal.",
    )
    rp.add_argument(
        "--out", default="runs/reproduce", help="report folder (default runs/reproduce)"
    )
    rp.add_argument("--seeds", type=int, help="seeds per experiment (10; --full: 20)")
    rp.add_argument("--steps", type=int, default=2000, help="steps per run (2000)")
    rp.add_argument(
        "--full",
        action="store_true",
        help="the whole reproduction study (presets, ablations, sensitivity, arenas, "
        "baselines) written to --doc",
    )
    rp.add_argument(
        "--doc",
        help="--full: the document to write (default <runs>/RESULTS.md; "
        "--doc docs/RESULTS.md replaces the shipped one)",
    )
    rp.add_argument(
        "--runs", default="runs/results", help="--full: run folders (default runs/results)"
    )
    rp.add_argument("--workers", type=int, help="--full: processes (default: every core)")
    rp.add_argument(
        "--preset",
        metavar="NAME",
        help="without --full: the preset to run, one of the two the study compares: "
        "paper (the default) or fast-predictor",
    )
    rp.add_argument(
        "--no-progress", action="store_true", help="no progress bar, even on a terminal"
    )
    rp.set_defaults(func=cmd_reproduce)

    ex = _sub(
        sub,
        "export",
        "write a run directory as an MCAP file of ROS 2 messages (for Foxglove)",
        "Writes the run's sonars (sensor_msgs/msg/Range), bumpers, pose (tf, "
        "nav_msgs/msg/Odometry), actions and R, R' as ROS 2 messages at the control period. "
        "Needs the ROS extra: pip install 'rrl[ros]'. Open the file in Foxglove with the "
        "layout rrl/formats/foxglove_layout.json.",
    )
    ex.add_argument("run", help="a run directory (rrl run --out ...)")
    ex.add_argument("--format", choices=("mcap",), default="mcap", help="file format (mcap)")
    ex.add_argument("-o", "--out", help="the file to write (default <run>.mcap beside the run)")
    ex.set_defaults(func=cmd_export)

    im = _sub(
        sub,
        "import",
        "read a ROS 2 bag or MCAP recording of a robot into an rrl drive (Parquet)",
        "Reads ranges, bumpers and velocity commands (geometry_msgs/msg/Twist, "
        "mapped to the nearest of the six actions) through a TOML mapping of topics to "
        "sensors into a Parquet file of rrl's sensor columns and an action column. Needs "
        "the ROS extra: pip install 'rrl[ros]'. Example mapping: "
        "rrl/formats/mapping.example.toml.",
    )
    im.add_argument("bag", help="a ROS 2 bag folder or an .mcap file")
    im.add_argument("--map", required=True, metavar="MAPPING.toml", help="topics to sensors")
    im.add_argument("-o", "--out", required=True, help="the Parquet file to write")
    im.set_defaults(func=cmd_import)

    d = _sub(
        sub,
        "demo",
        "learn collision avoidance in `room` and write the figures",
        "Runs the shipped `collision` experiment (policy 3B: a hit gives -1.0, any other "
        "step +0.8, in the 6 m x 4 m room of the paper's Figure 8) with the default "
        "preset and, beside it, with the paper's parameters on the same seed; prints "
        "both learning curves with what to look for and writes the run directory with "
        "figures. --synthetic runs a simulator-free demo on four sensed situations.",
    )
    d.add_argument("--steps", type=int, default=2000, help="control steps (default 2000)")
    d.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    d.add_argument("--block", type=int, default=100, help="steps per curve point (default 100)")
    d.add_argument("--out", help="run directory (default runs/demo, or runs/demo-seed<s>-steps<n>)")
    d.add_argument("--overwrite", action="store_true", help="replace a different run in the folder")
    d.add_argument("--synthetic", action="store_true", help="the simulator-free demo")
    d.set_defaults(func=cmd_demo)

    dr = _sub(
        sub,
        "drive",
        "drive the car from the keyboard, recording a demonstration",
        "Opens a view of the simulated car and drives it from the keyboard: q w e are "
        "left, straight and right forward (LF SF RF), a s d the same in reverse (LR SR "
        "RR), x stops. The drive is written as Parquet, which an experiment replays as a "
        "demonstration ([demonstration] source = <file>).",
    )
    dr.add_argument("--out", default="drive.parquet", help="recording (drive.parquet)")
    dr.add_argument("--arena", default="room", help="a shipped arena or an arena file (room)")
    dr.add_argument("--seed", type=int, default=0, help="world seed (0)")
    dr.add_argument("--keys", help="headless: these keys in order, no window (e.g. wwwqqe)")
    dr.set_defaults(func=cmd_drive)
    return p

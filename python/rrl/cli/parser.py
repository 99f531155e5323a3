"""The ``rrl`` argument parser: one sub-command per job, each bound to its function in
:mod:`rrl.cli.commands`, with the examples every ``rrl --help`` ends with."""

from __future__ import annotations

import argparse

from .. import __version__
from .commands import cmd_demo, cmd_drive, cmd_plot, cmd_reproduce, cmd_run, cmd_sweep

EPILOG = """examples:
  rrl demo                                     learn collision avoidance in `room`, write figures
  rrl run collision --seed 3 --out runs/c3     one run of experiments/collision.toml
  rrl run experiments/exploration.toml --set network.alpha=0.2
  rrl sweep policies --seeds 20                policies 1, 2, 3A, 3B, 20 seeds each
  rrl sweep collision --seeds 10 --grid network.alpha=0.05,0.1,0.2
  rrl plot runs/c3                             figures of a run (or of a sweep folder)
  rrl reproduce --out reports/paper            the paper's experiments beside its numbers
"""


def add_config(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", help="experiment TOML file, or a shipped name (collision, ...)")
    p.add_argument(
        "--set",
        dest="sets",
        action="append",
        default=[],
        metavar="SECTION.FIELD=VALUE",
        help="override a config field (repeatable), e.g. network.alpha=0.2",
    )
    p.add_argument("--steps", type=int, help="control steps (overrides the config)")
    p.add_argument(
        "--preset",
        help="network parameters to start from: robust (the default), paper or "
        "fast-predictor (rrl.PRESETS); --set network.* still wins",
    )
    p.add_argument(
        "--allow-python",
        action="store_true",
        help="let the config's teacher.python import and run its Python code "
        "(refused otherwise: a config file must not run code you did not allow)",
    )


def parser() -> argparse.ArgumentParser:
    """The argument parser, one sub-command per job."""
    p = argparse.ArgumentParser(
        prog="rrl",
        description="Rapid reinforcement learning of reactive robot controllers "
        "(Fagg, Lotspeich, Hoff & Bekey): a teacher gives only rewards and punishments, "
        "and a simulated radio-controlled car with five sonars and two bumpers learns "
        "a reactive control policy.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"rrl {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    r = sub.add_parser("run", help="run one experiment and save its run directory")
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
    r.set_defaults(func=cmd_run)

    s = sub.add_parser("sweep", help="run an experiment over seeds and a parameter grid")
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
    s.add_argument("--backend", choices=("process", "ray"), default="process")
    s.add_argument("--ray-address", help="Ray cluster address (default: a local Ray)")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.set_defaults(func=cmd_sweep)

    pl = sub.add_parser("plot", help="draw the figures of a run or a sweep folder")
    pl.add_argument("path", help="a run directory or a sweep folder")
    pl.add_argument("--out", help="where to write (default <path>/figures)")
    pl.add_argument("--gif", action="store_true", help="also an animated GIF (runs only)")
    pl.set_defaults(func=cmd_plot)

    rp = sub.add_parser("reproduce", help="run the paper's experiments and write a report")
    rp.add_argument("--out", default="reports/paper", help="report folder (reports/paper)")
    rp.add_argument("--seeds", type=int, help="seeds per experiment (10; --full: 20)")
    rp.add_argument("--steps", type=int, default=2000, help="steps per run (2000)")
    rp.add_argument(
        "--full",
        action="store_true",
        help="the whole reproduction study (presets, ablations, sensitivity, arenas, baselines) "
        "written to --doc",
    )
    rp.add_argument(
        "--doc", default="docs/RESULTS.md", help="--full: the document (docs/RESULTS.md)"
    )
    rp.add_argument("--runs", default="runs/results", help="--full: run folders (runs/results)")
    rp.add_argument("--workers", type=int, help="--full: processes (default: every core)")
    rp.add_argument("--preset", help="without --full: the preset to run (paper)")
    rp.set_defaults(func=cmd_reproduce)

    d = sub.add_parser(
        "demo",
        help="learn collision avoidance in `room` and write the figures",
        description="Runs experiments/collision.toml (policy 3B in the room of the paper's "
        "Figure 8), prints the learning curve and writes the run directory with figures. "
        "--synthetic runs the simulator-free demo instead.",
    )
    d.add_argument("--steps", type=int, default=2000, help="control steps (default 2000)")
    d.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    d.add_argument("--block", type=int, default=100, help="steps per curve point (default 100)")
    d.add_argument("--out", help="run directory (default runs/demo, or runs/demo-seed<s>-steps<n>)")
    d.add_argument("--overwrite", action="store_true", help="replace a different run in the folder")
    d.add_argument("--synthetic", action="store_true", help="the simulator-free demo")
    d.set_defaults(func=cmd_demo)

    dr = sub.add_parser(
        "drive",
        help="drive the car from the keyboard, recording a demonstration",
        description="q w e: LF SF RF, a s d: LR SR RR, x: stop. The drive is written as "
        "Parquet, for [demonstration] source = <file> (rrl.drive).",
    )
    dr.add_argument("--out", default="drive.parquet", help="recording (drive.parquet)")
    dr.add_argument("--arena", default="room", help="a shipped arena or an arena file (room)")
    dr.add_argument("--seed", type=int, default=0, help="world seed (0)")
    dr.add_argument("--keys", help="headless: these keys in order, no window (e.g. wwwqqe)")
    dr.set_defaults(func=cmd_drive)
    return p

"""The ``rrl`` command line. ``rrl demo`` runs the self-contained demo."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from . import __version__


def _demo(args: argparse.Namespace) -> int:
    from . import demo

    demo.main(steps=args.steps, seed=args.seed, block=args.block)
    return 0


def parser() -> argparse.ArgumentParser:
    """The argument parser, one sub-command per job."""
    p = argparse.ArgumentParser(
        prog="rrl",
        description="Rapid reinforcement learning of reactive robot controllers "
        "(Fagg, Lotspeich, Hoff & Bekey).",
    )
    p.add_argument("--version", action="version", version=f"rrl {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    d = sub.add_parser(
        "demo",
        help="learn a reactive mapping from synthetic sensor readings and print the curve",
        description="The network learns which move fits each of four sensed situations "
        "(open space, front bumper, rear bumper, wall ahead) from +0.8 / -1.0 "
        "reinforcement alone, and prints its learning curve.",
    )
    d.add_argument("--steps", type=int, default=2000, help="control steps (default 2000)")
    d.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    d.add_argument("--block", type=int, default=100, help="steps per curve point (default 100)")
    d.set_defaults(func=_demo)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``rrl`` command."""
    args = parser().parse_args(argv)
    if getattr(args, "steps", 1) <= 0 or getattr(args, "block", 1) <= 0:
        print("rrl: --steps and --block must be positive", file=sys.stderr)
        return 2
    code: int = args.func(args)
    return code


if __name__ == "__main__":
    raise SystemExit(main())

"""The ``rrl`` command line: ``rrl run | sweep | plot | reproduce | demo``.

Every command prints what it wrote; ``rrl COMMAND --help`` explains its options.
Configs are the TOML files of ``experiments/`` (or a shipped name: ``collision``,
``exploration``, ``policies``, ``staged``); ``--set section.field=value`` overrides
any field, e.g. ``--set network.alpha=0.2 --set arena.name=lab``.

No command replaces a run silently: the default folders are named for what
distinguishes runs (experiment, preset, seed, steps when not the file's, ``--set``
values), and writing over a folder that holds a different run needs ``--overwrite``.
Errors print one line, ``rrl: ...``, and exit 1; Ctrl-C exits 130.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from . import __version__
from .errors import InvalidRun, RrlError, SweepInterrupted

EPILOG = """examples:
  rrl demo                                     learn collision avoidance in `room`, write figures
  rrl run collision --seed 3 --out runs/c3     one run of experiments/collision.toml
  rrl run experiments/exploration.toml --set network.alpha=0.2
  rrl sweep policies --seeds 20                policies 1, 2, 3A, 3B, 20 seeds each
  rrl sweep collision --seeds 10 --grid network.alpha=0.05,0.1,0.2
  rrl plot runs/c3                             figures of a run (or of a sweep folder)
  rrl reproduce --out reports/paper            the paper's experiments beside its numbers
"""


def _add_config(p: argparse.ArgumentParser) -> None:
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
        help="network parameters to start from: paper (default) or fast-predictor "
        "(rrl.PRESETS); --set network.* still wins",
    )
    p.add_argument(
        "--allow-python",
        action="store_true",
        help="let the config's teacher.python import and run its Python code "
        "(refused otherwise: a config file must not run code you did not allow)",
    )


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    from .experiment import parse_sets

    overrides = {k.replace(".", "__"): v for k, v in parse_sets(args.sets).items()}
    if args.preset is not None:
        overrides["preset"] = args.preset
    for flag in ("steps", "seed"):  # the flag wins over `--set steps=...`
        if getattr(args, flag, None) is not None:
            overrides[flag] = getattr(args, flag)
    return overrides


def _resolved(args: argparse.Namespace) -> Any:
    """The experiment with every override applied: `--set` keys are config fields
    only (not arguments of `rrl.run`, such as `teacher` or `allow_python`)."""
    from .experiment import load_config

    return load_config(args.config, **_overrides(args))


def _folder_name(stem: str, cfg: Any, args: argparse.Namespace, seed: bool) -> str:
    """A default folder: ``<stem>-<preset>[-seed<n>][-steps<n>][-<sets>]``, with the
    steps only when they are not the experiment file's own."""
    from .experiment import load_config

    parts = [stem, cfg.preset]
    if seed:
        parts.append(f"seed{cfg.seed}")
    if args.steps is not None and args.steps != load_config(args.config).steps:
        parts.append(f"steps{cfg.steps}")
    if args.sets:
        parts.append(",".join(s.replace(" ", "") for s in args.sets))
    return "-".join(parts).replace("/", "_").replace("\\", "_")


def _cmd_run(args: argparse.Namespace) -> int:
    from .runs import run

    r = run(_resolved(args), allow_python=args.allow_python)
    # A file that does not name its experiment is named by its file name.
    name = r.config.name if r.config.name != "experiment" else Path(args.config).stem
    out = Path(args.out or Path("runs") / _folder_name(name, r.config, args, True))
    s = r.summary()
    print(
        f"{r.config.name}: {len(r.metrics)} steps in {r.wall_time * 1e3:.0f} ms; "
        f"mean reward {s['mean_reward']:+.3f}, last 200 steps {s['final_reward']:+.3f}, "
        f"hit rate last 200 {s['final_hit_rate']:.1%}"
    )
    print(behaviour_line(s))

    def figures(folder: Path) -> None:
        try:
            _draw(r, folder, gif=args.gif)
        except Exception as e:  # a figure that fails must not cost the run
            print(f"rrl: figures not drawn ({type(e).__name__}: {e})", file=sys.stderr)

    r.save(out, overwrite=args.overwrite, extra=None if args.no_plots else figures)
    print(f"wrote {out}")
    return 0


def behaviour_line(s: dict[str, float]) -> str:
    """What the car did at the end of a run, from its summary (``Run.summary``)."""
    cover = f"{100 * s['coverage']:.0f}% of the floor, " if "coverage" in s else ""
    wedged = "wedged" if s["wedged"] else "not wedged"
    return (
        f"last 500 steps: {cover}{s['distance']:.0f} m travelled; rocking in place "
        f"{100 * s['rocking']:.0f}% of the last 200; longest run of hits "
        f"{s['hit_streak']:.0f} ({wedged})"
    )


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .sweep import parse_grid, sweep

    cfg = _resolved(args)
    grid = parse_grid(args.grid) if args.grid else None
    if args.out is None:
        out = Path("runs") / _folder_name(f"sweep-{Path(args.config).stem}", cfg, args, False)
    else:
        out = Path(args.out)
    frame = sweep(
        cfg,
        seeds=args.seeds,
        grid=grid,
        out=out,
        workers=args.workers,
        backend=args.backend,
        ray_address=args.ray_address,
        progress=not args.quiet,
        allow_python=args.allow_python,
    )
    cols = ["mean_reward", "final_reward", "final_hit_rate", "coverage", "rocking", "wedged"]
    table = frame.groupby("variant")[[c for c in cols if c in frame]].mean()
    print(table.to_string(float_format=lambda v: f"{v:+.3f}"))
    print("(coverage: share of the floor visited in the last 500 steps; rocking: share of")
    print(" the last 200 undoing the previous move; wedged: share of runs ending in 50 hits)")
    print(f"wrote {out} ({len(frame)} runs; summary.csv)")
    return 0


def _draw(r: Any, folder: Path, gif: bool = False) -> list[Path]:
    """The figures of run ``r`` into ``folder/figures``."""
    from . import plots

    arena = r.world().arena
    written = plots.save_all(
        r.metrics,
        r.network.state(),
        arena,
        arena.bounds,
        folder / "figures",
        g_history=r.g,
        gif=gif,
    )
    return list(written.values())


def _plot_run(path: Path, gif: bool = False) -> list[Path]:
    from .runs import load

    return _draw(load(path), path, gif=gif)


def _cmd_plot(args: argparse.Namespace) -> int:
    from . import plots
    from .sweep import load_metrics

    path = Path(args.path)

    def skip(folder: Path, e: InvalidRun) -> None:
        print(f"rrl: skipped {folder}: {e}", file=sys.stderr)

    if (path / "config.json").exists() or (path / "manifest.json").exists():
        written = _plot_run(path, gif=args.gif)
    else:
        metrics = load_metrics(path, on_damaged=skip)
        out = Path(args.out or path / "figures")
        out.mkdir(parents=True, exist_ok=True)
        fig_path = out / "reinforcement.png"
        plots.reinforcement_curves(metrics, path=fig_path, title=path.name)
        written = [fig_path]
    for w in written:
        print(f"wrote {w}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    if args.full:
        from .study.results import write_results

        doc = write_results(
            Path(args.doc),
            Path(args.runs),
            seeds=args.seeds or 20,
            steps=args.steps,
            workers=args.workers,
        )
        print(f"wrote {doc}")
        return 0
    from .study.reproduce import reproduce

    report = reproduce(
        Path(args.out), seeds=args.seeds or 10, steps=args.steps, preset=args.preset or "paper"
    )
    print(f"wrote {report}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    if args.synthetic:
        from . import demo

        demo.main(steps=args.steps, seed=args.seed, block=args.block)
        return 0
    from .demo import sim_demo

    out = args.out
    if out is None:
        out = (
            "runs/demo"
            if (args.steps, args.seed) == (2000, 0)
            else (f"runs/demo-seed{args.seed}-steps{args.steps}")
        )
    sim_demo(
        steps=args.steps,
        seed=args.seed,
        block=args.block,
        out=Path(out),
        overwrite=args.overwrite,
    )
    return 0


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
    _add_config(r)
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
    r.set_defaults(func=_cmd_run)

    s = sub.add_parser("sweep", help="run an experiment over seeds and a parameter grid")
    _add_config(s)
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
    s.set_defaults(func=_cmd_sweep)

    pl = sub.add_parser("plot", help="draw the figures of a run or a sweep folder")
    pl.add_argument("path", help="a run directory or a sweep folder")
    pl.add_argument("--out", help="where to write (default <path>/figures)")
    pl.add_argument("--gif", action="store_true", help="also an animated GIF (runs only)")
    pl.set_defaults(func=_cmd_plot)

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
    rp.set_defaults(func=_cmd_reproduce)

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
    d.set_defaults(func=_cmd_demo)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``rrl`` command."""
    args = parser().parse_args(argv)
    for name in ("steps", "block", "seeds"):
        value = getattr(args, name, None)
        if value is not None and value <= 0:
            print(f"rrl: --{name} must be positive", file=sys.stderr)
            return 2
    try:
        code: int = args.func(args)
    except SweepInterrupted as e:
        again = shlex.join(["rrl", *(sys.argv[1:] if argv is None else argv)])
        print(
            f"rrl: interrupted: {e.done} of {e.total} runs done; resume: {again}", file=sys.stderr
        )
        return 130
    except KeyboardInterrupt:
        print("rrl: interrupted", file=sys.stderr)
        return 130
    except (RrlError, OSError) as e:
        print(f"rrl: {e}", file=sys.stderr)
        return 1
    return code


if __name__ == "__main__":
    raise SystemExit(main())

"""The ``rrl`` commands, one function per sub-command: each takes the parsed arguments,
does its job, prints what it wrote, and returns the exit code.

Heavy modules are imported inside the command that needs them, so that ``rrl --help``
stays fast; the reproduction study (:mod:`rrl.study`) is imported only by
:func:`cmd_reproduce`, when it runs: the library itself never imports it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..errors import InvalidRun


def _overrides(args: argparse.Namespace) -> dict[str, Any]:
    from ..experiment import parse_sets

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
    from ..experiment import load_config

    return load_config(args.config, **_overrides(args))


def _folder_name(stem: str, cfg: Any, args: argparse.Namespace, seed: bool) -> str:
    """A default folder: ``<stem>-<preset>[-seed<n>][-steps<n>][-<sets>]``, with the
    steps only when they are not the experiment file's own."""
    from ..experiment import load_config

    parts = [stem, cfg.preset]
    if seed:
        parts.append(f"seed{cfg.seed}")
    if args.steps is not None and args.steps != load_config(args.config).steps:
        parts.append(f"steps{cfg.steps}")
    if args.sets:
        parts.append(",".join(s.replace(" ", "") for s in args.sets))
    return "-".join(parts).replace("/", "_").replace("\\", "_")


def cmd_run(args: argparse.Namespace) -> int:
    from ..runs import run

    if args.watch_speed is not None and not args.watch_speed > 0:
        print("rrl: --watch-speed must be positive (steps per second)", file=sys.stderr)
        return 2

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
    if args.watch:
        _watch(r, args.watch_speed)
    return 0


def _watch(r: Any, speed: float | None) -> None:
    """``rrl run --watch``: play the finished run in the live view (it is saved first,
    so that closing the window or Ctrl-C costs nothing)."""
    from .. import live

    display = live.display.auto_display(f"rrl: {r.config.name}")
    if display is None:
        print(
            f"rrl: --watch: no window can open here ({live.display_problem()}); "
            "the run is saved, nothing is shown",
            file=sys.stderr,
        )
        return
    pace = f"{speed:g} steps/s" if speed else "as fast as it draws"
    print(f"watching {len(r.metrics)} steps ({pace}); close the window to finish")
    try:
        live.watch(r, speed=speed, display=display)
    finally:
        display.close()


def cmd_export(args: argparse.Namespace) -> int:
    from ..formats import export_run

    path = export_run(args.run, args.out)
    print(f"wrote {path}")
    return 0


def cmd_import(args: argparse.Namespace) -> int:
    from ..formats import import_bag

    drive = import_bag(args.bag, args.map, args.out)
    skipped = drive.attrs.get("skipped", {})
    counts = ", ".join(f"{a} {n}" for a, n in drive.attrs.get("actions", {}).items())
    print(
        f"{len(drive)} steps ({counts}); left out: {skipped.get('stops', 0)} stop commands, "
        f"{skipped.get('before_sensors', 0)} before every sensor had spoken"
    )
    print(f"wrote {args.out}")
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


def cmd_sweep(args: argparse.Namespace) -> int:
    from ..sweep import parse_grid, sweep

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
    from .. import plots

    arena = r.world().arena
    written = plots.save_all(
        r.metrics,
        r.network.state(),
        arena,
        arena.bounds,
        folder / "figures",
        g_history=r.g,
        gif=gif,
        title=plots.run_title(r.config),
    )
    return list(written.values())


def _plot_run(path: Path, gif: bool = False) -> list[Path]:
    from ..runs import load

    return _draw(load(path), path, gif=gif)


def _sweep_title(path: Path) -> str:
    """``sweep <folder>: <experiment>, preset <name>`` from the first run's config."""
    import json

    for config in sorted(path.glob("*/*/config.json")):
        try:
            data = json.loads(config.read_text(encoding="utf-8"))
            return f"sweep {path.name}: {data['name']}, preset {data['preset']}"
        except (OSError, ValueError, KeyError):
            continue
    return f"sweep {path.name}"


def cmd_plot(args: argparse.Namespace) -> int:
    from .. import plots
    from ..sweep import load_metrics

    path = Path(args.path)

    def skip(folder: Path, e: InvalidRun) -> None:
        print(f"rrl: skipped {folder}: {e}", file=sys.stderr)

    if (path / "config.json").exists() or (path / "manifest.json").exists():
        written = _plot_run(path, gif=args.gif)
    else:
        metrics = load_metrics(path, on_damaged=skip)
        out = Path(args.out or path / "figures")
        out.mkdir(parents=True, exist_ok=True)
        title = _sweep_title(path)
        written = [out / "reinforcement.png", out / "actions.png"]
        plots.reinforcement_curves(metrics, path=written[0], title=title)
        plots.action_frequencies(metrics, window=100, path=written[1], title=title)
    for w in written:
        print(f"wrote {w}")
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    bar = False if args.no_progress else None  # None: a bar only on a terminal
    if args.full:
        from ..study.results import write_results

        doc = write_results(
            None if args.doc is None else Path(args.doc),
            Path(args.runs),
            seeds=args.seeds or 20,
            steps=args.steps,
            workers=args.workers,
            bar=bar,
        )
        print(f"wrote {doc}")
        return 0
    from ..study.reproduce import reproduce

    report = reproduce(
        Path(args.out),
        seeds=args.seeds or 10,
        steps=args.steps,
        preset=args.preset or "paper",
        bar=bar,
    )
    print(f"wrote {report}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    if args.synthetic:
        from .. import demo

        demo.main(steps=args.steps, seed=args.seed, block=args.block)
        return 0
    from ..demo import sim_demo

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


def cmd_drive(args: argparse.Namespace) -> int:
    """``rrl drive``: drive the car from the keyboard and record it (:mod:`rrl.drive`)."""
    from ..drive import drive

    keys = None if args.keys is None else list(args.keys)
    d = drive(args.out, keys=keys, arena=args.arena, seed=args.seed)
    print(f"{len(d.rows)} steps driven; wrote {args.out} (replay: --set demonstration.source=...)")
    return 0

"""Sweeps: one experiment over seeds and a parameter grid, on every core.

``rrl sweep CONFIG --seeds 20 --grid network.alpha=0.05,0.1,0.2`` runs each
(grid point, seed) as its own run directory under the sweep folder:
``<out>/<variant>/seed-<n>/``. A run that finished has a ``summary.json``; an
interrupted sweep started again skips those and does only the rest. The local backend
is a process pool with one worker per core; ``backend="ray"`` sends the same tasks to
Ray (a cluster with ``ray_address``, or a local Ray).
"""

from __future__ import annotations

import itertools
import json
import multiprocessing
import os
import sys
import time
from collections.abc import Iterable, Iterator, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from .errors import InvalidConfig, MissingDependency
from .experiment import ExperimentConfig, apply_overrides, load_config, parse_value
from .runs import run

__all__ = ["Task", "expand_grid", "parse_grid", "run_tasks", "sweep", "tasks"]


def parse_grid(items: Sequence[str]) -> dict[str, list[Any]]:
    """``["network.alpha=0.05,0.1"]`` → ``{"network.alpha": [0.05, 0.1]}``."""
    grid: dict[str, list[Any]] = {}
    for item in items:
        key, eq, values = item.partition("=")
        if not eq or not values:
            raise InvalidConfig(f"grid `{item}` is not of the form section.field=v1,v2,...")
        grid[key.strip()] = [parse_value(v.strip()) for v in values.split(",")]
    return grid


def expand_grid(grid: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """Every combination of the grid's values (one empty point for an empty grid)."""
    keys = list(grid)
    return [dict(zip(keys, values, strict=True)) for values in itertools.product(*grid.values())]


def variant_name(point: Mapping[str, Any]) -> str:
    """A folder name for a grid point: ``network.alpha=0.1,teacher.policy=policy2``."""
    if not point:
        return "base"
    return ",".join(f"{k}={v}" for k, v in point.items()).replace("/", "_")


@dataclass(frozen=True)
class Task:
    """One run of a sweep."""

    config: dict[str, Any]
    seed: int
    variant: str
    out: str


def tasks(
    config: ExperimentConfig,
    seeds: Iterable[int],
    grid: Mapping[str, Sequence[Any]],
    out: Path,
) -> list[Task]:
    """The sweep's runs, each with its resolved config (validated here, before any run)."""
    base = config.to_dict()
    out_tasks = []
    seeds = list(seeds)
    for point in expand_grid(grid):
        resolved = load_config(apply_overrides(base, point)).to_dict()
        name = variant_name(point)
        for seed in seeds:
            out_tasks.append(Task(resolved, seed, name, str(out / name / f"seed-{seed}")))
    return out_tasks


def _execute(task: Task) -> dict[str, Any]:
    r = run(task.config, seed=task.seed)
    r.save(task.out)
    return _summary_row(task)


def _summary_row(task: Task) -> dict[str, Any]:
    summary = json.loads((Path(task.out) / "summary.json").read_text())
    return {"variant": task.variant, "seed": task.seed, **summary, "path": task.out}


def _done(task: Task) -> bool:
    """Finished, and with this task's configuration (a folder left by a sweep of other
    settings is run again, not mistaken for this one)."""
    out = Path(task.out)
    if not (out / "summary.json").exists() or not (out / "config.json").exists():
        return False
    try:
        saved = json.loads((out / "config.json").read_text())
    except (OSError, ValueError):
        return False
    return bool(saved == load_config(task.config, seed=task.seed).to_dict())


def _process_pool(todo: list[Task], workers: int) -> Iterator[dict[str, Any]]:
    # fork on Linux: fast, and works from a notebook or `python -` (spawn re-imports
    # the caller's main module, which those do not have); spawn elsewhere.
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    ctx = multiprocessing.get_context(method)
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        chunk = max(1, min(16, len(todo) // (workers * 4)))
        yield from pool.map(_execute, todo, chunksize=chunk)


def _ray(todo: list[Task], address: str | None) -> Iterator[dict[str, Any]]:
    try:
        import ray
    except ImportError:
        raise MissingDependency("backend `ray` needs Ray: pip install 'ray[default]'") from None
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    remote = ray.remote(_execute)
    pending = [remote.remote(t) for t in todo]
    while pending:
        done, pending = ray.wait(pending, num_returns=1)
        yield from ray.get(done)


def sweep(
    config: str | Path | Mapping[str, Any] | ExperimentConfig | None,
    *,
    seeds: int | Sequence[int] = 20,
    grid: Mapping[str, Sequence[Any]] | None = None,
    out: str | Path = "runs/sweep",
    workers: int | None = None,
    backend: str = "process",
    ray_address: str | None = None,
    progress: bool = True,
    **overrides: Any,
) -> pd.DataFrame:
    """Run a sweep and return one summary row per run (variant, seed, rewards, hit
    rates, path). ``seeds``: how many (0..n-1) or which. ``grid``: the config's
    ``[grid]`` table when not given. Finished runs are not run again."""
    cfg = load_config(config, **overrides)
    seed_list = list(range(seeds)) if isinstance(seeds, int) else list(seeds)
    out_path = Path(out)
    all_tasks = tasks(cfg, seed_list, cfg.grid if grid is None else grid, out_path)
    frame = run_tasks(
        all_tasks, workers=workers, backend=backend, ray_address=ray_address, progress=progress
    )
    out_path.mkdir(parents=True, exist_ok=True)
    frame.to_csv(out_path / "summary.csv", index=False)
    return frame


def run_tasks(
    all_tasks: Sequence[Task],
    *,
    workers: int | None = None,
    backend: str = "process",
    ray_address: str | None = None,
    progress: bool = True,
) -> pd.DataFrame:
    """Run the tasks that are not finished yet (of any configs: a study mixes several),
    and return one summary row per task, sorted by variant and seed."""
    if backend not in ("process", "ray"):
        raise InvalidConfig(f"unknown backend `{backend}`; expected `process` or `ray`")
    done = [_done(t) for t in all_tasks]  # reads each run's config once
    todo = [t for t, d in zip(all_tasks, done, strict=True) if not d]
    rows = [_summary_row(t) for t, d in zip(all_tasks, done, strict=True) if d]
    n_workers = max(1, workers or os.cpu_count() or 1)
    if backend == "ray":
        results = _ray(todo, ray_address)
    elif n_workers == 1 or len(todo) <= 1:
        results = (_execute(t) for t in todo)
    else:
        results = _process_pool(todo, n_workers)
    steps = max((int(t.config["steps"]) for t in todo), default=0)
    rows.extend(_progress(results, len(todo), steps, progress))
    if not rows:
        raise InvalidConfig("the sweep has no runs (no seeds?)")
    return pd.DataFrame(rows).sort_values(["variant", "seed"]).reset_index(drop=True)


def _progress(
    results: Iterable[dict[str, Any]], total: int, steps: int, show: bool
) -> Iterator[dict[str, Any]]:
    if not show or total == 0:
        yield from results
        return
    from tqdm import tqdm

    t0 = time.perf_counter()
    with tqdm(total=total, unit="run", desc="sweep", dynamic_ncols=True) as bar:
        for i, row in enumerate(results, 1):
            bar.update(1)
            rate = i * steps / max(time.perf_counter() - t0, 1e-9)
            bar.set_postfix_str(f"{rate:,.0f} steps/s")
            yield row


def load_metrics(out: str | Path) -> pd.DataFrame:
    """Every run's metrics of a sweep folder, with ``variant`` and ``seed`` columns."""
    frames = []
    for summary in sorted(Path(out).glob("*/seed-*/summary.json")):
        d = summary.parent
        m = pd.read_parquet(d / "metrics.parquet")
        m["variant"] = d.parent.name
        m["seed"] = int(d.name.removeprefix("seed-"))
        frames.append(m)
    if not frames:
        raise InvalidConfig(f"{out} holds no finished runs")
    return pd.concat(frames, ignore_index=True)

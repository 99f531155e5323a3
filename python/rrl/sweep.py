"""Sweeps: one experiment over seeds and a parameter grid, on every core.

``rrl sweep CONFIG --seeds 20 --grid network.alpha=0.05,0.1,0.2`` runs each
(grid point, seed) as its own run directory under the sweep folder:
``<out>/<variant>/seed-<n>/``. A run is finished when its folder checks out against its
manifest and holds this task's config (:mod:`rrl.run_folder`); a sweep started again
skips those and runs the rest: folders that are half-written, damaged, or hold a run
of other settings are run again (and replaced whole). The local backend is a process
pool with one worker per core; ``backend="ray"`` sends the same tasks to Ray (a cluster
with ``ray_address``, or a local Ray). Ctrl-C stops the workers at once, keeps every
finished run, and raises :class:`rrl.SweepInterrupted` with the count.
"""

from __future__ import annotations

import itertools
import multiprocessing
import os
import secrets
import signal
import sys
import time
from collections.abc import Callable, Generator, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from . import run_folder
from .errors import InvalidConfig, InvalidRun, MissingDependency, SweepInterrupted
from .experiment import ExperimentConfig, apply_overrides, load_config, parse_value
from .runs import read_metrics, run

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
    allow_python: bool = False
    """Whether the config's ``teacher.python`` may be imported (see :func:`rrl.run`)."""


def tasks(
    config: ExperimentConfig,
    seeds: Iterable[int],
    grid: Mapping[str, Sequence[Any]],
    out: Path,
    allow_python: bool = False,
) -> list[Task]:
    """The sweep's runs, each with its resolved config (validated here, before any run)."""
    base = config.to_dict()
    out_tasks = []
    seeds = list(seeds)
    for point in expand_grid(grid):
        resolved = load_config(apply_overrides(base, point)).to_dict()
        name = variant_name(point)
        for seed in seeds:
            path = str(out / name / f"seed-{seed}")
            out_tasks.append(Task(resolved, seed, name, path, allow_python))
    return out_tasks


def _execute(task: Task) -> dict[str, Any]:
    r = run(task.config, seed=task.seed, allow_python=task.allow_python)
    # The task's folder is the sweep's: whatever run it held (damaged, or of other
    # settings) is replaced whole; files that are not a run's are still refused.
    r.save(task.out, overwrite=True)
    return _summary_row(task, r.summary())  # from memory: another writer may follow


def _summary_row(task: Task, summary: Mapping[str, Any]) -> dict[str, Any]:
    return {"variant": task.variant, "seed": task.seed, **summary, "path": task.out}


def _resolved_hash(task: Task) -> str:
    return run_folder.config_hash(load_config(task.config, seed=task.seed).to_dict())


def _done(task: Task) -> dict[str, Any] | None:
    """The summary of the task's finished run: its folder checks out against its
    manifest and holds this task's config. ``None`` (run it) otherwise: a half-written
    or damaged folder, or one left by a sweep of other settings."""
    try:
        v = run_folder.verify(task.out)
    except InvalidRun:
        return None
    if run_folder.config_hash(v.config) != _resolved_hash(task):
        return None
    return v.summary


def _ignore_sigint() -> None:
    # Workers leave Ctrl-C to the parent, which stops them (no traceback from each).
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _process_pool(todo: list[Task], workers: int) -> Generator[dict[str, Any], None, None]:
    """The tasks' rows as each run finishes, in any order."""
    # fork on Linux: fast, and works from a notebook or `python -` (spawn re-imports
    # the caller's main module, which those do not have); spawn elsewhere.
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    ctx = multiprocessing.get_context(method)
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_ignore_sigint)
    try:
        pending: set[Future[dict[str, Any]]] = {pool.submit(_execute, t) for t in todo}
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                yield f.result()
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Stop a pool now: queued tasks are dropped and running workers killed (a run
    killed mid-save leaves only a temporary folder, which the next save removes)."""
    # The workers, before shutdown() forgets them (it would let each finish its task).
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for p in processes:
        p.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        p.join(timeout=5)


def _ray(todo: list[Task], address: str | None) -> Generator[dict[str, Any], None, None]:
    try:
        import ray
    except ImportError:
        raise MissingDependency("backend `ray` needs Ray: pip install 'ray[default]'") from None
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False)
    remote = ray.remote(_execute)
    pending = [remote.remote(t) for t in todo]
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield from ray.get(done)
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        raise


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
    allow_python: bool = False,
    **overrides: Any,
) -> pd.DataFrame:
    """Run a sweep and return one summary row per run (variant, seed, rewards, hit
    rates, path), also written to ``<out>/summary.csv``. ``seeds``: how many (0..n-1)
    or which. ``grid``: the config's ``[grid]`` table when not given. Finished runs of
    these settings are not run again; folders of other settings are run again.
    ``allow_python``: see :func:`rrl.run`. Ctrl-C raises :class:`rrl.SweepInterrupted`
    after stopping the workers; the finished runs stay."""
    cfg = load_config(config, **overrides)
    if cfg.teacher.python is not None and not allow_python:
        raise InvalidConfig(
            f"teacher.python = {cfg.teacher.python!r} imports and runs Python code; "
            "pass allow_python=True (--allow-python) if you trust this config"
        )
    seed_list = list(range(seeds)) if isinstance(seeds, int) else list(seeds)
    out_path = Path(out)
    grid = cfg.grid if grid is None else grid
    all_tasks = tasks(cfg, seed_list, grid, out_path, allow_python)
    frame = run_tasks(
        all_tasks,
        workers=workers,
        backend=backend,
        ray_address=ray_address,
        progress=progress,
        out=str(out_path),
    )
    _write_csv(frame, out_path / "summary.csv")
    return frame


def _write_csv(frame: pd.DataFrame, path: Path) -> None:
    """Atomically, under a name no other writer uses (sweeps may share a folder)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{secrets.token_hex(4)}")
    try:
        frame.to_csv(tmp, index=False)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def run_tasks(
    all_tasks: Sequence[Task],
    *,
    workers: int | None = None,
    backend: str = "process",
    ray_address: str | None = None,
    progress: bool = True,
    out: str | None = None,
) -> pd.DataFrame:
    """Run the tasks that are not finished yet (of any configs: a study mixes several),
    and return one summary row per task, sorted by variant and seed. On Ctrl-C the
    workers are stopped and :class:`rrl.SweepInterrupted` says how many of the tasks
    are done (``out`` names the folder in its message)."""
    if backend not in ("process", "ray"):
        raise InvalidConfig(f"unknown backend `{backend}`; expected `process` or `ray`")
    if not all_tasks:
        raise InvalidConfig("the sweep has no runs (no seeds?)")
    done = [_done(t) for t in all_tasks]  # each folder verified once
    todo = [t for t, d in zip(all_tasks, done, strict=True) if d is None]
    rows = [_summary_row(t, d) for t, d in zip(all_tasks, done, strict=True) if d is not None]
    _announce_reruns(todo)
    n_workers = max(1, workers or os.cpu_count() or 1)
    steps = max((int(t.config["steps"]) for t in todo), default=0)
    where = out or os.path.commonpath([t.out for t in all_tasks])
    results: Generator[dict[str, Any], None, None]  # nothing runs before the loop
    if backend == "ray":
        results = _ray(todo, ray_address)
    elif n_workers == 1 or len(todo) <= 1:
        results = (_execute(t) for t in todo)
    else:
        results = _process_pool(todo, n_workers)
    try:
        for row in _progress(results, len(todo), steps, progress):
            rows.append(row)
    except KeyboardInterrupt:
        results.close()  # stops the pool's workers now, not when it is collected
        # Counted on disk: a run may have finished after the last one reported.
        finished = sum(_done(t) is not None for t in all_tasks)
        raise SweepInterrupted(finished, len(all_tasks), where) from None
    return pd.DataFrame(rows).sort_values(["variant", "seed"]).reset_index(drop=True)


def _announce_reruns(todo: Sequence[Task]) -> None:
    """Say which folders are run again although they hold a run (of other settings,
    or damaged): the sweep replaces them, and that should not pass unseen."""
    replaced = [t.out for t in todo if run_folder.holds_run(t.out) is not None]
    if replaced:
        print(
            f"rrl sweep: {len(replaced)} run folder(s) hold runs of other settings or are "
            f"damaged and are run again (e.g. {replaced[0]})",
            file=sys.stderr,
        )


def _progress(
    results: Iterable[dict[str, Any]], total: int, steps: int, show: bool
) -> Iterator[dict[str, Any]]:
    """The rows, counted on a progress bar as they come (as each run finishes)."""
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


def run_dirs(out: str | Path) -> list[Path]:
    """The run folders of a sweep folder, ``<variant>/seed-<n>``, sorted."""
    found = Path(out).glob("*/seed-*")
    return sorted(d for d in found if d.is_dir() and d.name.removeprefix("seed-").isdigit())


def load_metrics(
    out: str | Path, *, on_damaged: Callable[[Path, InvalidRun], None] | None = None
) -> pd.DataFrame:
    """Every run's metrics of a sweep folder, with ``variant`` and ``seed`` columns.
    Each run is checked (:func:`rrl.runs.read_metrics`); a folder that is not a whole
    run raises :class:`rrl.InvalidRun`, or is left out and passed to ``on_damaged``."""
    frames = []
    for d in run_dirs(out):
        try:
            m = read_metrics(d)
        except InvalidRun as e:
            if on_damaged is None:
                raise
            on_damaged(d, e)
            continue
        m["variant"] = d.parent.name
        m["seed"] = int(d.name.removeprefix("seed-"))
        frames.append(m)
    if not frames:
        raise InvalidConfig(f"{out} holds no finished runs")
    return pd.concat(frames, ignore_index=True)

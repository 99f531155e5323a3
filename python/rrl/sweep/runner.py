"""Running a sweep: one experiment over seeds and a parameter grid, on every core.

``rrl sweep CONFIG --seeds 20 --grid network.alpha=0.05,0.1,0.2`` runs each
(grid point, seed) as its own run directory under the sweep folder:
``<out>/<variant>/seed-<n>/``. A run is finished when its folder checks out against its
manifest and holds this task's config (:mod:`rrl.run_folder`); a sweep started again
skips those and runs the rest: folders that are half-written, damaged, or hold a run
of other settings are run again (and replaced whole). The local backend is a process
pool with one worker per core (:mod:`rrl.sweep.pool`); ``backend="ray"`` sends the same
tasks to Ray (a cluster with ``ray_address``, or a local Ray). Ctrl-C stops the
workers at once, keeps every finished run, and raises :class:`rrl.SweepInterrupted`
with the count.
"""

from __future__ import annotations

import os
import secrets
import shutil
import sys
import time
from collections.abc import Callable, Generator, Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from .. import run_folder
from ..errors import InvalidConfig, InvalidRun, SweepInterrupted
from ..experiment import ExperimentConfig, load_config
from ..runs import run
from .grid import Task, tasks
from .pool import process_map, ray_map

__all__ = ["run_tasks", "sweep"]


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
    on_done: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """Run the tasks that are not finished yet (of any configs: a study mixes several),
    and return one summary row per task, sorted by variant and seed. On Ctrl-C the
    workers are stopped and :class:`rrl.SweepInterrupted` says how many of the tasks
    are done (``out`` names the folder in its message). ``on_done(n)`` is told of
    finished tasks as they come: first those finished before (possibly 0), then one by
    one (a study's progress bar over several calls counts with it)."""
    if backend not in ("process", "ray"):
        raise InvalidConfig(f"unknown backend `{backend}`; expected `process` or `ray`")
    if not all_tasks:
        raise InvalidConfig("the sweep has no runs (no seeds?)")
    done = [_done(t) for t in all_tasks]  # each folder verified once
    todo = [t for t, d in zip(all_tasks, done, strict=True) if d is None]
    rows = [_summary_row(t, d) for t, d in zip(all_tasks, done, strict=True) if d is not None]
    _announce_reruns(todo)
    if on_done is not None:
        on_done(len(rows))
    n_workers = max(1, workers or os.cpu_count() or 1)
    steps = max((int(t.config["steps"]) for t in todo), default=0)
    where = out or os.path.commonpath([t.out for t in all_tasks])
    results: Generator[dict[str, Any], None, None]  # nothing runs before the loop
    if backend == "ray":
        results = ray_map(_execute, todo, ray_address)
    else:
        results = process_map(_execute, todo, n_workers)
    try:
        for row in _progress(results, len(todo), steps, progress):
            rows.append(row)
            if on_done is not None:
                on_done(1)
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
    # The size from shutil, which falls back to 80 x 24 where the terminal reports none
    # (a pty of size 0 x 0, where tqdm's own reading hides the bar).
    size = shutil.get_terminal_size()
    with tqdm(total=total, unit="run", desc="sweep", ncols=size.columns, nrows=size.lines) as bar:
        for i, row in enumerate(results, 1):
            bar.update(1)
            rate = i * steps / max(time.perf_counter() - t0, 1e-9)
            bar.set_postfix_str(f"{rate:,.0f} steps/s")
            yield row

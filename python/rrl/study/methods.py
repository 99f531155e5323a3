"""The other controllers of the study's comparison, run on the same world and teacher.

Each method is a function ``f(arena, teacher, steps, seed) -> metrics`` that learns
online for ``steps`` control steps and returns per-step metrics with the columns of
an ``rrl.run`` it can log (``step, reward, action, hit, bumper_front, bumper_rear, x,
y, heading``); ``rrl.analysis.measures`` reads them like rrl's own runs. A run is
cached as ``<out>/<method>/<experiment>/seed-<n>.parquet`` (with its wall time in the
parquet metadata; written whole or not at all), so an interrupted study resumes. The
deep baselines need ``pip install 'rrl[sb3]'`` (torch); without it they are reported
as unavailable.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .. import _rrl, analysis, arenas
from ..errors import SweepInterrupted
from ..sweep import process_map

TEACHERS = {"collision": "policy3b", "exploration": "exploration"}
"""The teacher of each of the paper's experiments (both in ``room``)."""


@dataclass(frozen=True)
class Method:
    """A controller to compare with rrl."""

    name: str
    module: str
    function: str
    kind: str
    """``baseline`` (what a user would pick instead), ``ablation`` (rrl's rule changed) or
    ``reference`` (no learning)."""
    needs: str | None = None
    """A module that must be importable (the deep baselines need stable_baselines3)."""

    def available(self) -> bool:
        """Whether this method can run here."""
        return self.needs is None or importlib.util.find_spec(self.needs) is not None

    def resolve(self) -> Callable[..., pd.DataFrame]:
        """The function that runs it."""
        fn: Callable[..., pd.DataFrame] = getattr(
            importlib.import_module(self.module), self.function
        )
        return fn


METHODS = (
    Method("random policy", "rrl.baselines", "random_policy", "reference"),
    Method("localist code (rrl's rule)", "rrl.baselines", "localist", "ablation"),
    Method("distributed (backprop actor-critic)", "rrl.baselines", "backprop", "ablation"),
    Method("Q-learning (tabular)", "rrl.baselines", "q_learning", "baseline"),
    Method("SARSA(lambda) (tile coding)", "rrl.baselines", "sarsa_lambda", "baseline"),
    Method("DQN (SB3)", "rrl.baselines.sb3", "dqn", "baseline", needs="stable_baselines3"),
    Method("PPO (SB3)", "rrl.baselines.sb3", "ppo", "baseline", needs="stable_baselines3"),
)


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() else "-" for c in name).strip("-").lower()


@dataclass(frozen=True)
class MethodRun:
    method: Method
    experiment: str
    seed: int
    steps: int
    path: str
    arena: str = "room"
    """``room``, or a family of ``rrl.arenas`` whose arena ``seed`` the run drives in."""


def arena_of(name: str, seed: int) -> str | _rrl.Arena:
    """A shipped arena by name, or arena ``seed`` of family ``name``."""
    return _rrl.Arena.family(name, seed) if name in arenas.FAMILIES else name


def _execute(task: MethodRun) -> str:
    fn = task.method.resolve()
    arena = arena_of(task.arena, task.seed)
    t0 = time.perf_counter()
    metrics = fn(arena=arena, teacher=TEACHERS[task.experiment], steps=task.steps, seed=task.seed)
    wall = time.perf_counter() - t0
    table = pa.Table.from_pandas(metrics, preserve_index=False)
    meta = {**(table.schema.metadata or {}), b"rrl": json.dumps({"wall_time": wall}).encode()}
    path = Path(task.path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    pq.write_table(table.replace_schema_metadata(meta), tmp)
    tmp.replace(path)  # atomic: a cached file is always a finished run
    return task.path


def _finished(task: MethodRun) -> bool:
    p = Path(task.path)
    return p.exists() and pq.read_metadata(p).num_rows == task.steps


def planned_runs(
    methods: Sequence[Method],
    experiments: Sequence[str],
    seeds: Sequence[int],
    steps: int,
    out: Path,
    arena: str = "room",
) -> list[MethodRun]:
    """The runs :func:`run_methods` reports: every (method, experiment, seed) of the
    methods that can run here, or whose runs are all cached."""
    runs = []
    for m in methods:
        base = out / _slug(m.name) if arena == "room" else out / _slug(m.name) / arena
        mine = [
            MethodRun(m, e, s, steps, str(base / e / f"seed-{s}.parquet"), arena)
            for e in experiments
            for s in seeds
        ]
        if m.available() or all(_finished(r) for r in mine):
            runs += mine
    return runs


def run_methods(
    methods: Sequence[Method],
    experiments: Sequence[str],
    seeds: Sequence[int],
    steps: int,
    out: Path,
    workers: int = 2,
    arena: str = "room",
    on_done: Callable[[int], None] | None = None,
) -> list[MethodRun]:
    """Run every (method, experiment, seed) not cached yet, and return all the runs. A
    method that cannot run here (torch missing) is still reported when every one of
    its runs is in the cache, and left out otherwise. ``arena``: ``room``, or a family
    (each seed drives in that seed's arena of the family). The runs go to the sweep's
    pool (:func:`rrl.sweep.process_map`); on Ctrl-C its workers are stopped, the
    cached runs stay, and :class:`rrl.SweepInterrupted` counts them. ``on_done(n)``:
    as :func:`rrl.sweep.run_tasks`'s."""
    runs = planned_runs(methods, experiments, seeds, steps, out, arena)
    todo = [r for r in runs if not _finished(r)]
    if on_done is not None:
        on_done(len(runs) - len(todo))
    results = process_map(_execute, todo, workers)
    try:
        for _ in results:
            if on_done is not None:
                on_done(1)
    except KeyboardInterrupt:
        results.close()  # stops the pool's workers now
        finished = sum(_finished(r) for r in runs)
        raise SweepInterrupted(finished, len(runs), str(out)) from None
    return runs


def method_measures(runs: Sequence[MethodRun]) -> pd.DataFrame:
    """``analysis.measures`` of each run, with method, experiment, seed and µs/step."""
    rows: list[dict[str, Any]] = []
    for r in runs:
        table = pq.read_table(r.path)
        meta = json.loads((table.schema.metadata or {})[b"rrl"])
        metrics = table.to_pandas()
        row = {
            "method": r.method.name,
            "kind": r.method.kind,
            "experiment": r.experiment,
            "arena": r.arena,
            "seed": r.seed,
            "us_per_step": 1e6 * meta["wall_time"] / len(metrics),
        }
        place = _rrl.Arena.load(arena_of(r.arena, r.seed))
        rows.append({**row, **analysis.measures(metrics, place)})
    return pd.DataFrame(rows)

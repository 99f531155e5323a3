"""A sweep's runs: the parameter grid and the tasks it expands to.

``--grid network.alpha=0.05,0.1`` is parsed into values (:func:`parse_grid`), the grid
into its points (:func:`expand_grid`), and each (point, seed) into a :class:`Task`
with its config resolved and validated here, before any run starts, so that a wrong
grid value fails at once and not after hours of other runs.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InvalidConfig
from ..experiment import ExperimentConfig, apply_overrides, load_config, parse_value

__all__ = ["Task", "expand_grid", "parse_grid", "tasks", "variant_name"]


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

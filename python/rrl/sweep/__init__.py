"""Sweeps: one experiment over seeds and a parameter grid, on every core.

``rrl.sweep.sweep(config, seeds=20, grid={...})`` (also ``rrl.sweep``) runs each
(grid point, seed) as its own run folder and resumes where it stopped:

- :mod:`.grid`: the grid and the tasks it expands to;
- :mod:`.runner`: :func:`sweep` and :func:`run_tasks` (which the study uses too);
- :mod:`.pool`: the one process pool of rrl (and Ray), with its Ctrl-C behaviour;
- :mod:`.folders`: a sweep folder read back.
"""

from __future__ import annotations

from .folders import load_metrics, run_dirs
from .grid import Task, expand_grid, parse_grid, tasks, variant_name
from .pool import process_map, ray_map
from .runner import run_tasks, sweep

__all__ = [
    "Task",
    "expand_grid",
    "load_metrics",
    "parse_grid",
    "process_map",
    "ray_map",
    "run_dirs",
    "run_tasks",
    "sweep",
    "tasks",
    "variant_name",
]

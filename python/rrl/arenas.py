"""Seeded arena families, and the split of their seeds between tuning and reporting.

A family draws rooms from a distribution (rrl-sim's ``families`` module documents what
each draws, and ``crates/rrl-sim/README.md`` sums it up):

* ``furnished``: a 5-8 m x 3.5-6 m room with cabinets, a short interior wall, tables and
  chairs on thin legs (tall tops the car drives under) and low boxes;
* ``maze``: a floor cut by interior walls into rooms joined by doors of 1.3-2 m;
* ``hall``: an 8-12 m x 6-9 m hall with pillars in a grid, in rows or scattered;
* ``forest``: a floor with a forest of thin legs, most far enough apart for the car;
* ``polygon``: L-, T-, U-shaped, irregular or star-shaped rooms.

The same name and seed give the same arena, bit for bit, on every platform:

>>> import rrl
>>> a = rrl.arenas.family("maze", seed=3)
>>> a.name, a == rrl.arenas.family("maze", 3)
('maze-3', True)

A learner is tuned on draws whose seeds are in :data:`TUNE_SEEDS` and judged on
:data:`REPORT_SEEDS`, which nobody tuning it looks at: a number reported on
``REPORT_SEEDS`` then measures rooms the learner's settings were not chosen for.
"""

from __future__ import annotations

from . import _rrl

__all__ = ["FAMILIES", "REPORT_SEEDS", "TUNE_SEEDS", "family"]

FAMILIES: tuple[str, ...] = tuple(_rrl.Arena.families())
"""Names of the families: ``furnished``, ``maze``, ``hall``, ``forest``, ``polygon``."""

TUNE_SEEDS: range = range(0, 100)
"""Arena seeds anyone tuning the learner (its parameters, teacher or coding) may look at."""

REPORT_SEEDS: range = range(1000, 1100)
"""Arena seeds only reported on: results on these are never used to choose settings."""


def family(name: str, seed: int) -> _rrl.Arena:
    """Arena ``seed`` of family ``name`` (one of :data:`FAMILIES`), named ``{name}-{seed}``.

    Raises :class:`rrl.InvalidArena` for an unknown name (the message lists the known
    ones), and ``OverflowError`` for a seed outside ``0 .. 2**64 - 1``.
    """
    return _rrl.Arena.family(name, seed)

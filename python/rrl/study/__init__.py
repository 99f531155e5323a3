"""The reproduction study behind ``docs/RESULTS.md`` and ``rrl reproduce``, and its report.

Built on the library, never the other way: ``rrl.run``, ``rrl.sweep`` and the rest do
not import this package (a test checks it); the CLI's ``reproduce`` command loads it
when it is run.

- :mod:`.design`: the study's variants (the paper's experiments, ablations, the
  sensitivity sweep, the arenas), run on the sweep's pool; re-exported here;
- :mod:`.methods`: the other controllers (:mod:`rrl.baselines`) run on the same
  seeds and cached;
- :mod:`.beyond`, :mod:`.beyond_tables`: every family of arenas, and its section;
- :mod:`.claims`: the paper's results as rules over the measures, and Figure 5's probes;
- :mod:`.tables`, :mod:`.text`, :mod:`.results`: ``docs/RESULTS.md``'s tables, prose
  and document; :mod:`.reproduce`: ``rrl reproduce``'s quick report.
"""

from __future__ import annotations

from .design import (
    ABLATIONS,
    ARENAS,
    HELD_OUT,
    POLICIES,
    PRESET_NAMES,
    SENSITIVITY,
    TUNED_CAR,
    TUNED_LABEL,
    Variant,
    run_study,
    scaled_room,
    study_measures,
    study_tasks,
    variants,
)

__all__ = [
    "ABLATIONS",
    "ARENAS",
    "HELD_OUT",
    "POLICIES",
    "PRESET_NAMES",
    "SENSITIVITY",
    "TUNED_CAR",
    "TUNED_LABEL",
    "Variant",
    "run_study",
    "scaled_room",
    "study_measures",
    "study_tasks",
    "variants",
]

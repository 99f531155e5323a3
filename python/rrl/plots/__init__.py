"""Figures of the paper's experiments (Figures 5-8) drawn from a run's logged metrics.

Every function takes data and returns what it drew: a :class:`matplotlib.figure.Figure`
(saved as a PNG at 100 dpi when ``path`` is given), a :class:`pandas.DataFrame` for the
feature table, or the written file for the animation. Nothing here touches a display:
figures are built with matplotlib's object-oriented API on the Agg canvas, never pyplot.

The data, as the experiment scripts log it:

* ``metrics``: one row per control step with columns ``step``, ``reward`` (the teacher's
  R), ``r_internal`` (R'), ``prediction``, ``action`` (0-5), ``hit``, ``bumper_front``,
  ``bumper_rear``, ``x``, ``y`` (m), ``heading`` (rad, from +x, anticlockwise), the five
  ``sonar_*`` ranges (m), ``stage``, ``episode`` and ``n_winners``. A sweep concatenates
  runs and adds ``seed`` and optionally ``variant``; each (variant, seed) is one run.
* ``state``: a network's state dict (``Network.state()``): ``w_in`` [n_in, n_feat],
  ``w_out`` [n_feat, n_act], ``mask_in``, ``solid`` (R̄) [n_feat], ...
* ``arena``: an :class:`rrl.Arena`, or a list of obstacle dicts with ``kind`` (or
  ``shape``) ``segment`` / ``box`` / ``circle`` and ``layer`` ``floor`` / ``tall`` /
  ``both``; ``bounds`` is ``((xmin, ymin), (xmax, ymax))`` in metres.

>>> import pandas as pd
>>> df = pd.DataFrame({"step": range(4), "reward": [0.8, -1.0, 0.8, 0.8],
...                    "r_internal": [0.0, -0.9, 0.1, 0.2]})
>>> fig = reinforcement_curves(df, window=2)
>>> [line.get_label() for line in fig.axes[0].get_lines()][:2]
['actual R', "internal R'"]
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy.typing as npt
import pandas as pd

from ._arena import draw_arena
from ._common import ACTION_LABELS, ACTION_NAMES, SONARS, Bounds, _one_run
from ._common import FloatArray as FloatArray  # type aliases, still importable from here
from ._common import PathArg as PathArg
from ._curves import action_frequencies, activity_raster, reinforcement_curves
from ._features import feature_table, feature_table_markdown, input_names
from ._motion import animate, paths

__all__ = [
    "ACTION_LABELS",
    "ACTION_NAMES",
    "SONARS",
    "action_frequencies",
    "activity_raster",
    "animate",
    "draw_arena",
    "feature_table",
    "feature_table_markdown",
    "input_names",
    "paths",
    "reinforcement_curves",
    "run_title",
    "save_all",
]


def run_title(config: Any) -> str:
    """What a run is, for a figure's heading: ``collision, preset robust, seed 0, arena
    room`` (the experiment's name, preset and seed, and its arena: a shipped name, a
    file's stem, a family's draw ``maze-3`` or ``random arena 7``) from an
    :class:`rrl.ExperimentConfig`."""
    a = config.arena
    if a.random_seed is not None:
        where = f"random arena {a.random_seed}"
    elif a.family is not None:
        where = f"{a.family}-{a.seed}"
    else:
        where = Path(a.name).stem
    return f"{config.name}, preset {config.preset}, seed {config.seed}, arena {where}"


def save_all(
    metrics: pd.DataFrame,
    state: Mapping[str, Any] | None,
    arena: Any,
    bounds: Bounds | None,
    out_dir: str | os.PathLike[str],
    g_history: npt.ArrayLike | None = None,
    *,
    gif: bool = False,
    window: int = 50,
    max_frames: int = 200,
    title: str | None = None,
) -> dict[str, Path]:
    """Write every figure of a run (or sweep) into ``out_dir`` and return the files by key.

    ``reinforcement.png`` (Figures 6/7), ``paths.png`` (Figure 8, first run),
    ``actions.png``, ``activity.png`` (when ``g_history`` is given), ``features.md``
    (Figure 5, when ``state`` is given) and, with ``gif=True``, ``animation.gif`` of the
    first run at most ``max_frames`` frames long. Keys are the file stems. ``title``
    names the run in every figure's heading (:func:`run_title` of its config: the
    experiment, preset, seed and arena).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}

    def keep(name: str) -> Path:
        written[Path(name).stem] = out / name
        return out / name

    reinforcement_curves(metrics, window=window, path=keep("reinforcement.png"), title=title)
    paths(metrics, arena, bounds, path=keep("paths.png"), title=title)
    action_frequencies(metrics, window=max(window, 100), path=keep("actions.png"), title=title)
    if g_history is not None:
        activity_raster(g_history, path=keep("activity.png"), title=title)
    if state is not None:
        keep("features.md").write_text(feature_table_markdown(feature_table(state)))
    if gif:
        n_rows = len(_one_run(metrics, None, None))
        every = max(1, -(-n_rows // max(max_frames, 1)))
        animate(metrics, arena, bounds, keep("animation.gif"), every=every, title=title)
    return written

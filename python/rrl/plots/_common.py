"""What the figures share: the action and sonar names, the palette, the types, and the
helpers that read a run's metrics (one run, per-run tables, trailing means, hits).
"""

from __future__ import annotations

import os
from collections.abc import Iterable

import numpy as np
import numpy.typing as npt
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .. import _rrl

ACTION_NAMES = tuple(_rrl.ACTION_NAMES)
"""MODEL.md §3's actions by index: {Left, Straight, Right} x {Forward, Reverse}."""
ACTION_LABELS = tuple(_rrl.ACTION_DESCRIPTIONS)
"""The actions' names spelled out, as the paper's Figure 5 writes them."""
SONARS = ("left", "forward", "right", "up", "rear")
"""The sonars in the input vector's order (MODEL.md §2)."""

# Forward actions in blues, reverse in reds; the straight one darkest of each.
_ACTION_COLOURS = ("#9ecae1", "#2171b5", "#6baed6", "#fcae91", "#cb181d", "#fb6a4a")
_ACTUAL_COLOUR = "#1f2a44"  # Figure 7: actual R dark, internal R' gray
_INTERNAL_COLOUR = "#8c8c8c"
_HIT_COLOUR = "#d62728"
_DPI = 100

Bounds = tuple[tuple[float, float], tuple[float, float]]
FloatArray = npt.NDArray[np.float64]
PathArg = str | os.PathLike[str] | None


def _figure(
    width: float, height: float, ncols: int = 1, *, sharex: bool = False, sharey: bool = False
) -> Figure:
    """A figure on the Agg canvas with ``ncols`` axes in a row (no pyplot, no display)."""
    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    fig.subplots(1, ncols, squeeze=False, sharex=sharex, sharey=sharey)
    return fig


def _finish(fig: Figure, path: PathArg) -> Figure:
    if path is not None:
        fig.savefig(os.fspath(path), dpi=_DPI)
    return fig


def _require(df: pd.DataFrame, columns: Iterable[str]) -> None:
    missing = [c for c in columns if c not in df]
    if missing:
        raise ValueError(f"metrics lacks column(s) {missing}")


def _run_keys(df: pd.DataFrame) -> list[str]:
    return [c for c in ("variant", "seed") if c in df]


def _panels(metrics: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """One (label, rows) per variant in order of appearance; a single unlabelled one if none."""
    if "variant" not in metrics:
        return [("", metrics)]
    return [(str(v), metrics[metrics["variant"] == v]) for v in metrics["variant"].unique()]


def _per_run(df: pd.DataFrame, column: str) -> pd.DataFrame:
    """``column`` as a [step, run] table, runs being the (variant, seed) pairs present."""
    keys = _run_keys(df)
    if not keys:
        return df.groupby("step")[column].mean().to_frame()
    return df.groupby(["step", *keys])[column].mean().unstack(keys).sort_index()


def _trailing_mean(table: pd.DataFrame, window: int) -> pd.DataFrame:
    """Each run's mean over the last ``window`` steps, only at the steps the run logged."""
    return table.rolling(window, min_periods=1).mean().where(table.notna())


def _one_run(metrics: pd.DataFrame, seed: int | None, variant: str | None) -> pd.DataFrame:
    """The rows of one run, in step order: the given one, else the first logged."""
    run = metrics
    if "variant" in run:
        chosen = variant if variant is not None else run["variant"].iloc[0]
        run = run[run["variant"] == chosen]
    if "seed" in run:
        chosen_seed = seed if seed is not None else run["seed"].iloc[0]
        run = run[run["seed"] == chosen_seed]
    if run.empty:
        raise ValueError(f"no rows for seed={seed!r}, variant={variant!r}")
    return run.sort_values("step", kind="stable") if "step" in run else run


def _stage_changes(run: pd.DataFrame) -> list[float]:
    if "stage" not in run or run.empty:
        return []
    run = run.sort_values("step", kind="stable")
    changed = np.flatnonzero(np.diff(run["stage"].to_numpy()) != 0) + 1
    return [float(s) for s in run["step"].to_numpy()[changed]][:20]


def _hits(df: pd.DataFrame) -> pd.Series:
    """``hit`` as booleans (missing values are no hit), else either bumper touching."""
    if "hit" in df:
        return df["hit"].eq(True)
    hit = np.zeros(len(df), dtype=bool)
    for column in ("bumper_front", "bumper_rear"):
        hit |= _bool_column(df, column)
    return pd.Series(hit, index=df.index)


def _bool_column(df: pd.DataFrame, column: str) -> npt.NDArray[np.bool_]:
    if column not in df:
        return np.zeros(len(df), dtype=bool)
    touching: npt.NDArray[np.bool_] = df[column].eq(True).to_numpy(dtype=bool)
    return touching


PARAMETER_WORDS: dict[str, str] = {
    "network.n_features": "feature detectors",
    "network.alpha": "learning rate \u03b1 of W",
    "network.alpha_out": "learning rate \u03b1' of W'",
    "network.gamma": "neighbour activity \u03b3",
    "network.noise_a": "action noise",
    "network.noise_f": "feature noise",
    "network.tau": "eligibility time \u03c4 (steps)",
    "network.tau_out": "eligibility time \u03c4' (steps)",
    "network.lambda_": "discount \u03bb",
    "network.mu": "predictor rate \u03bc",
    "network.upsilon": "predictor trace decay \u03c5",
    "network.accum_rate": "solidification rate",
    "network.direct_punishment": "direct punishment \u03b2",
    "car.speed": "speed (m/s)",
    "car.steering_deg": "steering angle (\u00b0)",
    "car.sonar_cone_deg": "sonar cone (\u00b0)",
    "car.sonar_noise": "sonar noise (m)",
    "car.d_max": "sonar range (m)",
    "car.units_per_sonar": "units per sonar",
    "room.scale": "room size (\u00d7 the paper's 6 m \u00d7 4 m)",
    "arena.name": "arena",
    "arena.family": "arena family",
    "arena.seed": "arena seed",
    "teacher.policy": "teacher",
    "preset": "preset",
    "steps": "steps",
}
"""Config fields in words, for panel titles and axes (``network.mu``: ``predictor rate mu``)."""


def parameter_words(key: str) -> str:
    """A config field in words: :data:`PARAMETER_WORDS`, else ``section field`` with the
    underscores spaced (``car.sonar_dropout``: ``car: sonar dropout``)."""
    if key in PARAMETER_WORDS:
        return PARAMETER_WORDS[key]
    section, _, field = key.partition(".")
    return f"{section}: {field.replace('_', ' ')}" if field else section.replace("_", " ")


def _policy_words(value: str) -> str:
    name = str(value).lower()
    if name.startswith("policy"):
        return f"policy {name.removeprefix('policy').upper()}"
    return str(value)


def variant_title(label: str) -> str:
    """A sweep's grid point in words: ``teacher.policy=policy1`` is ``teacher: policy 1``,
    ``network.alpha=0.2,car.speed=0.3`` is ``learning rate alpha of W = 0.2;
    speed (m/s) = 0.3``.
    A label that is not ``key=value`` pairs (the study's own) is kept; ``base`` (no grid)
    is ``as configured``."""
    if label == "base":
        return "as configured"
    pairs = [part.partition("=") for part in label.split(",")]
    if any(not eq or ("." not in key and key not in PARAMETER_WORDS) for key, eq, _ in pairs):
        return label
    words = []
    for key, _, value in pairs:
        if key == "teacher.policy":
            words.append(f"teacher: {_policy_words(value)}")
        elif key in ("arena.name", "arena.family", "preset"):
            words.append(f"{parameter_words(key)}: {value}")
        else:
            words.append(f"{parameter_words(key)} = {value}")
    return "; ".join(words)


def seeds_words(metrics: pd.DataFrame) -> str:
    """``seed 3``, ``seeds 0-19`` or ``seeds 0-2, 20-59`` for the runs in ``metrics``
    (``""`` when it has no ``seed`` column)."""
    if "seed" not in metrics:
        return ""
    try:
        seeds = sorted({int(s) for s in metrics["seed"].unique()})
    except (TypeError, ValueError):
        return f"{metrics['seed'].nunique()} runs"
    if len(seeds) == 1:
        return f"seed {seeds[0]}"
    spans: list[list[int]] = []
    for s in seeds:
        if spans and s == spans[-1][1] + 1:
            spans[-1][1] = s
        else:
            spans.append([s, s])
    return "seeds " + ", ".join(f"{a}-{b}" if b > a else f"{a}" for a, b in spans)


def action_key() -> str:
    """The six actions spelled out once: ``LF left forward, SF straight forward, ...``."""
    return ", ".join(f"{n} {d.lower()}" for n, d in zip(ACTION_NAMES, ACTION_LABELS, strict=True))


def _heading(fig: Figure, text: str, fontsize: float = 11.0) -> None:
    """``text`` as the figure's title, wrapped to the figure's width (never cut off)."""
    import textwrap

    chars = max(int(fig.get_figwidth() * 72 / (0.55 * fontsize)), 30)
    fig.suptitle("\n".join(textwrap.wrap(text, chars)), fontsize=fontsize)

"""Figures of ``docs/RESULTS.md``: the sensitivity sweep and the methods compared.

Both read the per-run measures of ``rrl.study.design`` / ``rrl.study.methods`` (one row per run)
and draw IQMs over seeds with their 95% bootstrap intervals. Small PNGs (they are
committed), drawn on the Agg canvas without pyplot.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..analysis import iqm_ci
from ._common import parameter_words

MEASURE_WORDS = {
    "final_hit": "hit rate over the last 200 steps",
    "final_reward": "reward per step over the last 200 steps",
    "last100_reward": "reward per step over the last 100 steps",
}
"""The study's measures in words, for axes and titles."""

_DPI = 72
_PRESET_COLOURS = {"paper": "#1f4e79", "fast-predictor": "#c0504d"}


def sensitivity(measures: pd.DataFrame, experiment: str, column: str, path: Path) -> Figure:
    """One panel per sensitivity axis: the IQM of ``column`` against the axis' value,
    one line per preset, with its bootstrap band."""
    d = measures[(measures["group"] == "sensitivity") & (measures["experiment"] == experiment)]
    axes = list(dict.fromkeys(d["axis"]))
    ncols = 4
    nrows = math.ceil(len(axes) / ncols)
    fig = Figure(figsize=(2.6 * ncols, 2.1 * nrows), layout="constrained")
    FigureCanvasAgg(fig)
    grid = fig.subplots(nrows, ncols, squeeze=False, sharey=True)
    for ax, axis in zip(grid.flat, axes, strict=False):
        for preset, colour in _PRESET_COLOURS.items():
            sub = d[(d["axis"] == axis) & (d["preset"] == preset)]
            xs = sorted(sub["value"].unique())
            stats = np.array([iqm_ci(sub.loc[sub["value"] == x, column]) for x in xs])
            if len(stats) == 0:
                continue
            ax.plot(xs, stats[:, 0], "o-", color=colour, ms=3, lw=1.2, label=f"`{preset}`")
            ax.fill_between(xs, stats[:, 1], stats[:, 2], color=colour, alpha=0.15, lw=0)
        ax.set_xlabel(parameter_words(axis), fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in list(grid.flat)[len(axes) :]:
        ax.set_visible(False)
    for row in grid:
        row[0].set_ylabel(_short(column), fontsize=7)
    n_seeds = d["seed"].nunique() if "seed" in d else 0
    seeds = f" of {n_seeds} seeds" if n_seeds else " over seeds"
    fig.legend(
        *grid.flat[0].get_legend_handles_labels(),
        loc="outside lower center",
        ncols=2,
        fontsize=7,
        title=f"preset (line: IQM{seeds}; band: 95% bootstrap interval)",
        title_fontsize=7,
        frameon=False,
    )
    what = MEASURE_WORDS.get(column, column)
    fig.suptitle(
        f"Sensitivity, {experiment}: {what} against one parameter at a time "
        "(the others at the preset's values)",
        fontsize=9,
    )
    fig.savefig(os.fspath(path), dpi=_DPI)
    return fig


def _short(column: str) -> str:
    return {"final_hit": "hit rate,\nlast 200", "last100_reward": "reward per step,\nlast 100"}.get(
        column, column
    )


def methods(table: pd.DataFrame, experiment: str, path: Path) -> Figure:
    """Final hit rate and final reward of each method (IQM, 95% CI), side by side."""
    d = table[table["experiment"] == experiment]
    names = list(dict.fromkeys(d["method"]))
    fig = Figure(figsize=(9.0, 0.32 * len(names) + 1.2), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2, sharey=True)
    y = np.arange(len(names))
    for ax, column, label in zip(
        axes,
        ("final_hit", "final_reward"),
        ("share of steps with a hit", "reward per step"),
        strict=True,
    ):
        stats = np.array([iqm_ci(d.loc[d["method"] == n, column]) for n in names])
        err = np.abs(stats[:, 1:].T - stats[:, 0])
        ax.barh(y, stats[:, 0], xerr=err, color="#7f9fbf", ecolor="#333333", capsize=2)
        ax.set_title(MEASURE_WORDS[column], fontsize=9)
        ax.set_xlabel(label, fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].set_yticks(y, names)
    axes[0].invert_yaxis()
    n_seeds = d["seed"].nunique() if "seed" in d else 0
    seeds = f"{n_seeds} seeds" if n_seeds else "seeds"
    fig.suptitle(
        f"Methods compared, {experiment}: bar, the IQM over {seeds}; whisker, its 95% "
        "bootstrap interval",
        fontsize=9,
    )
    fig.savefig(os.fspath(path), dpi=_DPI)
    return fig

"""Figures over time: reinforcement (Figures 6 and 7), feature activity, action shares."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pandas as pd
from matplotlib.figure import Figure

from ._common import (
    _ACTION_COLOURS,
    _ACTUAL_COLOUR,
    _INTERNAL_COLOUR,
    ACTION_NAMES,
    FloatArray,
    PathArg,
    _figure,
    _finish,
    _panels,
    _per_run,
    _require,
    _stage_changes,
    _trailing_mean,
)


def reinforcement_curves(
    metrics: pd.DataFrame,
    window: int = 50,
    path: PathArg = None,
    title: str | None = None,
    *,
    stat: str = "median",
) -> Figure:
    """Actual and internal reinforcement over time: the paper's Figures 6 and 7.

    Each run's ``reward`` (actual R, dark) and ``r_internal`` (internal R', gray) are
    smoothed by a trailing mean over ``window`` steps. With several seeds, each curve is
    the per-step ``stat`` (``"median"`` or ``"mean"``) across seeds with its 25-75 %
    band. With a ``variant`` column there is one panel per variant, sharing the y axis.
    In a single run, dotted vertical lines mark where ``stage`` changes.
    """
    if stat not in ("median", "mean"):
        raise ValueError(f"stat must be 'median' or 'mean', got {stat!r}")
    _require(metrics, ("step", "reward"))
    panels = _panels(metrics)
    fig = _figure(5.0 * len(panels) + 1.0, 3.6, ncols=len(panels), sharey=True)
    curves = [
        ("reward", "actual R", _ACTUAL_COLOUR),
        ("r_internal", "internal R'", _INTERNAL_COLOUR),
    ]
    for ax, (label, sub) in zip(fig.axes, panels, strict=True):
        n_runs = 1
        for column, name, colour in curves:
            if column not in sub:
                continue
            smooth = _trailing_mean(_per_run(sub, column), window)
            n_runs = smooth.shape[1]
            centre = smooth.median(axis=1) if stat == "median" else smooth.mean(axis=1)
            ax.plot(smooth.index, centre, color=colour, lw=1.6, label=name)
            if n_runs > 1:
                lo, hi = smooth.quantile(0.25, axis=1), smooth.quantile(0.75, axis=1)
                ax.fill_between(smooth.index, lo, hi, color=colour, alpha=0.2, lw=0)
        if n_runs == 1:
            for step in _stage_changes(sub):
                ax.axvline(step, color="0.6", lw=0.8, ls=":")
        ax.axhline(0.0, color="0.75", lw=0.8, zorder=0)
        ax.set_xlabel("step")
        spread = f", {stat} and IQR of {n_runs} seeds" if n_runs > 1 else ""
        ax.set_title(label if label else f"trailing mean of {window} steps{spread}", fontsize=10)
        if label:
            ax.text(
                0.99,
                0.02,
                f"window {window}{spread}",
                transform=ax.transAxes,
                ha="right",
                va="bottom",
                fontsize=8,
                color="0.4",
            )
    fig.axes[0].set_ylabel("reinforcement")
    fig.axes[0].legend(loc="lower right" if len(panels) == 1 else "best", fontsize=8)
    if title:
        fig.suptitle(title)
    return _finish(fig, path)


def activity_raster(
    g_history: npt.ArrayLike,
    path: PathArg = None,
    *,
    max_steps: int = 2000,
    title: str | None = None,
) -> Figure:
    """Feature activity G over time, steps x features: the paper's "islands" (Discussion).

    ``g_history`` is [steps, n_feat]. The feature axis keeps the network's order, since
    the feature space is one-dimensional and islands are runs of neighbouring features.
    Runs longer than ``max_steps`` are averaged over equal bins of steps.
    """
    g = np.asarray(g_history, dtype=np.float64)
    if g.ndim != 2:
        raise ValueError(f"g_history must be [steps, n_feat], got shape {g.shape}")
    steps, n_feat = g.shape
    binned = _bin_rows(g, max_steps)
    fig = _figure(9.0, 4.2)
    ax = fig.axes[0]
    image = ax.imshow(
        binned.T,
        aspect="auto",
        origin="lower",
        interpolation="nearest",
        cmap="magma",
        extent=(0.0, float(steps), -0.5, n_feat - 0.5),
    )
    fig.colorbar(image, ax=ax, label="G" if binned.shape[0] == steps else "mean G per bin")
    ax.set_xlabel("step")
    ax.set_ylabel("feature detector")
    ax.set_title(title or "feature activity G", fontsize=10)
    return _finish(fig, path)


def action_frequencies(
    metrics: pd.DataFrame,
    window: int = 100,
    path: PathArg = None,
    *,
    title: str | None = None,
) -> Figure:
    """Share of each action over a trailing ``window`` of steps, stacked to 1.

    Forward actions are blues and reverse ones reds; with several seeds each share is
    the mean across seeds, and with a ``variant`` column there is one panel per variant.
    Complements Figure 8: a converged explorer drives mostly straight forward (SF).
    """
    _require(metrics, ("step", "action"))
    panels = _panels(metrics)
    fig = _figure(5.0 * len(panels) + 1.5, 3.6, ncols=len(panels), sharey=True)
    for ax, (label, sub) in zip(fig.axes, panels, strict=True):
        shares = []
        for a in range(len(ACTION_NAMES)):
            chosen = sub.assign(_chosen=(sub["action"] == a).astype(np.float64))
            per_run = _trailing_mean(_per_run(chosen, "_chosen"), window)
            shares.append(per_run.mean(axis=1))
        steps = shares[0].index.to_numpy()
        ax.stackplot(
            steps,
            *[s.to_numpy() for s in shares],
            colors=_ACTION_COLOURS,
            labels=ACTION_NAMES,
            lw=0,
        )
        if len(steps) > 1:
            ax.set_xlim(steps[0], steps[-1])
        ax.set_ylim(0.0, 1.0)
        ax.set_xlabel("step")
        ax.set_title(label or f"action shares, trailing {window} steps", fontsize=10)
    fig.axes[0].set_ylabel("fraction of steps")
    fig.axes[-1].legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=8, reverse=True)
    if title:
        fig.suptitle(title)
    return _finish(fig, path)


def _bin_rows(g: FloatArray, max_rows: int) -> FloatArray:
    """Mean of ``g``'s rows over equal bins so that at most ``max_rows`` remain."""
    if max_rows < 1 or len(g) <= max_rows:
        return g
    size = -(-len(g) // max_rows)
    starts = np.arange(0, len(g), size)
    counts = np.diff(np.append(starts, len(g)))
    means: FloatArray = np.add.reduceat(g, starts, axis=0) / counts[:, None]
    return means

"""The figure of docs/RESULTS.md's "Learning by demonstration" (``rrl.study.demonstration``):
the mean reward curves of rrl and of BC + PPO after 0, 100, 300 and 1000 demonstrated
steps, one panel per arena, from the result files of ``benches/demonstration.py``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ._common import _finish, _heading

DEMOS = ("0", "100", "300", "1000")
WINDOW = 50


def demonstration_curves(ours: dict[str, Any], theirs: dict[str, Any], path: Path) -> Figure:
    """Mean reward over seeds in windows of 50 steps, one panel per arena: rrl solid,
    BC + PPO dashed, one colour per number of demonstrated steps."""
    arenas = list(ours["arenas"])
    cols = min(3, len(arenas))
    rows = -(-len(arenas) // cols)
    fig = Figure(figsize=(4.2 * cols, 3.0 * rows + 1.2), layout="constrained")
    FigureCanvasAgg(fig)
    fig.subplots(rows, cols, squeeze=False, sharex=True, sharey=True)
    colours = {"0": "C0", "100": "C1", "300": "C2", "1000": "0.35"}
    for ax, arena in zip(fig.axes[: len(arenas)], arenas, strict=True):
        for d in DEMOS:
            for res, style, who in ((ours, "-", "rrl"), (theirs, "--", "BC + PPO")):
                per = res["arenas"].get(arena, {})
                if d not in per or (d == "1000" and who != "rrl"):
                    continue
                curve = np.asarray(per[d]["curve"])
                x = (np.arange(curve.size) + 1) * WINDOW
                label = "wander alone" if d == "1000" else f"{who}, {d} demonstrated"
                ax.plot(x, curve, style, color=colours[d], lw=1.4, label=label)
            if d not in ("0", "1000"):
                ax.axvline(int(d), color=colours[d], lw=0.6, alpha=0.5)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_title(arena)
        ax.grid(alpha=0.3)
    for ax in fig.axes[len(arenas) :]:
        ax.set_visible(False)
    for ax in fig.axes[(rows - 1) * cols :]:
        ax.set_xlabel("step")
    for ax in fig.axes[::cols]:
        ax.set_ylabel(f"mean R per {WINDOW} steps\n(mean of seeds)")
    handles, labels = fig.axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=4, fontsize=8)
    seeds = len(ours["seed_list"])
    _heading(
        fig,
        "Learning by demonstration, exploration teacher: wander drives the first 0, 100, "
        f"300 or 1000 steps (thin lines mark the hand-over), then rrl (solid) or BC + PPO "
        f"(dashed); {seeds} report seeds per arena",
    )
    return _finish(fig, path)

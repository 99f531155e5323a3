"""The figure of the seeded arena families, ``docs/figures/families.png``.

Four seeds of each family (``rrl.arenas``), drawn by the package's arena helper
(walls and full-height obstacles dark, floor-level ones mid-grey, tall table tops
hatched), with the free 0.5 m cells a coverage measure counts as faint dots, the start
regions dashed and the fixed start pose as an arrow. Run from the repository root, after
``pip install .``::

    python benches/families_figure.py
"""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrow, Rectangle

import rrl
from rrl.plots import draw_arena

SEEDS = (0, 1, 2, 3)
"""Which draws of each family the figure shows (all are tuning seeds)."""
OUT = Path(__file__).resolve().parents[1] / "docs" / "figures" / "families.png"


def draw(path: Path = OUT) -> Path:
    """Draw every family x :data:`SEEDS` into ``path``."""
    families = rrl.arenas.FAMILIES
    fig = Figure(figsize=(4.0 * len(SEEDS), 3.3 * len(families)), layout="constrained")
    FigureCanvasAgg(fig)
    fig.subplots(len(families), len(SEEDS), squeeze=False)
    for row, name in enumerate(families):
        for col, seed in enumerate(SEEDS):
            ax = fig.axes[row * len(SEEDS) + col]
            arena = rrl.arenas.family(name, seed)
            draw_arena(ax, arena)
            cells = arena.free_cells(0.5)
            ax.scatter(cells[:, 0], cells[:, 1], s=2, color="#4c78a8", alpha=0.35, zorder=1)
            for start in arena.starts():
                if "pose" in start:
                    x, y, heading = start["pose"]
                    ax.add_patch(
                        FancyArrow(
                            x, y, 0.5 * math.cos(heading), 0.5 * math.sin(heading),
                            width=0.08, color="#d62728", zorder=4,
                        )
                    )  # fmt: skip
                else:
                    (x0, y0), (x1, y1) = start["min"], start["max"]
                    region = Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ls="--")
                    region.set(ec="#2ca02c", lw=0.7, zorder=3)
                    ax.add_patch(region)
            (bx0, by0), (bx1, by1) = arena.bounds
            ax.set_title(
                f"{arena.name}: {bx1 - bx0:.1f} x {by1 - by0:.1f} m, {len(cells)} free cells",
                fontsize=9,
            )
            ax.tick_params(labelsize=7)
    fig.suptitle(
        "rrl.arenas families (seeds 0-3): walls dark, floor grey, tall tops hatched; "
        "dots: free 0.5 m cells; green: start regions; red: start pose",
        fontsize=11,
    )
    fig.savefig(path, dpi=100)
    return path


if __name__ == "__main__":
    print(draw())

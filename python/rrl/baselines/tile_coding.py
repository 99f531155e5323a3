"""Tile coding: sparse binary features of a point in a box, for linear function
approximation (the SARSA(lambda) baseline's features).

A :class:`TileCoder` lays ``tilings`` grids of ``tiles`` intervals per dimension over a
box; grid ``i`` is displaced by ``i / tilings`` of a tile times the odd numbers
``1, 3, 5, ...`` (one per dimension), asymmetric offsets,
so that the grids do not all line up along the diagonal. A point lies in exactly one
tile of each grid: its features are those ``tilings`` tile indices. There is no
hashing: every grid has ``(tiles + 1) ** d`` tiles (one extra interval per dimension
absorbs the displacement), so keep ``d`` small and tile groups of dimensions apart.

>>> coder = TileCoder(low=(0.0, 0.0), high=(1.0, 1.0), tiles=4, tilings=2)
>>> coder.n_features
50
>>> coder.active([0.1, 0.9]).tolist()
[3, 29]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..errors import InvalidConfig

__all__ = ["TileCoder", "TileCoding"]

Indices = npt.NDArray[np.intp]


@dataclass(frozen=True)
class TileCoder:
    """``tilings`` displaced grids over the box ``[low, high]`` (values outside are
    clipped to it), ``tiles`` intervals per dimension each."""

    low: tuple[float, ...]
    high: tuple[float, ...]
    tiles: int
    tilings: int
    _offsets: npt.NDArray[np.float64] = field(init=False, repr=False, compare=False)
    _radix: npt.NDArray[np.intp] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        d = len(self.low)
        if d == 0 or len(self.high) != d:
            raise InvalidConfig(
                f"invalid tile coder box: `low` and `high` must have the same length >= 1, "
                f"got {len(self.low)} and {len(self.high)}"
            )
        if any(h <= lo for lo, h in zip(self.low, self.high, strict=True)):
            raise InvalidConfig(
                f"invalid tile coder box: need low < high, got {self.low}, {self.high}"
            )
        if self.tiles < 1 or self.tilings < 1:
            raise InvalidConfig(
                f"invalid keyword `tiles`/`tilings`: must be >= 1, got {self.tiles}, {self.tilings}"
            )
        odd = 2 * np.arange(d) + 1
        # offsets[i, k]: how far (in tiles) grid i is shifted along dimension k, in [0, 1).
        offsets = (np.arange(self.tilings)[:, None] * odd[None, :] / self.tilings) % 1.0
        radix = (self.tiles + 1) ** np.arange(d - 1, -1, -1)
        object.__setattr__(self, "_offsets", offsets)
        object.__setattr__(self, "_radix", radix.astype(np.intp))

    @property
    def n_features(self) -> int:
        """How many tiles there are in all: ``tilings * (tiles + 1) ** d``."""
        return int(self.tilings * (self.tiles + 1) ** len(self.low))

    def active(self, x: Sequence[float] | npt.NDArray[np.floating]) -> Indices:
        """The index of the tile holding ``x`` in each grid, grid by grid."""
        lo, hi = np.asarray(self.low), np.asarray(self.high)
        u = (np.clip(np.asarray(x, dtype=float), lo, hi) - lo) / (hi - lo) * self.tiles
        # Shifting a grid by -o is shifting the point by +o: u + o lies in [0, tiles + 1),
        # hence the extra interval per dimension.
        cell = np.floor(u[None, :] + self._offsets).astype(np.intp)
        cell = np.minimum(cell, self.tiles)  # u == tiles exactly, with no offset
        per_grid = (self.tiles + 1) ** len(self.low)
        index: Indices = cell @ self._radix + np.arange(self.tilings) * per_grid
        return index


@dataclass(frozen=True)
class TileCoding:
    """Several tile coders over groups of an input's dimensions, side by side: the
    features of ``x`` are each coder's tiles of ``x[group]``, indexed one after another."""

    coders: tuple[tuple[tuple[int, ...], TileCoder], ...]
    """(dimensions of the input, the coder of that group), in order."""

    @property
    def n_features(self) -> int:
        """Features of all the coders together."""
        return sum(c.n_features for _, c in self.coders)

    @property
    def n_active(self) -> int:
        """Features active for any input: one per grid."""
        return sum(c.tilings for _, c in self.coders)

    def active(self, x: Sequence[float] | npt.NDArray[np.floating]) -> Indices:
        """The active features' indices, coder by coder."""
        v = np.asarray(x, dtype=float)
        parts, base = [], 0
        for dims, coder in self.coders:
            parts.append(coder.active(v[list(dims)]) + base)
            base += coder.n_features
        return np.concatenate(parts)

//! The arena's free cells: a square grid over its bounds and the cells the car's
//! centre can be in, for coverage measures.

use std::collections::VecDeque;

use crate::arena::crossing::segment_meets;
use crate::arena::{Arena, Layer, Start};
use crate::error::SimError;

/// A square grid over an arena's bounds, for coverage measures ("the share of the
/// arena's free 0.5 m cells the car's centre visited").
///
/// The grid's cells are `cell` m squares whose corner is the arena's bounds
/// minimum; cell `(ix, iy)` has index `iy * nx + ix` (row-major, x fastest) and
/// centre `origin + ((ix + 0.5) cell, (iy + 0.5) cell)`. A cell is **free** when
///
/// 1. its centre is not inside a `floor` or `both` obstacle ([`Arena::point_blocked`];
///    `tall` ones do not count: the car drives under a table top), and
/// 2. it is inside the arena: reached by a 4-neighbour flood fill from the start
///    cells, where a move between two neighbouring cell centres is allowed only
///    when the straight segment between them meets no floor obstacle (touching
///    counts as meeting).
///
/// The start cells are the cell of each start pose, and for each start region
/// the cell of its centre and every cell whose centre lies in it (blocked ones
/// skipped). For the paper's 6 m × 4 m `room` at 0.5 m that is all 12 × 8 = 96 cells.
///
/// ```
/// use rrl_sim::Arena;
/// let room = Arena::builtin("room").unwrap();
/// assert_eq!(room.free_cells(0.5).unwrap().len(), 96);
/// let grid = room.cell_grid(0.5).unwrap();
/// assert_eq!((grid.nx, grid.ny), (12, 8));
/// assert_eq!(grid.cell_of(5.9, 0.1), Some(11));
/// assert_eq!(grid.centre(11), [5.75, 0.25]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellGrid {
    /// Lower-left corner of cell 0: the arena's bounds minimum (m).
    pub origin: [f32; 2],
    /// Side of one cell (m).
    pub cell: f32,
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
}

impl CellGrid {
    /// Most cells a grid may have (`nx * ny`); a finer `cell` is an error.
    pub const MAX_CELLS: usize = 1_000_000;

    /// Number of cells, `nx * ny`.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Always false: a grid has at least one cell.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Centre (m) of cell `index` (row-major, `index < len()`).
    pub fn centre(&self, index: usize) -> [f32; 2] {
        let (ix, iy) = (index % self.nx, index / self.nx);
        [
            self.origin[0] + (ix as f32 + 0.5) * self.cell,
            self.origin[1] + (iy as f32 + 0.5) * self.cell,
        ]
    }

    /// Index of the cell holding the point (x, y) m, `None` outside the grid or
    /// when not finite. A point on the grid's upper edge (the arena's bounds
    /// maximum) belongs to the last cell of its row or column.
    pub fn cell_of(&self, x: f32, y: f32) -> Option<usize> {
        let ix = axis_index(x, self.origin[0], self.cell, self.nx)?;
        let iy = axis_index(y, self.origin[1], self.cell, self.ny)?;
        Some(iy * self.nx + ix)
    }
}

fn axis_index(v: f32, origin: f32, cell: f32, n: usize) -> Option<usize> {
    let t = (v - origin) / cell;
    // The grid's last cell reaches the bounds maximum within a 1e-4 cell tolerance.
    if !t.is_finite() || t < 0.0 || t > n as f32 + 1e-3 {
        return None;
    }
    Some((t as usize).min(n - 1))
}

/// Which moves between neighbouring cells a floor obstacle blocks, and which cells.
struct Blocks {
    cell: Vec<bool>,
    /// Move from `(ix, iy)` to `(ix + 1, iy)`, index `iy * nx + ix`.
    east: Vec<bool>,
    /// Move from `(ix, iy)` to `(ix, iy + 1)`, index `iy * nx + ix`.
    north: Vec<bool>,
}

impl Blocks {
    fn new(arena: &Arena, g: &CellGrid) -> Self {
        let mut b = Blocks {
            cell: vec![false; g.len()],
            east: vec![false; g.len()],
            north: vec![false; g.len()],
        };
        for o in &arena.obstacles {
            if o.layer.mask() & Layer::FLOOR_BIT == 0 {
                continue;
            }
            let (lo, hi) = o.shape.bounds();
            let (x0, x1) = span(lo[0], hi[0], g.origin[0], g.cell, g.nx);
            let (y0, y1) = span(lo[1], hi[1], g.origin[1], g.cell, g.ny);
            for iy in y0..=y1 {
                for ix in x0..=x1 {
                    let i = iy * g.nx + ix;
                    let c = g.centre(i);
                    b.cell[i] |= o.shape.contains(c);
                    if ix + 1 < g.nx && !b.east[i] {
                        b.east[i] = segment_meets(&o.shape, c, g.centre(i + 1));
                    }
                    if iy + 1 < g.ny && !b.north[i] {
                        b.north[i] = segment_meets(&o.shape, c, g.centre(i + g.nx));
                    }
                }
            }
        }
        b
    }
}

/// Cell indices along one axis whose centre, or the move to the next centre, may
/// meet `[lo, hi]` (one cell of slack on each side).
fn span(lo: f32, hi: f32, origin: f32, cell: f32, n: usize) -> (usize, usize) {
    let first = ((lo - origin) / cell - 1.5).max(0.0);
    let last = ((hi - origin) / cell + 0.5).max(0.0);
    let last = (last as usize).min(n - 1);
    ((first as usize).min(last), last)
}

impl Arena {
    /// The `cell`-m grid over this arena's bounds (see [`CellGrid`]).
    /// Fails, naming `cell`, when `cell` is not finite and > 0 or the grid would
    /// have more than [`CellGrid::MAX_CELLS`] cells.
    pub fn cell_grid(&self, cell: f32) -> Result<CellGrid, SimError> {
        if !(cell.is_finite() && cell > 0.0) {
            return Err(SimError::config(
                "cell",
                format!("must be finite and > 0 (m), got {cell}"),
            ));
        }
        let (lo, hi) = self.bounds;
        let count = |k: usize| {
            let n = ((f64::from(hi[k]) - f64::from(lo[k])) / f64::from(cell) - 1e-4).ceil();
            n.max(1.0)
        };
        let (nx, ny) = (count(0), count(1));
        if nx * ny > CellGrid::MAX_CELLS as f64 {
            return Err(SimError::config(
                "cell",
                format!(
                    "{cell} m gives {nx} x {ny} cells over this arena, more than {}; \
                     use a larger cell",
                    CellGrid::MAX_CELLS
                ),
            ));
        }
        Ok(CellGrid {
            origin: lo,
            cell,
            nx: nx as usize,
            ny: ny as usize,
        })
    }

    /// Indices (ascending) of the free cells of the `cell`-m grid (see
    /// [`CellGrid`]). Errors as [`Arena::cell_grid`].
    pub fn free_cell_indices(&self, cell: f32) -> Result<Vec<usize>, SimError> {
        let grid = self.cell_grid(cell)?;
        let seeds = self.start_cells(&grid);
        let reached = self.flood(&grid, &seeds);
        Ok((0..grid.len()).filter(|&i| reached[i]).collect())
    }

    /// Centres (m) of the free cells of the `cell`-m grid, in index order: the
    /// floor a coverage measure counts (see [`CellGrid`]). Errors as
    /// [`Arena::cell_grid`].
    pub fn free_cells(&self, cell: f32) -> Result<Vec<[f32; 2]>, SimError> {
        let grid = self.cell_grid(cell)?;
        let free = self.free_cell_indices(cell)?;
        Ok(free.into_iter().map(|i| grid.centre(i)).collect())
    }

    /// The start cells of the flood fill: each start pose's cell, each start
    /// region's centre cell and the cells whose centres lie in a region.
    pub(crate) fn start_cells(&self, grid: &CellGrid) -> Vec<usize> {
        let mut seeds = Vec::new();
        for s in &self.starts {
            match *s {
                Start::Pose(p) => seeds.extend(grid.cell_of(p.x, p.y)),
                Start::Region { min, max, .. } => {
                    let mid = [0.5 * (min[0] + max[0]), 0.5 * (min[1] + max[1])];
                    seeds.extend(grid.cell_of(mid[0], mid[1]));
                    let (x0, x1) = span(min[0], max[0], grid.origin[0], grid.cell, grid.nx);
                    let (y0, y1) = span(min[1], max[1], grid.origin[1], grid.cell, grid.ny);
                    for i in (y0..=y1).flat_map(|iy| (x0..=x1).map(move |ix| iy * grid.nx + ix)) {
                        let c = grid.centre(i);
                        if (min[0]..=max[0]).contains(&c[0]) && (min[1]..=max[1]).contains(&c[1]) {
                            seeds.push(i);
                        }
                    }
                }
            }
        }
        seeds
    }

    /// The cells reached from `seeds` (blocked seeds skipped), one flag per cell.
    pub(crate) fn flood(&self, grid: &CellGrid, seeds: &[usize]) -> Vec<bool> {
        let blocks = Blocks::new(self, grid);
        let mut reached = vec![false; grid.len()];
        let mut queue = VecDeque::new();
        for &s in seeds {
            if !blocks.cell[s] && !reached[s] {
                reached[s] = true;
                queue.push_back(s);
            }
        }
        let nx = grid.nx;
        while let Some(i) = queue.pop_front() {
            let (ix, iy) = (i % nx, i / nx);
            let moves = [
                (ix + 1 < nx && !blocks.east[i]).then(|| i + 1),
                (ix > 0 && !blocks.east[i - 1]).then(|| i - 1),
                (iy + 1 < grid.ny && !blocks.north[i]).then(|| i + nx),
                (iy > 0 && !blocks.north[i - nx]).then(|| i - nx),
            ];
            for j in moves.into_iter().flatten() {
                if !blocks.cell[j] && !reached[j] {
                    reached[j] = true;
                    queue.push_back(j);
                }
            }
        }
        reached
    }
}

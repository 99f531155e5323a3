//! A family's draft arena: obstacles, the floor footprints that keep gaps between
//! them, and the start regions; plus the small draws the generators share.

use crate::arena::{Layer, Obstacle, Shape, Start};
use crate::rng::{SimRng, uniform, uniform_in};

/// An axis-aligned rectangle `[lo, hi]` (m): the footprint of a floor-level
/// obstacle or of a piece of furniture with all its legs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    /// Lower corner (m).
    pub lo: [f32; 2],
    /// Upper corner (m).
    pub hi: [f32; 2],
}

impl Rect {
    /// The rectangle of centre `c` and half extents `h` (m).
    pub(crate) fn around(c: [f32; 2], h: [f32; 2]) -> Self {
        Rect {
            lo: [c[0] - h[0], c[1] - h[1]],
            hi: [c[0] + h[0], c[1] + h[1]],
        }
    }

    /// The smallest rectangle holding both.
    pub(crate) fn union(&self, o: &Rect) -> Rect {
        Rect {
            lo: [self.lo[0].min(o.lo[0]), self.lo[1].min(o.lo[1])],
            hi: [self.hi[0].max(o.hi[0]), self.hi[1].max(o.hi[1])],
        }
    }

    /// Euclidean distance (m) between the two rectangles, 0 when they touch or overlap.
    pub(crate) fn gap(&self, o: &Rect) -> f32 {
        let dx = (o.lo[0] - self.hi[0]).max(self.lo[0] - o.hi[0]).max(0.0);
        let dy = (o.lo[1] - self.hi[1]).max(self.lo[1] - o.hi[1]).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// True when the rectangle lies in `outer` shrunk by `margin` (m) on every side.
    pub(crate) fn inside(&self, outer: &Rect, margin: f32) -> bool {
        self.lo[0] >= outer.lo[0] + margin
            && self.lo[1] >= outer.lo[1] + margin
            && self.hi[0] <= outer.hi[0] - margin
            && self.hi[1] <= outer.hi[1] - margin
    }
}

/// A draft arena before its start pose is chosen and it is checked.
#[derive(Clone, Debug, Default)]
pub(crate) struct Draft {
    /// Every obstacle so far.
    pub obstacles: Vec<Obstacle>,
    /// Footprints that later floor obstacles keep their gap from.
    pub footprints: Vec<Rect>,
    /// Start regions (full circle of headings), covering the free floor.
    pub regions: Vec<Start>,
    /// What was drawn, for the arena's description.
    pub summary: String,
}

impl Draft {
    /// A wall segment from `a` to `b` (layer both).
    pub(crate) fn wall(&mut self, a: [f32; 2], b: [f32; 2]) {
        if a != b {
            self.push(Shape::Segment { a, b }, Layer::Both);
        }
    }

    /// A closed polygon of walls through `points`.
    pub(crate) fn closed_walls(&mut self, points: &[[f32; 2]]) {
        for (i, &a) in points.iter().enumerate() {
            self.wall(a, points[(i + 1) % points.len()]);
        }
    }

    /// An obstacle of `shape` on `layer`.
    pub(crate) fn push(&mut self, shape: Shape, layer: Layer) {
        self.obstacles.push(Obstacle { shape, layer });
    }

    /// An axis-aligned box of centre `c` and half extents `h` (m) on `layer`.
    pub(crate) fn axis_box(&mut self, c: [f32; 2], h: [f32; 2], layer: Layer) {
        let shape = Shape::Box {
            center: c,
            half_extents: h,
            rotation: 0.0,
        };
        self.push(shape, layer);
    }

    /// A thin leg (floor circle) at `c` of radius `r` (m).
    pub(crate) fn leg(&mut self, c: [f32; 2], r: f32) {
        self.push(
            Shape::Circle {
                center: c,
                radius: r,
            },
            Layer::Floor,
        );
    }

    /// True when `r` keeps at least `gap` (m) from every footprint.
    pub(crate) fn fits(&self, r: &Rect, gap: f32) -> bool {
        self.footprints.iter().all(|f| f.gap(r) >= gap)
    }

    /// A start region over `r` (m), headings over the full circle.
    pub(crate) fn region(&mut self, r: Rect) {
        self.regions.push(Start::Region {
            min: r.lo,
            max: r.hi,
            heading_min: -core::f32::consts::PI,
            heading_max: core::f32::consts::PI,
        });
    }
}

/// True with probability `p`.
pub(crate) fn chance(rng: &mut SimRng, p: f32) -> bool {
    uniform(rng) < p
}

/// A uniform count in `lo..=hi`.
pub(crate) fn count(rng: &mut SimRng, lo: usize, hi: usize) -> usize {
    lo + crate::rng::index(rng, hi - lo + 1)
}

/// A point uniform in `r` shrunk by `margin` on every side (its centre when too small).
pub(crate) fn point_in(rng: &mut SimRng, r: &Rect, margin: [f32; 2]) -> [f32; 2] {
    let axis = |rng: &mut SimRng, k: usize| {
        let (lo, hi) = (r.lo[k] + margin[k], r.hi[k] - margin[k]);
        if lo < hi {
            uniform_in(rng, lo, hi)
        } else {
            0.5 * (r.lo[k] + r.hi[k])
        }
    };
    let x = axis(rng, 0);
    [x, axis(rng, 1)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_gap_is_euclidean_and_zero_on_contact() {
        let a = Rect::around([0.0, 0.0], [1.0, 1.0]);
        assert_eq!(a.gap(&Rect::around([4.0, 0.0], [1.0, 1.0])), 2.0);
        assert_eq!(a.gap(&Rect::around([4.0, 5.0], [1.0, 1.0])), 3.6055512);
        assert_eq!(a.gap(&Rect::around([2.0, 0.0], [1.0, 1.0])), 0.0);
        assert!(Rect::around([0.0, 0.0], [0.5, 0.5]).inside(&a, 0.5));
        assert!(!Rect::around([0.1, 0.0], [0.5, 0.5]).inside(&a, 0.5));
    }
}

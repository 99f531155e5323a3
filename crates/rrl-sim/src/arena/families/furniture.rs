//! Tables and chairs: a `tall` top (heard by the up sonar only; the car drives
//! under it) on four thin `floor` legs set in from the top's corners.

use super::layout::{Draft, Rect, chance};
use crate::arena::Layer;
use crate::rng::{SimRng, uniform_in};

/// One piece of furniture on four legs. Axis-aligned (a quarter turn swaps the
/// extents), so every test on it is exact arithmetic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Piece {
    /// Centre of the top (m).
    pub center: [f32; 2],
    /// Half extents of the top (m).
    pub half: [f32; 2],
    /// Leg radius (m).
    pub leg_radius: f32,
    /// Distance from the top's edges to the legs' centres (m).
    pub inset: f32,
}

impl Piece {
    /// A table: top 0.8-1.6 m by 0.6-0.9 m (either way round), legs of radius
    /// 0.015-0.03 m set 0.05-0.1 m in from the corners.
    pub(crate) fn table(rng: &mut SimRng, center: [f32; 2]) -> Self {
        let long = 0.5 * uniform_in(rng, 0.8, 1.6);
        let short = 0.5 * uniform_in(rng, 0.6, 0.9);
        let half = if chance(rng, 0.5) {
            [long, short]
        } else {
            [short, long]
        };
        Piece {
            center,
            half,
            leg_radius: uniform_in(rng, 0.015, 0.03),
            inset: uniform_in(rng, 0.05, 0.1),
        }
    }

    /// A chair: seat 0.4-0.5 m square, legs of radius 0.01-0.02 m set 0.03 m in.
    pub(crate) fn chair(rng: &mut SimRng, center: [f32; 2]) -> Self {
        let h = 0.5 * uniform_in(rng, 0.4, 0.5);
        Piece {
            center,
            half: [h, h],
            leg_radius: uniform_in(rng, 0.01, 0.02),
            inset: 0.03,
        }
    }

    /// The footprint of the top (m); the legs lie inside it.
    pub(crate) fn rect(&self) -> Rect {
        Rect::around(self.center, self.half)
    }

    /// Centres (m) of the four legs.
    pub(crate) fn legs(&self) -> [[f32; 2]; 4] {
        let [hx, hy] = [self.half[0] - self.inset, self.half[1] - self.inset];
        let [x, y] = self.center;
        [
            [x - hx, y - hy],
            [x + hx, y - hy],
            [x + hx, y + hy],
            [x - hx, y + hy],
        ]
    }

    /// Adds the top and the legs to `draft` (not the footprint).
    pub(crate) fn build(&self, draft: &mut Draft) {
        draft.axis_box(self.center, self.half, Layer::Tall);
        for c in self.legs() {
            draft.leg(c, self.leg_radius);
        }
    }
}

/// Up to `n` chairs drawn up to the sides of `table` (m), as at a real table:
/// each seat centred on a side that is long enough for it, reaching 0-0.25 m past
/// the table's edge, its legs clear of the table's legs.
pub(crate) fn chairs_at(rng: &mut SimRng, table: &Piece, n: usize) -> Vec<Piece> {
    // Sides as (axis of the normal, sign).
    let mut sides = [(0usize, -1.0f32), (0, 1.0), (1, -1.0), (1, 1.0)];
    for i in (1..sides.len()).rev() {
        sides.swap(i, crate::rng::index(rng, i + 1));
    }
    let mut out = Vec::new();
    for &(k, sign) in sides.iter().take(n) {
        let mut chair = Piece::chair(rng, table.center);
        let along = 1 - k;
        // Room along the side for the seat, clear of the table's corner legs by 4 cm.
        let room = table.half[along] - table.inset - chair.half[along] - 0.04;
        if room < 0.0 {
            continue;
        }
        let reach = uniform_in(rng, 0.0, 0.25);
        chair.center[k] = table.center[k] + sign * (table.half[k] + reach);
        chair.center[along] = table.center[along] + uniform_in(rng, -room, room);
        out.push(chair);
    }
    out
}

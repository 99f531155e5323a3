//! `hall`: a large hall with pillars (layer both).
//!
//! An 8-12 m × 6-9 m hall. Its pillars are all alike: square boxes of side
//! 0.2-0.6 m or circles of diameter 0.2-0.6 m; arranged as a grid (spacing 2-4 m
//! along each axis, probability 0.4), one or two rows along the hall (spacing
//! 2-4 m, probability 0.3), or 6-20 scattered; always at least [`GAP`] from each
//! other and from the walls.

use super::layout::{Draft, Rect, chance, count, point_in};
use crate::arena::{Layer, Shape};
use crate::rng::{SimRng, uniform, uniform_in};

/// Least gap (m) between pillars, and between a pillar and a wall.
const GAP: f32 = 1.2;
/// Draws per scattered pillar before it is left out.
const TRIES: usize = 50;

/// Draws a hall.
pub(crate) fn draw(rng: &mut SimRng) -> Draft {
    let (w, h) = (uniform_in(rng, 8.0, 12.0), uniform_in(rng, 6.0, 9.0));
    let hall = Rect {
        lo: [0.0, 0.0],
        hi: [w, h],
    };
    let round = chance(rng, 0.5);
    let size = uniform_in(rng, 0.2, 0.6);
    let m = GAP + 0.5 * size;
    let mut d = Draft::default();
    d.closed_walls(&[[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]);
    let pattern = uniform(rng);
    let centres = if pattern < 0.4 {
        let (sx, sy) = (uniform_in(rng, 2.0, 4.0), uniform_in(rng, 2.0, 4.0));
        let (px, py) = (evenly(w, m, sx), evenly(h, m, sy));
        py.iter()
            .flat_map(|&y| px.iter().map(move |&x| [x, y]))
            .collect()
    } else if pattern < 0.7 {
        let px = evenly(w, m, uniform_in(rng, 2.0, 4.0));
        let rows: &[f32] = if chance(rng, 0.5) {
            &[0.5]
        } else {
            &[1.0 / 3.0, 2.0 / 3.0]
        };
        rows.iter()
            .flat_map(|&f| px.iter().map(move |&x| [x, f * h]))
            .collect()
    } else {
        let n = count(rng, 6, 20);
        scattered(rng, &hall, n, size)
    };
    let mut placed = 0;
    for c in centres {
        let r = Rect::around(c, [0.5 * size; 2]);
        if r.inside(&hall, GAP - 1e-3) && d.fits(&r, GAP - 1e-3) {
            pillar(&mut d, c, size, round);
            d.footprints.push(r);
            placed += 1;
        }
    }
    d.region(Rect {
        lo: [0.3, 0.3],
        hi: [w - 0.3, h - 0.3],
    });
    let kind =
        ["grid", "rows", "scattered"][usize::from(pattern >= 0.4) + usize::from(pattern >= 0.7)];
    let shape = if round { "round" } else { "square" };
    d.summary = format!("{w:.2} m x {h:.2} m, {placed} {shape} pillars of {size:.2} m, {kind}");
    d
}

/// Positions `spacing` (m) apart over `0..len`, at least `margin` from both ends,
/// centred.
fn evenly(len: f32, margin: f32, spacing: f32) -> Vec<f32> {
    let room = len - 2.0 * margin;
    if room < 0.0 {
        return Vec::new();
    }
    let n = (room / spacing) as usize + 1;
    let first = 0.5 * (len - (n - 1) as f32 * spacing);
    (0..n).map(|k| first + k as f32 * spacing).collect()
}

/// Up to `n` centres (m) drawn uniformly, each pillar [`GAP`] clear of the others.
fn scattered(rng: &mut SimRng, hall: &Rect, n: usize, size: f32) -> Vec<[f32; 2]> {
    let mut taken = Draft::default();
    let mut out = Vec::new();
    for _ in 0..n {
        for _ in 0..TRIES {
            let c = point_in(rng, hall, [GAP + 0.5 * size; 2]);
            let r = Rect::around(c, [0.5 * size; 2]);
            if taken.fits(&r, GAP) {
                taken.footprints.push(r);
                out.push(c);
                break;
            }
        }
    }
    out
}

/// A pillar at `c` (m): a circle of diameter `size` or a square of side `size`.
fn pillar(d: &mut Draft, c: [f32; 2], size: f32, round: bool) {
    if round {
        let shape = Shape::Circle {
            center: c,
            radius: 0.5 * size,
        };
        d.push(shape, Layer::Both);
    } else {
        d.axis_box(c, [0.5 * size; 2], Layer::Both);
    }
}

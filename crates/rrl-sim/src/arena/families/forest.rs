//! `forest`: a floor with a forest of thin legs, most far enough apart for the car.
//!
//! A 5-9 m × 4-7 m floor; first 0-4 pieces of furniture (a table or a chair, a
//! tall top on four legs, at least the leg spacing from each other and 0.6 m from
//! the walls), then single legs of radius 0.01-0.03 m (stools, stands, cables'
//! posts), 0.8-1.6 per m² wanted, each at least the spacing (0.5-0.8 m edge to edge,
//! drawn per arena)
//! from every other leg or piece and 0.3 m from the walls.

use super::furniture::Piece;
use super::layout::{Draft, Rect, chance, count, point_in};
use crate::rng::{SimRng, uniform_in};

/// Least gap (m) between a piece of furniture and a wall.
const WALL_GAP: f32 = 0.6;
/// Draws per leg or piece before it is left out.
const TRIES: usize = 60;

/// Draws a forest.
pub(crate) fn draw(rng: &mut SimRng) -> Draft {
    let (w, h) = (uniform_in(rng, 5.0, 9.0), uniform_in(rng, 4.0, 7.0));
    let floor = Rect {
        lo: [0.0, 0.0],
        hi: [w, h],
    };
    let spacing = uniform_in(rng, 0.5, 0.8);
    let density = uniform_in(rng, 0.8, 1.6);
    let mut d = Draft::default();
    d.closed_walls(&[[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]);
    let mut pieces = 0;
    for _ in 0..count(rng, 0, 4) {
        for _ in 0..TRIES {
            let at = point_in(rng, &floor, [1.5, 1.5]);
            let piece = if chance(rng, 0.5) {
                Piece::table(rng, at)
            } else {
                Piece::chair(rng, at)
            };
            let r = piece.rect();
            if r.inside(&floor, WALL_GAP) && d.fits(&r, spacing) {
                piece.build(&mut d);
                d.footprints.push(r);
                pieces += 1;
                break;
            }
        }
    }
    let target = (density * w * h) as usize;
    let mut legs = 0;
    for _ in 0..target {
        for _ in 0..TRIES {
            let radius = uniform_in(rng, 0.01, 0.03);
            let c = point_in(rng, &floor, [0.3; 2]);
            let r = Rect::around(c, [radius; 2]);
            if d.fits(&r, spacing) {
                d.leg(c, radius);
                d.footprints.push(r);
                legs += 1;
                break;
            }
        }
    }
    d.region(Rect {
        lo: [0.3, 0.3],
        hi: [w - 0.3, h - 0.3],
    });
    d.summary = format!(
        "{w:.2} m x {h:.2} m, {legs} legs at least {spacing:.2} m apart, {pieces} tables/chairs"
    );
    d
}

//! `furnished`: a room of the paper's size with furniture a real room has.
//!
//! A 5-8 m × 3.5-6 m room; 1-4 cabinets against the walls (layer both); with
//! probability 0.6 a short interior wall from a wall; 1-2 tables with 0-4 chairs
//! drawn up to them; 0-2 more chairs; 0-3 low boxes (floor). See the family table
//! in the parent module for the sizes.

use super::furniture::{Piece, chairs_at};
use super::layout::{Draft, Rect, chance, count, point_in};
use crate::arena::Layer;
use crate::rng::{SimRng, index, uniform_in};

/// Least gap (m) between floor-level obstacles, and from a free-standing one to a wall.
const GAP: f32 = 0.6;
/// Placement draws per item before it is left out.
const TRIES: usize = 50;

/// Draws a furnished room.
pub(crate) fn draw(rng: &mut SimRng) -> Draft {
    let (w, h) = (uniform_in(rng, 5.0, 8.0), uniform_in(rng, 3.5, 6.0));
    let room = Rect {
        lo: [0.0, 0.0],
        hi: [w, h],
    };
    let mut d = Draft::default();
    d.closed_walls(&[[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]);
    let cabinets = (0..count(rng, 1, 4))
        .filter(|_| cabinet(rng, &mut d, &room))
        .count();
    let wall = chance(rng, 0.6) && interior_wall(rng, &mut d, &room);
    let (mut tables, mut chairs) = (0, 0);
    for _ in 0..count(rng, 1, 2) {
        if let Some(n) = table_group(rng, &mut d, &room) {
            tables += 1;
            chairs += n;
        }
    }
    for _ in 0..count(rng, 0, 2) {
        chairs += usize::from(free_piece(rng, &mut d, &room, Piece::chair));
    }
    let boxes = (0..count(rng, 0, 3))
        .filter(|_| low_box(rng, &mut d, &room))
        .count();
    d.region(Rect {
        lo: [0.3, 0.3],
        hi: [w - 0.3, h - 0.3],
    });
    d.summary = format!(
        "{w:.2} m x {h:.2} m, {cabinets} cabinets, {} interior wall, {tables} tables, \
         {chairs} chairs, {boxes} low boxes",
        usize::from(wall)
    );
    d
}

/// A cabinet against a random wall: in a corner, or at least [`GAP`] from it.
fn cabinet(rng: &mut SimRng, d: &mut Draft, room: &Rect) -> bool {
    for _ in 0..TRIES {
        let depth = uniform_in(rng, 0.35, 0.6);
        let len = uniform_in(rng, 0.6, 1.8);
        let side = index(rng, 4);
        let (along, across) = if side < 2 { (0, 1) } else { (1, 0) };
        let wall_len = room.hi[along];
        if len + 2.0 * GAP > wall_len {
            continue;
        }
        let start = match index(rng, 3) {
            0 => 0.0,
            1 => wall_len - len,
            _ => uniform_in(rng, GAP, wall_len - len - GAP),
        };
        let mut r = Rect {
            lo: [0.0; 2],
            hi: [0.0; 2],
        };
        r.lo[along] = start;
        r.hi[along] = start + len;
        let far = side % 2 == 1;
        r.lo[across] = if far { room.hi[across] - depth } else { 0.0 };
        r.hi[across] = r.lo[across] + depth;
        if d.fits(&r, GAP) {
            add_box(d, r, Layer::Both);
            return true;
        }
    }
    false
}

/// A wall segment from a wall into the room, 0.8-2 m long, leaving at least 1.6 m.
fn interior_wall(rng: &mut SimRng, d: &mut Draft, room: &Rect) -> bool {
    for _ in 0..TRIES {
        let side = index(rng, 4);
        let (along, across) = if side < 2 { (0, 1) } else { (1, 0) };
        let depth = room.hi[across];
        let len = uniform_in(rng, 0.8, 2.0);
        if len > depth - 1.6 {
            continue;
        }
        let at = uniform_in(rng, 1.0, room.hi[along] - 1.0);
        let from = if side % 2 == 1 { depth } else { 0.0 };
        let to = if side % 2 == 1 { depth - len } else { len };
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        (a[along], a[across], b[along], b[across]) = (at, from, at, to);
        let r = Rect {
            lo: [a[0].min(b[0]), a[1].min(b[1])],
            hi: [a[0].max(b[0]), a[1].max(b[1])],
        };
        if d.fits(&r, GAP) {
            d.wall(a, b);
            d.footprints.push(r);
            return true;
        }
    }
    false
}

/// A table with chairs drawn up to it; the number of chairs, or None when it does not fit.
fn table_group(rng: &mut SimRng, d: &mut Draft, room: &Rect) -> Option<usize> {
    for _ in 0..TRIES {
        let table = Piece::table(rng, [0.0, 0.0]);
        let n = count(rng, 0, 4);
        let chairs = chairs_at(rng, &table, n);
        let group = chairs.iter().fold(table.rect(), |r, c| r.union(&c.rect()));
        let half = [
            0.5 * (group.hi[0] - group.lo[0]),
            0.5 * (group.hi[1] - group.lo[1]),
        ];
        let at = point_in(rng, room, [GAP + half[0], GAP + half[1]]);
        let shift = [
            at[0] - 0.5 * (group.lo[0] + group.hi[0]),
            at[1] - 0.5 * (group.lo[1] + group.hi[1]),
        ];
        let moved = |p: &Piece| Piece {
            center: [p.center[0] + shift[0], p.center[1] + shift[1]],
            ..*p
        };
        let footprint = Rect::around(at, half);
        if footprint.inside(room, GAP) && d.fits(&footprint, GAP) {
            moved(&table).build(d);
            for c in &chairs {
                moved(c).build(d);
            }
            d.footprints.push(footprint);
            return Some(chairs.len());
        }
    }
    None
}

/// A free-standing piece of furniture made by `make` at a point; false when it does not fit.
fn free_piece(
    rng: &mut SimRng,
    d: &mut Draft,
    room: &Rect,
    make: fn(&mut SimRng, [f32; 2]) -> Piece,
) -> bool {
    for _ in 0..TRIES {
        let mut piece = make(rng, [0.0, 0.0]);
        piece.center = point_in(rng, room, [GAP + piece.half[0], GAP + piece.half[1]]);
        let r = piece.rect();
        if r.inside(room, GAP) && d.fits(&r, GAP) {
            piece.build(d);
            d.footprints.push(r);
            return true;
        }
    }
    false
}

/// A low box (floor), sides 0.2-0.6 m, at least [`GAP`] from everything.
fn low_box(rng: &mut SimRng, d: &mut Draft, room: &Rect) -> bool {
    for _ in 0..TRIES {
        let half = [
            0.5 * uniform_in(rng, 0.2, 0.6),
            0.5 * uniform_in(rng, 0.2, 0.6),
        ];
        let c = point_in(rng, room, [GAP + half[0], GAP + half[1]]);
        let r = Rect::around(c, half);
        if r.inside(room, GAP) && d.fits(&r, GAP) {
            add_box(d, r, Layer::Floor);
            return true;
        }
    }
    false
}

/// An axis-aligned box filling `r` on `layer`, with its footprint.
pub(crate) fn add_box(d: &mut Draft, r: Rect, layer: Layer) {
    let c = [0.5 * (r.lo[0] + r.hi[0]), 0.5 * (r.lo[1] + r.hi[1])];
    let h = [0.5 * (r.hi[0] - r.lo[0]), 0.5 * (r.hi[1] - r.lo[1])];
    d.axis_box(c, h, layer);
    d.footprints.push(r);
}

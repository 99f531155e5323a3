//! `maze`: a floor cut by interior walls into a grid of rooms joined by doors.
//!
//! A 6-10 m × 5-8 m floor; `cols = clamp(floor(w / 2), 2, 4)` by
//! `rows = clamp(floor(h / 2), 2, 3)` rooms, their dividing lines moved by up to
//! ±0.15 m (rooms 1.7-3.2 m across). A random spanning tree of the rooms (a
//! depth-first walk) opens one wall per tree edge, and every other interior wall
//! opens with probability 0.1 (loops). An open wall has a door 1.3-2 m wide, or,
//! with probability 0.15 or when less than 0.4 m of wall would be left, is
//! removed whole. Wall pieces shorter than 0.2 m are dropped (the door widens).

use super::layout::{Draft, Rect, chance};
use crate::rng::{SimRng, index, uniform_in};

/// Narrowest door (m): the car's turning circle is 1.28 m across.
const DOOR_MIN: f32 = 1.3;
/// Widest door (m).
const DOOR_MAX: f32 = 2.0;

/// Draws a maze.
pub(crate) fn draw(rng: &mut SimRng) -> Draft {
    let (w, h) = (uniform_in(rng, 6.0, 10.0), uniform_in(rng, 5.0, 8.0));
    let cols = ((w / 2.0) as usize).clamp(2, 4);
    let rows = ((h / 2.0) as usize).clamp(2, 3);
    let xs = lines(rng, w, cols);
    let ys = lines(rng, h, rows);
    let (east, north) = openings(rng, cols, rows);
    let mut d = Draft::default();
    d.closed_walls(&[[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]);
    let mut doors = 0;
    for j in 0..rows {
        for i in 0..cols {
            let c = j * cols + i;
            if i + 1 < cols {
                let (x, y0, y1) = (xs[i + 1], ys[j], ys[j + 1]);
                doors += usize::from(east[c]);
                divide(rng, &mut d, east[c], [y0, y1], |t| [x, t]);
            }
            if j + 1 < rows {
                let (y, x0, x1) = (ys[j + 1], xs[i], xs[i + 1]);
                doors += usize::from(north[c]);
                divide(rng, &mut d, north[c], [x0, x1], |t| [t, y]);
            }
        }
    }
    d.region(Rect {
        lo: [0.3, 0.3],
        hi: [w - 0.3, h - 0.3],
    });
    d.summary = format!("{w:.2} m x {h:.2} m, {cols} x {rows} rooms, {doors} openings");
    d
}

/// The `n + 1` dividing lines of `0..len` into `n` parts, inner ones moved ±0.15 m.
fn lines(rng: &mut SimRng, len: f32, n: usize) -> Vec<f32> {
    (0..=n)
        .map(|k| {
            let at = len * k as f32 / n as f32;
            if k == 0 || k == n {
                at
            } else {
                at + uniform_in(rng, -0.15, 0.15)
            }
        })
        .collect()
}

/// Which walls are open: east of room `c` (to `c + 1`) and north (to `c + cols`).
fn openings(rng: &mut SimRng, cols: usize, rows: usize) -> (Vec<bool>, Vec<bool>) {
    let n = cols * rows;
    let (mut east, mut north) = (vec![false; n], vec![false; n]);
    let mut seen = vec![false; n];
    let mut stack = vec![index(rng, n)];
    seen[stack[0]] = true;
    while let Some(&c) = stack.last() {
        let (i, j) = (c % cols, c / cols);
        let mut next = Vec::new();
        if i + 1 < cols && !seen[c + 1] {
            next.push(c + 1);
        }
        if i > 0 && !seen[c - 1] {
            next.push(c - 1);
        }
        if j + 1 < rows && !seen[c + cols] {
            next.push(c + cols);
        }
        if j > 0 && !seen[c - cols] {
            next.push(c - cols);
        }
        if next.is_empty() {
            stack.pop();
            continue;
        }
        let to = next[index(rng, next.len())];
        let (lo, hi) = (c.min(to), c.max(to));
        if hi == lo + 1 {
            east[lo] = true;
        } else {
            north[lo] = true;
        }
        seen[to] = true;
        stack.push(to);
    }
    for open in east.iter_mut().chain(north.iter_mut()) {
        *open = *open || chance(rng, 0.1);
    }
    (east, north)
}

/// The wall over `span` (m, along the line `at(t)`): whole, or with a door when `open`.
fn divide(
    rng: &mut SimRng,
    d: &mut Draft,
    open: bool,
    span: [f32; 2],
    at: impl Fn(f32) -> [f32; 2],
) {
    let [t0, t1] = span;
    if !open {
        d.wall(at(t0), at(t1));
        return;
    }
    let len = t1 - t0;
    let door = uniform_in(rng, DOOR_MIN, DOOR_MAX.min(len));
    let whole = chance(rng, 0.15);
    if whole || len - door < 0.4 {
        return;
    }
    let s = uniform_in(rng, t0, t1 - door);
    for (a, b) in [(t0, s), (s + door, t1)] {
        if b - a >= 0.2 {
            d.wall(at(a), at(b));
        }
    }
}

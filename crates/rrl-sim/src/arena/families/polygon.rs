//! `polygon`: non-rectangular rooms.
//!
//! With probability 0.8 a room of blocks on a 3 × 3 grid (column widths and row
//! heights 1.6-3 m each), its walls along the boundary of the blocks' union: an
//! L (the square without one or four corner blocks), a T, a U, or an irregular
//! shape (the square without 2-3 blocks other than the centre, still connected
//! and not a rectangle); turned and mirrored at random. Each block gets a start
//! region, 0.3 m in from its walls, and 0-2 low boxes (sides 0.2-0.6 m) stand
//! at least 0.6 m from the walls. Otherwise a star-shaped concave polygon: 7-11
//! corners around a centre, each at 2-4.5 m and 0.7-1.4 times the previous
//! corner's distance, with one start region, the square inscribed in the largest
//! disc about the centre that the walls leave free, 0.3 m in.

use super::furnished::add_box;
use super::layout::{Draft, Rect, count, point_in};
use crate::arena::Layer;
use crate::arena::crossing::distance2_to_segment;
use crate::rng::{SimRng, index, uniform, uniform_in};

/// Least gap (m) between a low box and a wall or another box.
const GAP: f32 = 0.6;

/// Blocks of each shape on the 3 × 3 grid, as (column, row), before the turn.
const SHAPES: [(&str, &[(usize, usize)]); 4] = [
    (
        "L",
        &[
            (0, 0),
            (1, 0),
            (2, 0),
            (0, 1),
            (1, 1),
            (2, 1),
            (0, 2),
            (1, 2),
        ],
    ),
    ("L", &[(0, 0), (1, 0), (2, 0), (0, 1), (0, 2)]),
    ("T", &[(0, 2), (1, 2), (2, 2), (1, 1), (1, 0)]),
    (
        "U",
        &[(0, 0), (1, 0), (2, 0), (0, 1), (2, 1), (0, 2), (2, 2)],
    ),
];

/// Draws a non-rectangular room.
pub(crate) fn draw(rng: &mut SimRng) -> Draft {
    if uniform(rng) < 0.8 {
        blocks(rng)
    } else {
        star(rng)
    }
}

fn blocks(rng: &mut SimRng) -> Draft {
    let pick = index(rng, SHAPES.len() + 1);
    let (name, mut mask) = match SHAPES.get(pick) {
        Some(&(name, cells)) => (name, cells_mask(cells)),
        None => ("irregular", irregular(rng)),
    };
    mask = turn(mask, index(rng, 8));
    let xs = edges(rng);
    let ys = edges(rng);
    let block = |i: usize, j: usize| Rect {
        lo: [xs[i], ys[j]],
        hi: [xs[i + 1], ys[j + 1]],
    };
    let on = |i: isize, j: isize| {
        (0..3).contains(&i) && (0..3).contains(&j) && mask[j as usize * 3 + i as usize]
    };
    let mut d = Draft::default();
    for j in 0..3 {
        for i in 0..3 {
            if !mask[j * 3 + i] {
                continue;
            }
            let b = block(i, j);
            let (ii, jj) = (i as isize, j as isize);
            let sides = [
                (on(ii, jj - 1), [b.lo[0], b.lo[1]], [b.hi[0], b.lo[1]]),
                (on(ii + 1, jj), [b.hi[0], b.lo[1]], [b.hi[0], b.hi[1]]),
                (on(ii, jj + 1), [b.hi[0], b.hi[1]], [b.lo[0], b.hi[1]]),
                (on(ii - 1, jj), [b.lo[0], b.hi[1]], [b.lo[0], b.lo[1]]),
            ];
            for (open, a, e) in sides {
                if !open {
                    d.wall(a, e);
                    // A wall's footprint keeps the boxes GAP away from it.
                    d.footprints.push(Rect {
                        lo: [a[0].min(e[0]), a[1].min(e[1])],
                        hi: [a[0].max(e[0]), a[1].max(e[1])],
                    });
                }
            }
            // 0.3 m in from a wall, up to the side where the next block continues.
            let inset = |open: bool| if open { 0.0 } else { 0.3 };
            d.region(Rect {
                lo: [b.lo[0] + inset(sides[3].0), b.lo[1] + inset(sides[0].0)],
                hi: [b.hi[0] - inset(sides[1].0), b.hi[1] - inset(sides[2].0)],
            });
        }
    }
    let chosen: Vec<(usize, usize)> = (0..9)
        .filter(|&c| mask[c])
        .map(|c| (c % 3, c / 3))
        .collect();
    let mut boxes = 0;
    for _ in 0..count(rng, 0, 2) {
        let (i, j) = chosen[index(rng, chosen.len())];
        let b = block(i, j);
        let half = [
            0.5 * uniform_in(rng, 0.2, 0.6),
            0.5 * uniform_in(rng, 0.2, 0.6),
        ];
        let r = Rect::around(point_in(rng, &b, half), half);
        if d.fits(&r, GAP) {
            add_box(&mut d, r, Layer::Floor);
            boxes += 1;
        }
    }
    let (w, h) = (xs[3], ys[3]);
    d.summary = format!(
        "{name}-shaped, {} blocks in {w:.2} m x {h:.2} m, {boxes} low boxes",
        chosen.len()
    );
    d
}

fn cells_mask(cells: &[(usize, usize)]) -> [bool; 9] {
    let mut m = [false; 9];
    for &(i, j) in cells {
        m[j * 3 + i] = true;
    }
    m
}

/// The 3 × 3 square without 2-3 blocks other than the centre, connected and not a rectangle.
fn irregular(rng: &mut SimRng) -> [bool; 9] {
    for _ in 0..100 {
        let mut m = [true; 9];
        for _ in 0..count(rng, 2, 3) {
            let mut c = index(rng, 8);
            if c >= 4 {
                c += 1; // skip the centre
            }
            m[c] = false;
        }
        if connected(&m) && !rectangle(&m) {
            return m;
        }
    }
    cells_mask(SHAPES[0].1) // (never reached in practice: most draws pass)
}

fn connected(m: &[bool; 9]) -> bool {
    let Some(first) = (0..9).find(|&c| m[c]) else {
        return false;
    };
    let mut seen = [false; 9];
    let mut stack = vec![first];
    seen[first] = true;
    while let Some(c) = stack.pop() {
        let (i, j) = (c % 3, c / 3);
        let near = [
            (i + 1 < 3).then(|| c + 1),
            (i > 0).then(|| c - 1),
            (j + 1 < 3).then(|| c + 3),
            (j > 0).then(|| c - 3),
        ];
        for n in near.into_iter().flatten() {
            if m[n] && !seen[n] {
                seen[n] = true;
                stack.push(n);
            }
        }
    }
    (0..9).all(|c| !m[c] || seen[c])
}

fn rectangle(m: &[bool; 9]) -> bool {
    let on: Vec<usize> = (0..9).filter(|&c| m[c]).collect();
    let (i0, i1) = (
        on.iter().map(|c| c % 3).min(),
        on.iter().map(|c| c % 3).max(),
    );
    let (j0, j1) = (
        on.iter().map(|c| c / 3).min(),
        on.iter().map(|c| c / 3).max(),
    );
    match (i0, i1, j0, j1) {
        (Some(i0), Some(i1), Some(j0), Some(j1)) => (i1 - i0 + 1) * (j1 - j0 + 1) == on.len(),
        _ => true,
    }
}

/// `m` under symmetry `k` of the square (0-3 quarter turns, then a mirror for k >= 4).
fn turn(m: [bool; 9], k: usize) -> [bool; 9] {
    let mut out = [false; 9];
    for j in 0..3 {
        for i in 0..3 {
            let (mut a, mut b) = (i, j);
            for _ in 0..k % 4 {
                (a, b) = (2 - b, a);
            }
            if k >= 4 {
                a = 2 - a;
            }
            out[b * 3 + a] = m[j * 3 + i];
        }
    }
    out
}

/// Grid lines 0, c0, c0 + c1, c0 + c1 + c2 with parts of 1.6-3 m.
fn edges(rng: &mut SimRng) -> [f32; 4] {
    let mut e = [0.0; 4];
    for k in 1..4 {
        e[k] = e[k - 1] + uniform_in(rng, 1.6, 3.0);
    }
    e
}

fn star(rng: &mut SimRng) -> Draft {
    let n = count(rng, 7, 11);
    let c = [4.5f32, 4.5];
    let mut r = uniform_in(rng, 2.5, 4.0);
    let mut points = Vec::with_capacity(n);
    for k in 0..n {
        let a = (k as f32 + uniform_in(rng, -0.3, 0.3)) * core::f32::consts::TAU / n as f32;
        points.push([c[0] + r * libm::cosf(a), c[1] + r * libm::sinf(a)]);
        r = (r * uniform_in(rng, 0.7, 1.4)).clamp(2.0, 4.5);
    }
    let mut d = Draft::default();
    d.closed_walls(&points);
    let inner = (0..n)
        .map(|k| distance2_to_segment(c, points[k], points[(k + 1) % n]))
        .fold(f32::INFINITY, f32::min)
        .sqrt();
    let half = (inner * core::f32::consts::FRAC_1_SQRT_2 - 0.3).max(0.1);
    d.region(Rect::around(c, [half, half]));
    d.summary = format!("star-shaped, {n} corners, {inner:.2} m clear about the centre");
    d
}

//! Whether a straight segment between two points meets an obstacle's shape.
//!
//! Used by the free-cell flood fill ([`crate::CellGrid`]): a move between two
//! neighbouring cell centres is allowed only when the segment between them meets
//! no floor obstacle. Touching counts as meeting, so that a flood cannot slip
//! through the shared end point of two wall segments. Only `+ - * /` and
//! comparisons are used for segments, axis-aligned boxes and circles (exact IEEE
//! arithmetic, the same on every platform); a rotated box also takes the sine and
//! cosine of its rotation, as [`Shape::contains`] does.

use crate::arena::Shape;

/// True when the segment from `p` to `q` (m) meets `shape` (touching included).
pub(crate) fn segment_meets(shape: &Shape, p: [f32; 2], q: [f32; 2]) -> bool {
    match *shape {
        Shape::Segment { a, b } => segments_meet(p, q, a, b),
        Shape::Box {
            center,
            half_extents,
            rotation,
        } => {
            let (s, c) = if rotation == 0.0 {
                (0.0, 1.0)
            } else {
                rotation.sin_cos()
            };
            let local = |v: [f32; 2]| {
                let (dx, dy) = (v[0] - center[0], v[1] - center[1]);
                [c * dx + s * dy, -s * dx + c * dy]
            };
            segment_meets_aabb(local(p), local(q), half_extents)
        }
        Shape::Circle { center, radius } => distance2_to_segment(center, p, q) <= radius * radius,
    }
}

/// The sign of the cross product `(b - a) x (c - a)`: +1 left turn, -1 right, 0 colinear.
fn orient(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> i8 {
    let v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if v > 0.0 {
        1
    } else if v < 0.0 {
        -1
    } else {
        0
    }
}

/// True when `c` lies in the axis-aligned bounding box of `a`-`b` (for colinear points).
fn within(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> bool {
    c[0] >= a[0].min(b[0])
        && c[0] <= a[0].max(b[0])
        && c[1] >= a[1].min(b[1])
        && c[1] <= a[1].max(b[1])
}

/// True when segments `p`-`q` and `a`-`b` share a point (end points and overlaps included).
pub(crate) fn segments_meet(p: [f32; 2], q: [f32; 2], a: [f32; 2], b: [f32; 2]) -> bool {
    let (o1, o2) = (orient(p, q, a), orient(p, q, b));
    let (o3, o4) = (orient(a, b, p), orient(a, b, q));
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return true;
    }
    (o1 == 0 && within(p, q, a))
        || (o2 == 0 && within(p, q, b))
        || (o3 == 0 && within(a, b, p))
        || (o4 == 0 && within(a, b, q))
}

/// True when the segment `p`-`q` meets the box `|x| <= h[0], |y| <= h[1]` (slab clipping).
fn segment_meets_aabb(p: [f32; 2], q: [f32; 2], h: [f32; 2]) -> bool {
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for k in 0..2 {
        let d = q[k] - p[k];
        if d == 0.0 {
            if p[k].abs() > h[k] {
                return false;
            }
            continue;
        }
        let (mut lo, mut hi) = ((-h[k] - p[k]) / d, (h[k] - p[k]) / d);
        if lo > hi {
            core::mem::swap(&mut lo, &mut hi);
        }
        t0 = t0.max(lo);
        t1 = t1.min(hi);
        if t0 > t1 {
            return false;
        }
    }
    true
}

/// Squared distance (m²) from `c` to the segment `p`-`q`.
pub(crate) fn distance2_to_segment(c: [f32; 2], p: [f32; 2], q: [f32; 2]) -> f32 {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((c[0] - p[0]) * dx + (c[1] - p[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (p[0] + t * dx - c[0], p[1] + t * dy - c[1]);
    ex * ex + ey * ey
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_and_touching_segments_meet() {
        assert!(segments_meet(
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, -1.0],
            [1.0, 1.0]
        ));
        // touching at an end point counts
        assert!(segments_meet(
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.0],
            [1.0, 1.0]
        ));
        assert!(!segments_meet(
            [0.0, 0.0],
            [2.0, 0.0],
            [1.0, 0.1],
            [1.0, 1.0]
        ));
        // colinear overlap and colinear apart
        assert!(segments_meet(
            [0.0, 0.0],
            [2.0, 0.0],
            [1.5, 0.0],
            [3.0, 0.0]
        ));
        assert!(!segments_meet(
            [0.0, 0.0],
            [1.0, 0.0],
            [1.5, 0.0],
            [3.0, 0.0]
        ));
    }

    #[test]
    fn boxes_and_circles_meet_segments_through_them() {
        let b = Shape::Box {
            center: [1.0, 1.0],
            half_extents: [0.5, 0.25],
            rotation: 0.0,
        };
        assert!(segment_meets(&b, [0.0, 1.0], [2.0, 1.0]));
        assert!(segment_meets(&b, [1.0, 0.0], [1.0, 2.0]));
        assert!(!segment_meets(&b, [0.0, 1.3], [2.0, 1.3]));
        assert!(!segment_meets(&b, [0.0, 0.0], [0.4, 1.0]));
        let c = Shape::Circle {
            center: [1.0, 0.0],
            radius: 0.02,
        };
        assert!(segment_meets(&c, [0.0, 0.01], [2.0, 0.01]));
        assert!(!segment_meets(&c, [0.0, 0.03], [2.0, 0.03]));
        assert!(!segment_meets(&c, [1.1, 0.0], [2.0, 0.0]));
    }
}

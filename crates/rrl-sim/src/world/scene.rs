//! The static scene: the arena's obstacles as parry (rapier2d) shapes with
//! precomputed bounds, and the queries the car and sonars make against them.
//!
//! The scene is a handful of static colliders, so it queries them directly
//! (rapier's `parry` re-export: ray casts, linear and non-linear shape casts,
//! contacts) after an AABB cull, rather than through a broad phase.

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::parry::math::{Pose, Vector};
use rapier2d::parry::query::{
    self, ClosestPoints, DefaultQueryDispatcher, NonlinearRigidMotion, QueryDispatcher, Ray,
    RayCast, RayIntersection, ShapeCastOptions,
};
use rapier2d::parry::shape::{Ball, Cuboid, Segment, Shape as ParryShape};

use crate::arena::{Arena, Layer, Shape};
use crate::config::SonarLayer;

/// One concrete parry shape (typed, so ray casts are not dispatched dynamically).
#[derive(Clone, Debug)]
enum Geom {
    Segment(Segment),
    Cuboid(Cuboid),
    Ball(Ball),
}

impl Geom {
    fn shape(&self) -> &dyn ParryShape {
        match self {
            Geom::Segment(s) => s,
            Geom::Cuboid(c) => c,
            Geom::Ball(b) => b,
        }
    }

    fn cast_ray(&self, pose: &Pose, ray: &Ray, max: f32) -> Option<RayIntersection> {
        match self {
            Geom::Segment(s) => s.cast_ray_and_get_normal(pose, ray, max, true),
            Geom::Cuboid(c) => c.cast_ray_and_get_normal(pose, ray, max, true),
            Geom::Ball(b) => b.cast_ray_and_get_normal(pose, ray, max, true),
        }
    }
}

/// A static collider: shape, pose, world AABB, layer mask, echo width (m).
#[derive(Clone, Debug)]
struct Body {
    geom: Geom,
    pose: Pose,
    aabb: Aabb,
    echo_width: f32,
}

/// The first surface a ray meets.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RayHit {
    /// Distance along the (unit) ray (m).
    pub toi: f32,
    /// |cos| of the angle between the ray and the surface normal (1 = head on).
    pub cos_incidence: f32,
    /// Acoustic width of the obstacle hit (m).
    pub echo_width: f32,
}

/// Where a shape cast first touched an obstacle.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CastHit {
    /// Time of first contact (s into the sub-motion).
    pub toi: f32,
    /// The contact point on the car, in the car frame (m).
    pub point: Vector,
    /// Unit normal of the contact in the world frame, pointing from the obstacle
    /// towards the car (zero when the cast started in contact and parry gives none).
    pub normal: Vector,
}

/// How the car moves during one sub-motion.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Motion {
    /// Translation at this world velocity (m/s).
    Straight(Vector),
    /// Rigid rotation about a centre (car-local point) at this rate (rad/s).
    Arc(NonlinearRigidMotion),
}

/// The static colliders, split by layer.
#[derive(Clone, Debug)]
pub(crate) struct Scene {
    bodies: Vec<Body>,
    floor: Vec<usize>,
    tall: Vec<usize>,
}

impl Scene {
    /// Builds the colliders of an arena.
    pub(crate) fn new(arena: &Arena) -> Self {
        let mut scene = Scene {
            bodies: Vec::new(),
            floor: Vec::new(),
            tall: Vec::new(),
        };
        for o in &arena.obstacles {
            let (geom, pose) = match o.shape {
                Shape::Segment { a, b } => (
                    Geom::Segment(Segment::new(Vector::from(a), Vector::from(b))),
                    Pose::identity(),
                ),
                Shape::Box {
                    center,
                    half_extents,
                    rotation,
                } => (
                    Geom::Cuboid(Cuboid::new(Vector::from(half_extents))),
                    Pose::new(Vector::from(center), rotation),
                ),
                Shape::Circle { center, radius } => (
                    Geom::Ball(Ball::new(radius)),
                    Pose::from_translation(Vector::from(center)),
                ),
            };
            let aabb = geom.shape().compute_aabb(&pose);
            let i = scene.bodies.len();
            scene.bodies.push(Body {
                geom,
                pose,
                aabb,
                echo_width: o.shape.echo_width(),
            });
            if o.layer.mask() & Layer::FLOOR_BIT != 0 {
                scene.floor.push(i);
            }
            if o.layer.mask() & Layer::TALL_BIT != 0 {
                scene.tall.push(i);
            }
        }
        scene
    }

    /// The first obstacle of `layer` along `ray` (unit direction) within `max` m.
    pub(crate) fn cast_ray(&self, layer: SonarLayer, ray: &Ray, max: f32) -> Option<RayHit> {
        let list = match layer {
            SonarLayer::Floor => &self.floor,
            SonarLayer::Tall => &self.tall,
        };
        let mut best = max;
        let mut hit = None;
        for &i in list {
            let b = &self.bodies[i];
            if b.aabb.cast_local_ray(ray, best, true).is_none() {
                continue;
            }
            if let Some(h) = b.geom.cast_ray(&b.pose, ray, best)
                && h.time_of_impact <= best
            {
                best = h.time_of_impact;
                let cos_incidence = ray.dir.dot(h.normal).abs();
                hit = Some(RayHit {
                    toi: h.time_of_impact,
                    cos_incidence,
                    echo_width: b.echo_width,
                });
            }
        }
        hit
    }

    /// Earliest time (s, in `[0, t_end]`) at which the car cuboid, starting at
    /// `start` and moving by `motion`, touches a floor obstacle whose AABB meets
    /// `swept`; with the contact point and normal.
    pub(crate) fn cast_car(
        &self,
        car: &Cuboid,
        start: &Pose,
        motion: &Motion,
        t_end: f32,
        swept: &Aabb,
    ) -> Option<CastHit> {
        let mut best: Option<CastHit> = None;
        for &i in &self.floor {
            let b = &self.bodies[i];
            if !b.aabb.intersects(swept) {
                continue;
            }
            let limit = best.map_or(t_end, |h| h.toi);
            let hit = match motion {
                Motion::Straight(vel) => {
                    let options = ShapeCastOptions {
                        max_time_of_impact: limit,
                        target_distance: 0.0,
                        stop_at_penetration: false,
                        compute_impact_geometry_on_penetration: true,
                    };
                    query::cast_shapes(
                        start,
                        *vel,
                        car,
                        &b.pose,
                        Vector::ZERO,
                        b.geom.shape(),
                        options,
                    )
                }
                Motion::Arc(m) => {
                    let fixed = NonlinearRigidMotion::constant_position(b.pose);
                    query::cast_shapes_nonlinear(m, car, &fixed, b.geom.shape(), 0.0, limit, false)
                }
            };
            if let Ok(Some(h)) = hit
                && h.time_of_impact <= limit
            {
                // normal1 is the car's outward normal in the car frame at the contact.
                let rotation = match motion {
                    Motion::Straight(_) => start.rotation,
                    Motion::Arc(m) => m.position_at_time(h.time_of_impact).rotation,
                };
                let n = -(rotation * h.normal1);
                let normal = if n.length() > 0.5 {
                    n.normalize()
                } else {
                    Vector::ZERO
                };
                best = Some(CastHit {
                    toi: h.time_of_impact,
                    point: h.witness1,
                    normal,
                });
            }
        }
        best
    }

    /// The nearest floor obstacle within `margin` m of the car at `pose`: its
    /// distance (m, 0 when touching or overlapping) and the nearest point of
    /// the car, in the car frame. `None` when nothing is that close.
    pub(crate) fn nearest(&self, car: &Cuboid, pose: &Pose, margin: f32) -> Option<(f32, Vector)> {
        let aabb = car.compute_aabb(pose).loosened(margin);
        let mut best: Option<(f32, Vector)> = None;
        for &i in &self.floor {
            let b = &self.bodies[i];
            if !b.aabb.intersects(&aabb) {
                continue;
            }
            let pos12 = pose.inv_mul(&b.pose);
            let found =
                match DefaultQueryDispatcher.closest_points(&pos12, car, b.geom.shape(), margin) {
                    Ok(ClosestPoints::WithinMargin(p1, p2)) => {
                        Some(((pos12 * p2 - p1).length(), p1))
                    }
                    // Touching within GJK tolerance: the obstacle's centre tells the side.
                    Ok(ClosestPoints::Intersecting) => {
                        Some((0.0, pose.inverse_transform_point(b.aabb.center())))
                    }
                    _ => None,
                };
            if let Some((d, p)) = found
                && best.is_none_or(|(bd, _)| d < bd)
            {
                best = Some((d, p));
            }
        }
        best
    }

    /// Clearance (m) of the car at `pose`, capped at `margin`.
    pub(crate) fn clearance(&self, car: &Cuboid, pose: &Pose, margin: f32) -> f32 {
        let aabb = car.compute_aabb(pose).loosened(margin);
        let mut best = margin;
        for &i in &self.floor {
            let b = &self.bodies[i];
            if b.aabb.intersects(&aabb) {
                let pos12 = pose.inv_mul(&b.pose);
                let d = DefaultQueryDispatcher
                    .distance(&pos12, car, b.geom.shape())
                    .map_or(0.0, |d| d.distance);
                best = best.min(d);
            }
        }
        best
    }
}

//! Car kinematics (kinematic bicycle) and shape-cast motion along the steering arc.
//!
//! An action holds a steering angle `delta` (+ left, 0, - right) and a signed
//! speed `v` (rear axle, m/s) for one control step. The car then turns at
//! `omega = v tan(delta) / wheelbase` about the instantaneous centre on the rear
//! axle's line, `wheelbase / tan(delta)` to the side; straight actions translate.
//! The step is cut into `segments` sub-motions; each is an exact shape cast of the
//! car's cuboid against the floor obstacles (linear for straight motion, parry's
//! non-linear cast for arcs), so the car cannot tunnel at any speed. At first
//! contact it stops `skin` short (along the fastest-moving point's path); then, if
//! the contact is glancing (Coulomb friction at the bumper, [`CarConfig::bumper_friction`]),
//! the car slides along the obstacle for the rest of the step (see [`slide_velocity`]).

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::parry::math::{Pose, Vector};
use rapier2d::parry::query::NonlinearRigidMotion;
use rapier2d::parry::shape::{Cuboid, Shape};

use crate::config::CarConfig;
use crate::world::scene::{CastHit, Motion, Scene};

/// Largest rotation (rad) of one non-linear shape cast; faster turns use more sub-motions.
const MAX_TURN_PER_CAST: f32 = 0.25;

/// Smallest clearance a move may end with, in units of `skin` (unless it
/// started closer and does not get closer).
const MIN_CLEAR_SKINS: f32 = 0.25;

/// What one action does to the car: signed speed and turn rate.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kinematics {
    /// Rear-axle speed (m/s), negative in reverse.
    v: f32,
    /// Turn rate (rad/s), positive counter-clockwise; 0 for straight actions.
    omega: f32,
    /// Centre of rotation in the car frame (m), for turns.
    icr: Vector,
    /// Speed of the car's fastest point (m/s).
    v_point_max: f32,
    /// Speed of the body centre (m/s).
    v_centre: f32,
}

/// The result of moving the car for one step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct MoveResult {
    /// Final pose.
    pub pose: Pose,
    /// Path length of the body centre (m).
    pub distance: f32,
    /// Contact point in the car frame if an obstacle stopped the car.
    pub contact: Option<Vector>,
    /// True when the action drove forward.
    pub forward: bool,
}

impl Kinematics {
    /// The kinematics of `action` (already checked to be `< 6`).
    pub(crate) fn of(cfg: &CarConfig, action: usize) -> Self {
        let forward = action < 3;
        let steer = [1.0f32, 0.0, -1.0][action % 3];
        let v = if forward { cfg.speed } else { -cfg.speed };
        let tan = libm::tanf(cfg.steering_deg.to_radians());
        let [hx, hy] = cfg.half_extents();
        if steer == 0.0 || tan <= 1e-6 {
            return Self {
                v,
                omega: 0.0,
                icr: Vector::ZERO,
                v_point_max: v.abs(),
                v_centre: v.abs(),
            };
        }
        let radius = cfg.wheelbase / tan;
        let icr = Vector::new(-0.5 * cfg.wheelbase, steer * radius);
        let omega = v * steer / radius;
        let far = [[hx, hy], [hx, -hy], [-hx, hy], [-hx, -hy]]
            .iter()
            .map(|c| (Vector::new(c[0], c[1]) - icr).length())
            .fold(0.0f32, f32::max);
        Self {
            v,
            omega,
            icr,
            v_point_max: omega.abs() * far,
            v_centre: omega.abs() * icr.length(),
        }
    }

    fn motion(&self, start: &Pose) -> Motion {
        if self.omega == 0.0 {
            Motion::Straight(start.rotation * Vector::new(self.v, 0.0))
        } else {
            Motion::Arc(NonlinearRigidMotion::new(
                *start,
                self.icr,
                Vector::ZERO,
                self.omega,
            ))
        }
    }

    fn at(&self, motion: &Motion, start: &Pose, t: f32) -> Pose {
        match motion {
            Motion::Straight(vel) => Pose::from_parts(start.translation + *vel * t, start.rotation),
            Motion::Arc(m) => m.position_at_time(t),
        }
    }

    /// A box that contains the car during the whole sub-motion.
    fn swept(&self, car: &Cuboid, start: &Pose, end: &Pose, dt: f32) -> Aabb {
        let hull = car.compute_aabb(start).merged(&car.compute_aabb(end));
        let phi = (self.omega * dt).abs();
        if self.omega == 0.0 {
            return hull;
        }
        let far = self.v_point_max / self.omega.abs();
        if phi <= core::f32::consts::PI {
            hull.loosened(far * (1.0 - libm::cosf(0.5 * phi)) + 1e-4)
        } else {
            let c = *start * self.icr;
            Aabb::from_half_extents(c, Vector::splat(far + 1e-4))
        }
    }

    /// Drives the car from `start` for one control step.
    pub(crate) fn drive(
        &self,
        cfg: &CarConfig,
        scene: &Scene,
        car: &Cuboid,
        start: Pose,
    ) -> MoveResult {
        // Parry's non-linear cast is reliable for modest rotations: cap each sub-motion's turn.
        let turn = (self.omega * cfg.step_duration).abs();
        let segments = (cfg.segments as usize).max(libm::ceilf(turn / MAX_TURN_PER_CAST) as usize);
        let dt = cfg.step_duration / segments as f32;
        let mut pose = start;
        let mut distance = 0.0;
        for seg in 0..segments {
            let motion = self.motion(&pose);
            let end = self.at(&motion, &pose, dt);
            let swept = self.swept(car, &pose, &end, dt);
            let hit = scene.cast_car(car, &pose, &motion, dt, &swept);
            if hit.is_none() {
                let clear_end = scene.clearance(car, &end, cfg.skin);
                if clear_end >= MIN_CLEAR_SKINS * cfg.skin
                    || clear_end >= scene.clearance(car, &pose, cfg.skin)
                {
                    pose = end;
                    distance += self.v_centre * dt;
                    continue;
                }
            }
            // Stopped: by a contact, or by ending a sub-motion closer than the minimum clearance.
            let contact = match hit {
                Some(h) => h,
                None => {
                    let near = scene.nearest(car, &end, cfg.skin);
                    CastHit {
                        toi: dt,
                        point: near.map_or(Vector::ZERO, |(_, p)| p),
                        normal: Vector::ZERO,
                    }
                }
            };
            let (t, stop) = self.back_off(cfg, scene, car, &motion, &pose, contact.toi);
            let distance = distance + self.v_centre * t;
            let left = cfg.step_duration - (seg as f32 * dt + t);
            let touch = self.at(&motion, &pose, contact.toi);
            let slid = slide_velocity(cfg, &motion, &touch, &contact)
                .map(|w| slide(cfg, scene, car, stop, w, left));
            return match slid {
                Some((pose, d)) => self.stopped(pose, distance + d, contact.point),
                None => self.stopped(stop, distance, contact.point),
            };
        }
        MoveResult {
            pose,
            distance,
            contact: None,
            forward: self.v >= 0.0,
        }
    }

    fn stopped(&self, pose: Pose, distance: f32, contact: Vector) -> MoveResult {
        MoveResult {
            pose,
            distance,
            contact: Some(contact),
            forward: self.v >= 0.0,
        }
    }

    /// The latest time before `toi` whose pose keeps at least [`MIN_CLEAR_SKINS`] skins of
    /// clearance (or no less than at the start), and that pose.
    fn back_off(
        &self,
        cfg: &CarConfig,
        scene: &Scene,
        car: &Cuboid,
        motion: &Motion,
        start: &Pose,
        toi: f32,
    ) -> (f32, Pose) {
        if self.v_point_max <= 0.0 {
            return (0.0, *start);
        }
        let start_clear = scene.clearance(car, start, cfg.skin);
        let unit = cfg.skin / self.v_point_max;
        let mut backoff = unit;
        for _ in 0..16 {
            let t = toi - backoff;
            if t <= 0.0 {
                break;
            }
            let pose = self.at(motion, start, t);
            let clear = scene.clearance(car, &pose, cfg.skin);
            if clear >= MIN_CLEAR_SKINS * cfg.skin || clear >= start_clear {
                return (t, pose);
            }
            backoff *= 2.0;
        }
        (0.0, *start)
    }
}

/// The velocity (m/s, world frame) at which the car slides along the obstacle after a
/// glancing contact, or `None` when the contact holds it (Coulomb friction).
///
/// The contact point's velocity `u` splits into `u_n` along the contact normal (into
/// the obstacle) and `u_t` along its surface. A bumper pressed against a surface with
/// friction coefficient `mu` holds while `|u_t| <= mu |u_n|` (inside the friction cone:
/// a head-on hit stops the car, as before); otherwise the car keeps `u_t` less the
/// friction's share, `u_t (1 - mu |u_n| / |u_t|)`, and slides. DEVIATIONS.md gives the
/// reasoning from a real car's bumpers.
fn slide_velocity(cfg: &CarConfig, motion: &Motion, touch: &Pose, hit: &CastHit) -> Option<Vector> {
    if !cfg.slide || hit.normal == Vector::ZERO {
        return None;
    }
    let u = match motion {
        Motion::Straight(v) => *v,
        Motion::Arc(m) => {
            let r = *touch * hit.point - *touch * m.local_center;
            m.angvel * Vector::new(-r.y, r.x)
        }
    };
    let u_n = u.dot(hit.normal);
    if u_n >= 0.0 {
        return None;
    }
    let u_t = u - u_n * hit.normal;
    let tangential = u_t.length();
    let held = cfg.bumper_friction * -u_n;
    (tangential > held).then(|| u_t * (1.0 - held / tangential))
}

/// Translates the car from `start` at velocity `w` for `duration` seconds, heading
/// fixed, stopping short of the next contact as a drive does; the final pose and the
/// distance slid (m).
fn slide(
    cfg: &CarConfig,
    scene: &Scene,
    car: &Cuboid,
    start: Pose,
    w: Vector,
    duration: f32,
) -> (Pose, f32) {
    let speed = w.length();
    let start_clear = scene.clearance(car, &start, cfg.skin);
    if duration <= 0.0 || speed <= 0.0 || start_clear <= 0.0 {
        return (start, 0.0);
    }
    let kin = Kinematics {
        v: speed,
        omega: 0.0,
        icr: Vector::ZERO,
        v_point_max: speed,
        v_centre: speed,
    };
    let motion = Motion::Straight(w);
    let end = kin.at(&motion, &start, duration);
    let swept = kin.swept(car, &start, &end, duration);
    let toi = match scene.cast_car(car, &start, &motion, duration, &swept) {
        None => {
            let clear = scene.clearance(car, &end, cfg.skin);
            if clear >= MIN_CLEAR_SKINS * cfg.skin || clear >= start_clear {
                return (end, speed * duration);
            }
            duration
        }
        Some(h) => h.toi,
    };
    let (t, pose) = kin.back_off(cfg, scene, car, &motion, &start, toi);
    (pose, speed * t)
}

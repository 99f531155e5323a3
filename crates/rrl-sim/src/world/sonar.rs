//! Sonar model: a cone of rays, specular loss, weak echoes from thin targets, noise.
//!
//! A sonar's reading (m) is the distance from its mount point to the nearest
//! echo among its rays, clamped to `[d_min, d_max]`; no echo reads `d_max`.
//! Each ray stops at the first surface of the sonar's layer; that surface
//! returns an echo only if
//! - the ray meets it within `incidence_limit_deg` of its normal (otherwise the
//!   sound is reflected away: specular loss), and
//! - its range is at most `d_max * min(1, w / w_ref)`, where `w` is the
//!   obstacle's acoustic width ([`crate::Shape::echo_width`]: a leg's diameter,
//!   a box's smaller side, infinite for a wall) and `w_ref` is `thin_ref_width`:
//!   a thin target's echo is weak and falls below the detection threshold
//!   beyond that range (`w_ref = 0` turns the model off).
//!
//! A ray starting inside an obstacle of its layer (the up sonar under a table
//! top) reads `d_min`. Then, if configured, the reading drops out (reads
//! `d_max`) with probability `dropout`, or an echo gets Gaussian noise of
//! standard deviation `noise_sigma`, from the world's generator.

use rapier2d::parry::math::{Pose, Vector};
use rapier2d::parry::query::Ray;

use crate::config::{CarConfig, N_SONARS, SonarConfig};
use crate::rng::{SimRng, gaussian, uniform};
use crate::world::scene::Scene;

/// Precomputed ray origins and directions in the car frame.
#[derive(Clone, Debug)]
pub(crate) struct SonarArray {
    origins: [Vector; N_SONARS],
    /// All rays of all sonars, sonar after sonar.
    dirs: Vec<Vector>,
    /// `dirs[ranges[s].0 .. ranges[s].1]` belong to sonar `s`.
    ranges: [(usize, usize); N_SONARS],
    cos_limit: [f32; N_SONARS],
}

impl SonarArray {
    /// Lays out the rays of every sonar of `cfg`.
    pub(crate) fn new(cfg: &CarConfig) -> Self {
        let mut dirs = Vec::new();
        let mut ranges = [(0, 0); N_SONARS];
        let mut origins = [Vector::ZERO; N_SONARS];
        let mut cos_limit = [0.0; N_SONARS];
        for (s, sc) in cfg.sonars.iter().enumerate() {
            origins[s] = Vector::new(sc.mount_x, sc.mount_y);
            cos_limit[s] = libm::cosf(sc.incidence_limit_deg.to_radians());
            let start = dirs.len();
            let n = sc.n_rays as usize;
            for i in 0..n {
                let offset = if n == 1 {
                    0.0
                } else {
                    -0.5 * sc.cone_deg + sc.cone_deg * i as f32 / (n - 1) as f32
                };
                let a = (sc.mount_deg + offset).to_radians();
                dirs.push(Vector::new(libm::cosf(a), libm::sinf(a)));
            }
            ranges[s] = (start, dirs.len());
        }
        Self {
            origins,
            dirs,
            ranges,
            cos_limit,
        }
    }

    /// Ray origin (world) and directions (world, unit) of sonar `s` at `pose`.
    pub(crate) fn rays(&self, pose: &Pose, s: usize) -> impl Iterator<Item = Ray> + '_ {
        let pose = *pose;
        let origin = pose * self.origins[s];
        let (a, b) = self.ranges[s];
        self.dirs[a..b]
            .iter()
            .map(move |d| Ray::new(origin, pose.rotation * *d))
    }

    /// Noise-free range (m) of sonar `s` at `pose`, clamped to `[d_min, d_max]`.
    fn range(&self, scene: &Scene, pose: &Pose, s: usize, sc: &SonarConfig) -> f32 {
        let mut best = sc.d_max;
        for ray in self.rays(pose, s) {
            let Some(hit) = scene.cast_ray(sc.layer, &ray, best) else {
                continue;
            };
            if hit.toi > 0.0 && hit.cos_incidence < self.cos_limit[s] {
                continue; // specular loss
            }
            if sc.thin_ref_width > 0.0 && hit.echo_width < sc.thin_ref_width {
                let audible = sc.d_max * hit.echo_width / sc.thin_ref_width;
                if hit.toi > audible {
                    continue; // weak echo of a thin target
                }
            }
            best = best.min(hit.toi);
        }
        best.max(sc.d_min)
    }

    /// All five readings (m) at `pose`; draws noise from `rng` only when configured.
    pub(crate) fn read(
        &self,
        cfg: &CarConfig,
        scene: &Scene,
        pose: &Pose,
        rng: &mut SimRng,
    ) -> [f32; N_SONARS] {
        let mut out = [0.0; N_SONARS];
        for (s, sc) in cfg.sonars.iter().enumerate() {
            let mut d = self.range(scene, pose, s, sc);
            if sc.dropout > 0.0 && uniform(rng) < sc.dropout {
                d = sc.d_max;
            } else if sc.noise_sigma > 0.0 && d < sc.d_max {
                d = (d + sc.noise_sigma * gaussian(rng)).clamp(sc.d_min, sc.d_max);
            }
            out[s] = d;
        }
        out
    }
}

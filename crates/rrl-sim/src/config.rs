//! Car and sensor parameters ([`CarConfig`], [`SonarConfig`]), apart from any state.
//!
//! Angles in configs are in degrees (fields end in `_deg`); lengths in metres;
//! times in seconds. Poses ([`crate::Pose2`]) use radians.

use crate::error::{SimError, check_range};

/// Number of sonars, in the order of MODEL.md §2: left, forward, right, up, rear.
pub const N_SONARS: usize = 5;
/// Sonar names, in reading order.
pub const SONAR_NAMES: [&str; N_SONARS] = ["left", "forward", "right", "up", "rear"];
/// Number of actions (MODEL.md §3): `0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR`.
pub const N_ACTIONS: usize = 6;

/// Which obstacles a sonar hears.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum SonarLayer {
    /// Floor-level obstacles (arena layer `floor` or `both`).
    Floor,
    /// Obstacles above the car (arena layer `tall` or `both`): table tops, shelves.
    Tall,
}

/// One sonar: mount pose on the car, beam and echo model.
///
/// The mount point is in the car frame: origin at the body centre, x forward,
/// y to the left. A reading is the distance (m) from the mount point along the
/// ray of the nearest echo.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct SonarConfig {
    /// Mount point, x in the car frame (m).
    pub mount_x: f32,
    /// Mount point, y in the car frame (m).
    pub mount_y: f32,
    /// Beam axis, counter-clockwise from the car's forward axis (degrees).
    pub mount_deg: f32,
    /// Full cone angle (degrees), default 30.
    pub cone_deg: f32,
    /// Rays sampling the cone, evenly from -cone/2 to +cone/2 (1 = the axis only), default 5.
    pub n_rays: u32,
    /// Nearest range (m), default 0.15; a closer echo reads `d_min`.
    pub d_min: f32,
    /// Farthest range (m), default 3.0; no echo reads `d_max`.
    pub d_max: f32,
    /// A ray meeting a surface more than this far off its normal is lost to
    /// specular reflection (degrees), default 22.5.
    pub incidence_limit_deg: f32,
    /// Standard deviation of the Gaussian range noise (m), default 0.
    pub noise_sigma: f32,
    /// Probability that a reading drops out (reads `d_max`), default 0.
    pub dropout: f32,
    /// Reference width `w_ref` (m) of the thin-echo model, default 0.15: an
    /// obstacle of width `w` is heard only at range `<= d_max * min(1, w / w_ref)`.
    pub thin_ref_width: f32,
    /// Which obstacles this sonar hears.
    pub layer: SonarLayer,
}

impl Default for SonarConfig {
    fn default() -> Self {
        Self {
            mount_x: 0.0,
            mount_y: 0.0,
            mount_deg: 0.0,
            cone_deg: 30.0,
            n_rays: 5,
            d_min: 0.15,
            d_max: 3.0,
            incidence_limit_deg: 22.5,
            noise_sigma: 0.0,
            dropout: 0.0,
            thin_ref_width: 0.15,
            layer: SonarLayer::Floor,
        }
    }
}

impl SonarConfig {
    /// A default sonar at the given mount pose (m, m, degrees).
    pub fn mounted(mount_x: f32, mount_y: f32, mount_deg: f32) -> Self {
        Self {
            mount_x,
            mount_y,
            mount_deg,
            ..Self::default()
        }
    }

    /// Checks every field; `name` prefixes the field path in the error.
    pub fn validate(&self, name: &str) -> Result<(), SimError> {
        let f = |field: &str| format!("{name}.{field}");
        check_range(&f("mount_x"), self.mount_x, -10.0, 10.0)?;
        check_range(&f("mount_y"), self.mount_y, -10.0, 10.0)?;
        check_range(&f("mount_deg"), self.mount_deg, -360.0, 360.0)?;
        check_range(&f("cone_deg"), self.cone_deg, 0.0, 180.0)?;
        if self.n_rays == 0 || self.n_rays > 64 {
            return Err(SimError::config(
                f("n_rays"),
                format!("must be in 1..=64, got {}", self.n_rays),
            ));
        }
        check_range(&f("d_max"), self.d_max, 0.01, 100.0)?;
        check_range(&f("d_min"), self.d_min, 0.0, self.d_max)?;
        check_range(
            &f("incidence_limit_deg"),
            self.incidence_limit_deg,
            0.0,
            90.0,
        )?;
        check_range(&f("noise_sigma"), self.noise_sigma, 0.0, 10.0)?;
        check_range(&f("dropout"), self.dropout, 0.0, 1.0)?;
        check_range(&f("thin_ref_width"), self.thin_ref_width, 0.0, 100.0)
    }
}

/// The car: body, kinematic-bicycle steering, speed and its five sonars.
///
/// The pose of the car is its body centre; the axles sit `wheelbase / 2` ahead
/// of and behind it, and the car turns about the point on the rear axle's line
/// at radius `wheelbase / tan(steering)`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct CarConfig {
    /// Body length along x (m), default 0.45.
    pub length: f32,
    /// Body width along y (m), default 0.25.
    pub width: f32,
    /// Distance between the axles (m), default 0.30.
    pub wheelbase: f32,
    /// Steering angle of the L and R actions (degrees), default 25.
    pub steering_deg: f32,
    /// Speed of the rear axle (m/s), default 0.3; at most [`CarConfig::MAX_SPEED`].
    pub speed: f32,
    /// Duration of one control step (s), default 1.0.
    pub step_duration: f32,
    /// Sub-motions per step along the steering arc (each one exact shape cast), default 4.
    pub segments: u32,
    /// Gap left between the car and an obstacle it is stopped by (m), default 0.002.
    /// A car within `2 * skin` of an obstacle at the end of a step is touching it.
    pub skin: f32,
    /// Whether a glancing contact slides the car along the obstacle for the rest of
    /// the step (see `bumper_friction`), default true; false stops the car at the
    /// first contact of every move.
    pub slide: bool,
    /// Coulomb friction coefficient between the bumper and an obstacle, default 0.3
    /// (plastic on a painted wall): a contact slides when the contact point's speed
    /// along the surface exceeds this times its speed into it.
    pub bumper_friction: f32,
    /// The five sonars: left, forward, right, up, rear. Deserialising a config
    /// that gives `sonars` needs all five in full: a missing sonar field takes
    /// [`SonarConfig::default`] (mounted at the body centre), not the car's mounts.
    pub sonars: [SonarConfig; N_SONARS],
}

impl CarConfig {
    /// Fastest speed [`CarConfig::validate`] accepts (m/s).
    pub const MAX_SPEED: f32 = 5.0;
    /// Longest control step [`CarConfig::validate`] accepts (s).
    pub const MAX_STEP_DURATION: f32 = 10.0;

    /// Default sonar mounts for a body of `length` × `width` (m).
    pub fn default_sonars(length: f32, width: f32) -> [SonarConfig; N_SONARS] {
        let (hl, hw) = (0.5 * length, 0.5 * width);
        let up = SonarConfig {
            layer: SonarLayer::Tall,
            ..SonarConfig::mounted(hl - 0.02, 0.0, 0.0)
        };
        [
            SonarConfig::mounted(0.0, hw, 90.0),
            SonarConfig::mounted(hl, 0.0, 0.0),
            SonarConfig::mounted(0.0, -hw, -90.0),
            up,
            SonarConfig::mounted(-hl, 0.0, 180.0),
        ]
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), SimError> {
        check_range("length", self.length, 0.01, 10.0)?;
        check_range("width", self.width, 0.01, 10.0)?;
        check_range("wheelbase", self.wheelbase, 0.01, 10.0)?;
        check_range("steering_deg", self.steering_deg, 0.0, 60.0)?;
        check_range("speed", self.speed, 0.0, Self::MAX_SPEED)?;
        check_range(
            "step_duration",
            self.step_duration,
            1e-3,
            Self::MAX_STEP_DURATION,
        )?;
        if self.segments == 0 || self.segments > 64 {
            return Err(SimError::config(
                "segments",
                format!("must be in 1..=64, got {}", self.segments),
            ));
        }
        check_range("skin", self.skin, 1e-5, 0.05)?;
        check_range("bumper_friction", self.bumper_friction, 0.0, 100.0)?;
        for (i, s) in self.sonars.iter().enumerate() {
            s.validate(&format!("sonars[{i}]"))?;
        }
        Ok(())
    }

    /// The default car with a `length` × `width` body (m) and the default sonars
    /// mounted on that body (the sonar mounts derive from the body size).
    pub fn with_body(length: f32, width: f32) -> Self {
        Self {
            length,
            width,
            sonars: Self::default_sonars(length, width),
            ..Self::default()
        }
    }

    /// Half extents of the body (m).
    pub fn half_extents(&self) -> [f32; 2] {
        [0.5 * self.length, 0.5 * self.width]
    }
}

impl Default for CarConfig {
    fn default() -> Self {
        let (length, width) = (0.45, 0.25);
        Self {
            length,
            width,
            wheelbase: 0.30,
            steering_deg: 25.0,
            speed: 0.3,
            step_duration: 1.0,
            segments: 4,
            skin: 0.002,
            slide: true,
            bumper_friction: 0.3,
            sonars: Self::default_sonars(length, width),
        }
    }
}

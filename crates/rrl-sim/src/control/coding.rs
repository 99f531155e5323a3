//! Coding of a [`Reading`] into the network's input vector (MODEL.md §2), by
//! [`rrl_core::coding::SensorCoding`] (the same code the robot runs).
//!
//! Order: `bumper_front, bumper_rear` (1.0 when touched, else 0.0), then for each
//! sonar left, forward, right, up, rear, `K` Gaussian units
//! `exp(-(d - c_k)^2 / (2 sigma^2))` with `c_k = k * d_max / (K - 1)`,
//! `k = 0..K`, and `sigma = d_max / (2 (K - 1))`. Ranges beyond `d_max` are
//! coded as `d_max`. With the defaults (K = 4, d_max = 3 m) `n_inputs() = 22`.

use crate::config::{CarConfig, N_SONARS};
use crate::error::{SimError, check_range};
use crate::world::Reading;

/// The sensor coding: `k` units per sonar spread over `[0, d_max]` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Coding {
    /// Gaussian units per sonar (K >= 2), default 4.
    pub k: usize,
    /// Range of the last centre (m), default 3.0.
    pub d_max: f32,
}

impl Default for Coding {
    fn default() -> Self {
        Self { k: 4, d_max: 3.0 }
    }
}

impl Coding {
    /// A validated coding.
    pub fn new(k: usize, d_max: f32) -> Result<Self, SimError> {
        let c = Self { k, d_max };
        c.validate()?;
        Ok(c)
    }

    /// Checks `k` in 2..=64 and `d_max` finite and positive.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(2..=64).contains(&self.k) {
            return Err(SimError::config(
                "coding.k",
                format!("must be in 2..=64, got {}", self.k),
            ));
        }
        check_range("coding.d_max", self.d_max, 1e-3, 100.0)
    }

    /// Length of the input vector: `2 + 5 K`.
    pub fn n_inputs(&self) -> usize {
        2 + N_SONARS * self.k
    }

    /// Writes the coded reading into `out` (length [`Coding::n_inputs`]); no allocation.
    ///
    /// ```
    /// use rrl_sim::{Coding, Reading};
    /// let coding = Coding::default();
    /// let mut out = [0.0f32; 22];
    /// let reading = Reading { bumper_front: true, bumper_rear: false, sonar: [3.0; 5] };
    /// coding.encode(&reading, &mut out).unwrap();
    /// assert_eq!(out[0], 1.0);
    /// assert_eq!(out[5], 1.0); // left sonar at d_max: the last unit
    /// ```
    pub fn encode(&self, reading: &Reading, out: &mut [f32]) -> Result<(), SimError> {
        let n = self.n_inputs();
        if out.len() != n {
            return Err(SimError::BufferSize {
                name: "out",
                expected: n,
                got: out.len(),
            });
        }
        let core = rrl_core::coding::SensorCoding {
            k: self.k,
            d_max: self.d_max,
        };
        core.encode(
            reading.bumper_front,
            reading.bumper_rear,
            &reading.sonar,
            out,
        )
        .map_err(|e| match e {
            rrl_core::Error::InvalidReading { sonar } => SimError::InvalidReading { sonar },
            e => SimError::config("coding", e.to_string()),
        })
    }
}

impl CarConfig {
    /// The car with every sonar's farthest range (`SonarConfig::d_max`) set to the
    /// coding's `d_max`: MODEL.md §2 uses one `d_max` for both the coding's last centre
    /// and the range beyond which a sonar hears no echo, so a coding of a longer or
    /// shorter range comes with sonars of that range. A caller that sets the sonars'
    /// range on its own (rrl's `sonar_d_max`) does not call this.
    ///
    /// ```
    /// use rrl_sim::{CarConfig, Coding};
    /// let coding = Coding::new(4, 5.0).unwrap();
    /// let car = CarConfig::default().with_coding_range(&coding);
    /// assert!(car.sonars.iter().all(|s| s.d_max == 5.0));
    /// ```
    #[must_use]
    pub fn with_coding_range(mut self, coding: &Coding) -> Self {
        for s in &mut self.sonars {
            s.d_max = coding.d_max;
        }
        self
    }
}

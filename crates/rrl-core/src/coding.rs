//! The sensor coding of MODEL.md §2: two bumpers and five sonar ranges into the network's
//! input vector, in `no_std` so that the robot's own computer codes its readings.
//!
//! Order: `bumper_front, bumper_rear` (1.0 when touching, else 0.0), then for each
//! sonar in the order left, forward, right, up, rear, `K` Gaussian units
//! `exp(-(d - c_k)² / (2σ²))` with `c_k = k·d_max/(K-1)`, `k = 0..K`, and
//! `σ = d_max/(2(K-1))`. A range beyond `d_max` (no echo) is coded as `d_max`.
//! With the defaults (K = 4, d_max = 3 m), `n_inputs() = 2 + 5·4 = 22`.

use crate::Error;
use crate::rule::exp;

/// Number of sonars: left, forward, right, up, rear.
pub const N_SONARS: usize = 5;

/// The coding: `k` Gaussian units per sonar spread over `[0, d_max]` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SensorCoding {
    /// Gaussian units per sonar (K, 2..=64), default 4.
    pub k: usize,
    /// Range of the last centre (m), default 3.0.
    pub d_max: f32,
}

impl Default for SensorCoding {
    fn default() -> Self {
        Self { k: 4, d_max: 3.0 }
    }
}

impl SensorCoding {
    /// Check `k` in 2..=64 and `d_max` finite and in [0.001, 100] m.
    pub fn validate(&self) -> Result<(), Error> {
        if !(2..=64).contains(&self.k) {
            return Err(Error::InvalidParameter {
                name: "units_per_sonar",
                expected: "in 2..=64",
            });
        }
        if !(self.d_max.is_finite() && (1e-3..=100.0).contains(&self.d_max)) {
            return Err(Error::InvalidParameter {
                name: "d_max",
                expected: "finite, in [0.001, 100] m",
            });
        }
        Ok(())
    }

    /// Length of the input vector: `2 + 5·K`.
    pub const fn n_inputs(&self) -> usize {
        2 + N_SONARS * self.k
    }

    /// Code a reading into `out` (length [`SensorCoding::n_inputs`]); no allocation.
    /// A range must be finite and non-negative: anything else is a faulty reading,
    /// refused as [`Error::InvalidReading`] naming the sonar (0 left .. 4 rear).
    ///
    /// ```
    /// use rrl_core::coding::SensorCoding;
    /// let mut out = [0.0f32; 22];
    /// SensorCoding::default().encode(true, false, &[3.0; 5], &mut out)?;
    /// assert_eq!((out[0], out[1]), (1.0, 0.0));
    /// assert_eq!(out[5], 1.0); // left sonar at d_max: its last unit
    /// # Ok::<(), rrl_core::Error>(())
    /// ```
    pub fn encode(
        &self,
        bumper_front: bool,
        bumper_rear: bool,
        sonar: &[f32; N_SONARS],
        out: &mut [f32],
    ) -> Result<(), Error> {
        let n = self.n_inputs();
        if out.len() != n {
            return Err(Error::InputLength {
                expected: n,
                got: out.len(),
            });
        }
        if let Some(s) = sonar.iter().position(|d| !(d.is_finite() && *d >= 0.0)) {
            return Err(Error::InvalidReading { sonar: s });
        }
        out[0] = f32::from(u8::from(bumper_front));
        out[1] = f32::from(u8::from(bumper_rear));
        let step = self.d_max / (self.k - 1) as f32;
        let sigma = 0.5 * step;
        let inv = 1.0 / (2.0 * sigma * sigma);
        // The exponents x = (d - c_k)²/(2σ²) first, then exp(-x) for all units at once.
        for (s, units) in out[2..].chunks_exact_mut(self.k).enumerate() {
            let d = sonar[s].min(self.d_max);
            for (k, u) in units.iter_mut().enumerate() {
                let e = d - k as f32 * step;
                *u = (e * e) * inv;
            }
        }
        gaussians(&mut out[2..]);
        Ok(())
    }
}

/// `x ← libm::expf(-x)` in place: as one vector loop ([`exp::exp_neg`], the same bits)
/// where every `x` is at most 70 (always so for K ≤ 6: x ≤ 2(K-1)²), else by `libm`.
fn gaussians(x: &mut [f32]) {
    if x.iter().fold(true, |ok, &v| ok & (v <= exp::EXACT_UP_TO)) {
        for v in x.iter_mut() {
            *v = exp::exp_neg(*v);
        }
    } else {
        for v in x.iter_mut() {
            *v = libm::expf(-*v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_by_hand_for_k4_dmax3() {
        let mut out = [0.0f32; 22];
        SensorCoding::default()
            .encode(false, true, &[0.0, 1.0, 1.5, 3.0, 10.0], &mut out)
            .unwrap();
        // σ = 0.5, so exp(-(d - c)² / 0.5)
        let g = |d: f32, c: f32| libm::expf(-((d - c) * (d - c)) / 0.5);
        assert_eq!(&out[..2], &[0.0, 1.0]);
        assert_eq!(&out[2..6], &[1.0, g(0.0, 1.0), g(0.0, 2.0), g(0.0, 3.0)]);
        assert_eq!(out[7], 1.0); // forward at 1 m: unit c = 1
        assert!((out[11] - libm::expf(-0.5)).abs() < 1e-7); // right at 1.5 m, c = 1: e^-0.5
        assert_eq!(&out[18..22], &out[14..18]); // rear beyond d_max codes as d_max (= up)
    }

    /// The vector exponential gives libm's bits for every K, on both sides of the
    /// range where it applies (K ≤ 6 always, K ≥ 7 when a unit is far from the range).
    #[test]
    fn units_are_libm_bit_for_bit_at_every_k() {
        let mut rng = crate::rng::NoiseRng::seed_from_u64(11);
        for k in [2, 3, 4, 6, 7, 12, 64] {
            let c = SensorCoding { k, d_max: 3.0 };
            let mut out = alloc::vec![0.0f32; c.n_inputs()];
            for _ in 0..200 {
                let sonar: [f32; N_SONARS] = core::array::from_fn(|_| 3.5 * rng.unit());
                c.encode(false, false, &sonar, &mut out).unwrap();
                let step = c.d_max / (k - 1) as f32;
                let inv = 1.0 / (2.0 * (0.5 * step) * (0.5 * step));
                for (i, &u) in out[2..].iter().enumerate() {
                    let e = sonar[i / k].min(c.d_max) - (i % k) as f32 * step;
                    assert_eq!(u.to_bits(), libm::expf(-(e * e) * inv).to_bits(), "k {k}");
                }
            }
        }
    }

    #[test]
    fn faulty_readings_and_sizes_are_refused() {
        let c = SensorCoding::default();
        let mut out = [0.0f32; 22];
        for (bad, s) in [(f32::NAN, 0), (f32::INFINITY, 2), (-0.1, 4)] {
            let mut sonar = [1.0; 5];
            sonar[s] = bad;
            assert_eq!(
                c.encode(false, false, &sonar, &mut out),
                Err(Error::InvalidReading { sonar: s })
            );
        }
        assert!(matches!(
            c.encode(false, false, &[1.0; 5], &mut [0.0; 21]),
            Err(Error::InputLength { .. })
        ));
        assert!(SensorCoding { k: 1, d_max: 3.0 }.validate().is_err());
    }
}

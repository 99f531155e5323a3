//! # rrl-core
//!
//! The learning controller of Fagg, Lotspeich, Hoff & Bekey, *Rapid Reinforcement
//! Learning for Reactive Control Policy Design in Autonomous Robots*: a sparse
//! projection from sensors to a 1-D field of feature detectors, a local
//! winner-take-all, votes for actions, eligibility traces, a TD predictor that turns
//! the teacher's reinforcement R into an internal one R', and weight solidification.
//!
//! Every step follows SPEC 1.2 in `f32`; equation numbers are the paper's and appear
//! in the code where they are implemented (search for `eq. 12`, `B.8`, `A.1`).
//!
//! ```
//! use rrl_core::{Network, NetworkConfig};
//!
//! let mut net = Network::new(NetworkConfig::paper(), 0)?;
//! let inputs = [0.0f32; 22];
//! let first = net.step(&inputs, None)?.action; // nothing to learn from yet
//! let report = net.step(&inputs, Some(0.8))?;  // R for `first`
//! assert!(report.learned && report.action < 6);
//! # let _ = first;
//! # Ok::<(), rrl_core::Error>(())
//! ```
//!
//! Features: `std` (default; the crate is `no_std` + `alloc` without it, with the same
//! arithmetic), `serde` (serialisation of the configuration and state) and `checkpoint`
//! (a versioned binary format for a whole network, see [`checkpoint`]).
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

mod activation;
mod blocks;
#[cfg(feature = "checkpoint")]
pub mod checkpoint;
pub mod coding;
mod config;
mod deferred;
mod eligibility;
mod error;
mod learn_scratch;
mod lwta;
mod network;
mod output;
mod packed;
#[cfg(target_arch = "x86_64")]
mod packed_avx512;
mod predictor;
mod projection;
mod rng;
mod simd;
mod solidification;
mod state;
mod synapses;
mod view;

pub use config::{MAX_RATE, MAX_SYNAPSES, MAX_TAU, NetworkConfig};

/// Largest input magnitude `step` accepts. Coded inputs (SPEC 2) lie in [0, 1]; this
/// bound, with [`MAX_RATE`] and [`MAX_INTERNAL`], keeps every product of the step finite.
pub const MAX_INPUT: f32 = 1e6;
/// Largest reinforcement magnitude `step` accepts (the paper's lie in [-1, 1]).
pub const MAX_REWARD: f32 = 1e6;
/// Largest |R'| a step accepts before it is refused as a diverging predictor.
pub const MAX_INTERNAL: f32 = 1e9;
pub use error::Error;
pub use network::{Network, StepReport};
pub use rng::NoiseRng;
pub use state::{NetworkState, STATE_BOUNDS, SUM_TOLERANCE};
pub use synapses::Layout;

/// Action indices of SPEC 3: `{Left, Straight, Right} × {Forward, Reverse}`.
pub mod actions {
    /// Left forward.
    pub const LF: usize = 0;
    /// Straight forward.
    pub const SF: usize = 1;
    /// Right forward.
    pub const RF: usize = 2;
    /// Left reverse.
    pub const LR: usize = 3;
    /// Straight reverse.
    pub const SR: usize = 4;
    /// Right reverse.
    pub const RR: usize = 5;
    /// Short names, indexed by action.
    pub const NAMES: [&str; 6] = ["LF", "SF", "RF", "LR", "SR", "RR"];
}

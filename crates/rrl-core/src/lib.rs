//! # rrl-core
//!
//! The learning controller of Fagg, Lotspeich, Hoff & Bekey, *Rapid Reinforcement
//! Learning for Reactive Control Policy Design in Autonomous Robots*: a sparse
//! projection from sensors to a 1-D field of feature detectors, a local
//! winner-take-all, votes for actions, eligibility traces, a TD predictor that turns
//! the teacher's reinforcement R into an internal one R', and weight solidification.
//!
//! Every step follows MODEL.md §1.2 in `f32`; equation numbers are the paper's and appear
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
//! arithmetic; with it, the vector kernel is chosen by asking the CPU, and the
//! environment variables `RRL_KERNEL` (`portable`, `avx2`, `avx512`: a narrower kernel)
//! and `RRL_LAYOUT` (`dense`, `packed`) override the choices, see [`Layout`]; without
//! it the kernel is the widest the build enables statically), `serde` (serialisation
//! of the configuration and state), `checkpoint` (a versioned binary format for a
//! whole network, see `checkpoint`) and `json` (a JSON export of a checkpoint).
//!
//! Modules: `rule` holds the learning rule, one scalar function per equation;
//! `kernel` the storage and the passes that apply those functions (no arithmetic of
//! its own); `network` the [`Network`] and its step, in MODEL.md §1.2's order.
//!
//! `unsafe` is denied workspace-wide and allowed in exactly four modules, each with
//! `// SAFETY:` comments and tests:
//! - `kernel::simd`: calling the step compiled for AVX2 or AVX-512 after run-time
//!   detection (or the build's target features) has confirmed the CPU has them;
//! - `kernel::packed_avx512`: the same for its passes, and aligned loads and stores
//!   of a slot's 64-byte arrays;
//! - `kernel::packed_avx2`: the same for the AVX2 packed passes (inputs from registers
//!   by permutes and blends);
//! - `kernel::view`: the once-per-read refresh of the dense state behind a shared
//!   reference (a cell filled at most once between two mutable accesses).
#![cfg_attr(not(feature = "std"), no_std)]

extern crate alloc;

#[cfg(feature = "checkpoint")]
pub mod checkpoint;
pub mod coding;
mod config;
mod error;
mod kernel;
mod memory;
mod network;
mod rng;
mod rule;
mod state;

pub use config::{MAX_RATE, MAX_SYNAPSES, MAX_TAU, NetworkConfig};

/// Largest input magnitude `step` accepts. Coded inputs (MODEL.md §2) lie in [0, 1]; this
/// bound, with [`MAX_RATE`] and [`MAX_INTERNAL`], keeps every product of the step finite.
///
/// It also keeps the network usable after inputs at the bound. G is about as large as
/// the inputs, B.8's trace W̿ takes it, and B.5 then moves W̄ by μ·R'·W̿ in every
/// later step: from a trace of 30 or more, ordinary steps could drive the predictor
/// into divergence, where each step is refused and (a refused step changing nothing)
/// the trace never decays. With inputs up to 10 and rewards up to [`MAX_REWARD`], 600
/// networks driven at the bounds all went on accepting ordinary steps
/// (`tests/errors.rs`); at 30, 4 of them refused every ordinary step.
pub const MAX_INPUT: f32 = 10.0;
/// Largest reinforcement magnitude `step` accepts (the paper's lie in [-1, 1]).
pub const MAX_REWARD: f32 = 1e6;
/// Largest |R'| a step accepts before it is refused as a diverging predictor.
pub const MAX_INTERNAL: f32 = 1e9;
/// Largest |P| a step may leave for the next one (MODEL.md §1.2 step 11's `p`). Eq. 20
/// subtracts it from every following R', and only an accepted step replaces it, so a
/// larger `p` (after rewards near [`MAX_REWARD`], or large inputs) would have every
/// later step refused for |R'| > [`MAX_INTERNAL`]. With |p| ≤ 10^8 and
/// |R| ≤ [`MAX_REWARD`], an ordinary next step stays far inside that bound.
pub const MAX_PREDICTION: f32 = 1e8;
/// ρ, the reinforcement a demonstrated action carries in the controller's updates
/// (MODEL.md §1.3, `Network::demonstrate`), where a caller names none: the default of
/// rrl's `[demonstration] reward` and of Python's `net.step(..., action=a)`. Chosen on
/// the arena families' tuning seeds (`benches/demonstration.py --tune`): larger values
/// imitate harder, so W' rows go one-hot on the demonstrator's commonest move (SF)
/// and eq. 25, whose eligibility is proportional to W′, can no longer unlearn it.
pub const DEMONSTRATION_REWARD: f32 = 0.1;
pub use error::Error;
pub use kernel::layout::Layout;
pub use network::{Network, StepReport};
pub use rng::NoiseRng;
pub use state::{NetworkState, STATE_BOUNDS, SUM_TOLERANCE};

/// Action indices of MODEL.md §3: `{Left, Straight, Right} × {Forward, Reverse}`.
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
    /// The names spelled out, indexed by action (for legends and messages).
    pub const DESCRIPTIONS: [&str; 6] = [
        "left forward",
        "straight forward",
        "right forward",
        "left reverse",
        "straight reverse",
        "right reverse",
    ];
}

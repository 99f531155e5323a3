//! Storage and speed: the layouts the step keeps W, e, W' and e' in, the passes over
//! them and the instruction sets they are compiled for. No arithmetic of the rule is
//! written here: every pass applies the scalar functions of `rule` (the AVX-512
//! intrinsics mirror them, and are tested against them).
//!
//! | module | holds |
//! |---|---|
//! | `blocks` | matrices over the feature axis in 64-byte aligned blocks of 64 features |
//! | `dense` | the passes of eq. 1, 12, 14, 24 over dense blocks (W, and W' for eq. 13, 25) |
//! | `packed` | W and e by connection, 16 features per slot, and its portable passes |
//! | `order` | the packed layout's feature order (by fan-in), and moves between the orders |
//! | `looked` | each packed row's inputs as the AVX2 eq. 1 pass looked them up, for eq. 14 |
//! | `packed_avx2` | the packed passes in AVX2 intrinsics (`vpermps` + `vblendvps` input lookup) |
//! | `packed_avx512` | the packed passes in AVX-512 intrinsics (`vpermt2ps` input lookup) |
//! | `synapses` | W and e in the layout chosen per network; its passes dispatched |
//! | `output` | W' and e' action-major: votes (eq. 4), eq. 13, 15, 25 |
//! | `learn_scratch` | rates, cut-offs and column sums shared by eq. 24-25 and 12-13 |
//! | `deferred` | eq. 12's division and eq. 14's trace left to the next step's passes |
//! | `weights` | all of the above for one network; the write-back to the dense state |
//! | `view` | MODEL.md §1.1's state, refreshed from `weights` when it is read |
//! | `simd` | the step compiled for SSE2, AVX2 and AVX-512, chosen at run time |

pub(crate) mod blocks;
pub(crate) mod deferred;
pub(crate) mod dense;
pub(crate) mod layout;
pub(crate) mod learn_scratch;
pub(crate) mod looked;
pub(crate) mod order;
pub(crate) mod output;
pub(crate) mod packed;
#[cfg(target_arch = "x86_64")]
pub(crate) mod packed_avx2;
#[cfg(target_arch = "x86_64")]
pub(crate) mod packed_avx512;
pub(crate) mod simd;
pub(crate) mod synapses;
pub(crate) mod view;
pub(crate) mod weights;

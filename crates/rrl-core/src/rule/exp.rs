//! Eq. 23's exponential without branches, so that a loop over the features vectorises.
//!
//! [`exp_neg`] is `libm::expf(-x)` for `x` in `[0, 70]`, bit for bit: the same
//! algorithm (FreeBSD's `e_expf`: argument reduction by k·ln 2 in two parts, a
//! rational approximation on the reduced range, a scaling by 2^k), the same `f32`
//! operations in the same order, with each branch of libm's computed and the one libm
//! takes selected. Over `[0, 70]` libm takes none of its special cases (those start at
//! |x| ≥ 87.3), k is in [-101, 0], and its `scalbnf` is one exact multiply by 2^k
//! (the result is normal). libm's integer k is found with float operations here
//! ([`truncated`]), the same integer, so that no step leaves the vector. A test
//! compares the two on every `f32` in the range.

/// ln 2's high part: k·LN2_HI is exact for the k here.
const LN2_HI: f32 = f32::from_bits(0x3f31_7200);
/// ln 2's low part.
const LN2_LO: f32 = f32::from_bits(0x35bf_be8e);
/// 1/ln 2.
const INV_LN2: f32 = f32::from_bits(0x3fb8_aa3b);
/// The approximation's coefficients on [-0.34568, 0.34568].
const P1: f32 = f32::from_bits(0x3e2a_aa8f);
const P2: f32 = f32::from_bits(0xbb35_5215);

/// Bits of |x| above which libm reduces by k = round(x/ln 2) (1.5·ln 2).
const REDUCE_BY_ROUNDING: u32 = 0x3f85_1592;
/// Bits of |x| above which libm reduces at all (0.5·ln 2).
const REDUCE: u32 = 0x3eb1_7218;
/// Bits of |x| at or below which libm returns 1 + x (2^-14).
const TINY: u32 = 0x3900_0000;

/// The end of the range over which [`exp_neg`] is `libm::expf(-x)`: `[0, 70]`.
pub(crate) const EXACT_UP_TO: f32 = 70.0;

/// `libm::expf(-x)` for `x` in `[0, 70]` (module docs); callers keep `x` there.
#[inline(always)]
pub(crate) fn exp_neg(x: f32) -> f32 {
    let v = -x; // libm's argument, in [-70, -0]
    let hx = v.to_bits() & 0x7fff_ffff;
    // Argument reduction: v = k·ln 2 + r, r = hi - lo. For a negative v libm rounds
    // with INV_LN2·v - 0.5 (truncated), or takes k = -1 just above 0.5·ln 2.
    let reduce = hx > REDUCE;
    let kf = if hx > REDUCE_BY_ROUNDING {
        truncated(INV_LN2 * v - 0.5)
    } else if reduce {
        -1.0
    } else {
        0.0
    };
    // k itself, read from the bits of kf + 1.5·2^23 (exact: kf is a small integer).
    let k = (kf + SHIFTER).to_bits() as i32 - SHIFTER.to_bits() as i32;
    let hi = if reduce { v - kf * LN2_HI } else { v };
    let lo = if reduce { kf * LN2_LO } else { 0.0 };
    let r = if reduce { hi - lo } else { v };
    let rr = r * r;
    let c = r - rr * (P1 + rr * P2);
    let y = 1.0 + (r * c / (2.0 - c) - lo + hi);
    // scalbnf(y, k): one multiply by 2^k, k ≥ -101 (for k = 0 by 1, which changes nothing).
    let scale = f32::from_bits(((0x7f + k) as u32) << 23);
    if hx > TINY { y * scale } else { 1.0 + v }
}

/// 1.5·2^23: for |t| < 2^22, `t + SHIFTER` has a spacing of 1, so adding it rounds t
/// to an integer (to nearest, ties to even) and its low mantissa bits hold that integer.
const SHIFTER: f32 = 12_582_912.0;

/// `t as i32 as f32` (truncation toward 0) for t in [-128, 0], in float operations
/// only: Rust's `as i32` saturates, which LLVM does not vectorise, and this loop must
/// run as one vector ([`exp_neg`]'s callers). Rounds to nearest, then steps up by one
/// where that went below t (for t ≤ 0, truncation is the ceiling).
#[inline(always)]
fn truncated(t: f32) -> f32 {
    let n = (t + SHIFTER) - SHIFTER;
    if n < t { n + 1.0 } else { n }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every `step`-th f32 of [0, 70] (and 70 itself, and 0), against libm.
    fn compare(step: usize) {
        let last = 70.0f32.to_bits();
        for bits in (0..=last).step_by(step).chain([last]) {
            let x = f32::from_bits(bits);
            let (want, got) = (libm::expf(-x), exp_neg(x));
            assert_eq!(got.to_bits(), want.to_bits(), "x = {x:e} ({bits:#x})");
        }
    }

    #[test]
    fn gives_the_bits_of_libm_on_a_sample_of_the_range() {
        compare(997); // ~1.1 million values, every exponent and the branch edges' neighbours
        for bits in [REDUCE, REDUCE_BY_ROUNDING, TINY] {
            for b in bits - 3..=bits + 3 {
                let x = f32::from_bits(b);
                assert_eq!(exp_neg(x).to_bits(), libm::expf(-x).to_bits(), "{x:e}");
            }
        }
    }

    #[test]
    fn truncation_in_float_operations_is_the_integer_conversion() {
        let mut t = -128.0f32;
        while t <= 0.0 {
            assert_eq!(truncated(t), t as i32 as f32, "{t}");
            t += 0.125;
        }
        for bits in (0..=128.0f32.to_bits()).step_by(4099) {
            let t = -f32::from_bits(bits);
            assert_eq!(truncated(t).to_bits(), (t as i32 as f32).to_bits(), "{t:e}");
        }
    }

    /// All 1.1·10^9 values: `cargo test -p rrl-core --release -- --ignored exp`.
    #[test]
    #[ignore = "exhaustive: about a minute in release"]
    fn gives_the_bits_of_libm_on_every_f32_of_the_range() {
        compare(1);
    }
}

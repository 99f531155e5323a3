//! Eq. 23's exponential without branches, so that a loop over the features vectorises.
//!
//! [`exp_neg`] is `libm::expf(-x)` for `x` in `[0, 70]`, bit for bit: the same
//! algorithm (FreeBSD's `e_expf`: argument reduction by k·ln 2 in two parts, a
//! rational approximation on the reduced range, a scaling by 2^k), the same `f32`
//! operations in the same order, with each branch of libm's computed and the one libm
//! takes selected. Over `[0, 70]` libm takes none of its special cases (those start at
//! |x| ≥ 87.3), k is in [-101, 0], and its `scalbnf` is one exact multiply by 2^k
//! (the result is normal). A test compares the two on every `f32` in the range.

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

/// `libm::expf(-x)` for `x` in `[0, 70]` (module docs); callers keep `x` there.
#[inline(always)]
pub(crate) fn exp_neg(x: f32) -> f32 {
    let v = -x; // libm's argument, in [-70, -0]
    let hx = v.to_bits() & 0x7fff_ffff;
    // Argument reduction: v = k·ln 2 + r, r = hi - lo. For a negative v libm rounds
    // with INV_LN2·v - 0.5 (truncated), or takes k = -1 just above 0.5·ln 2.
    let rounded = (INV_LN2 * v - 0.5) as i32;
    let reduce = hx > REDUCE;
    let k = if hx > REDUCE_BY_ROUNDING {
        rounded
    } else if reduce {
        -1
    } else {
        0
    };
    let kf = k as f32;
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

    /// All 1.1·10^9 values: `cargo test -p rrl-core --release -- --ignored exp`.
    #[test]
    #[ignore = "exhaustive: about a minute in release"]
    fn gives_the_bits_of_libm_on_every_f32_of_the_range() {
        compare(1);
    }
}

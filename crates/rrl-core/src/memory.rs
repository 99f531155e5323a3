//! Fallible allocation: every buffer whose size follows from the configuration is
//! reserved with `try_reserve_exact`, so that a size the machine cannot hold is
//! [`Error::TooLarge`] naming the size at fault, never an abort of the process.

use alloc::vec::Vec;

use crate::Error;

/// Room for `n` elements in `v` (beyond its length), or `TooLarge { what }`.
pub(crate) fn reserve<T>(v: &mut Vec<T>, n: usize, what: &'static str) -> Result<(), Error> {
    v.try_reserve_exact(n).map_err(|_| Error::TooLarge { what })
}

/// `vec![value; n]`, or `TooLarge { what }`.
pub(crate) fn filled<T: Clone>(value: T, n: usize, what: &'static str) -> Result<Vec<T>, Error> {
    let mut v = Vec::new();
    reserve(&mut v, n, what)?;
    v.resize(n, value);
    Ok(v)
}

/// `src.to_vec()`, or `TooLarge { what }`.
pub(crate) fn copied<T: Clone>(src: &[T], what: &'static str) -> Result<Vec<T>, Error> {
    let mut v = Vec::new();
    reserve(&mut v, src.len(), what)?;
    v.extend_from_slice(src);
    Ok(v)
}

/// The items of `it` (of exactly `n` of them), or `TooLarge { what }`.
pub(crate) fn collected<T>(
    n: usize,
    it: impl Iterator<Item = T>,
    what: &'static str,
) -> Result<Vec<T>, Error> {
    let mut v = Vec::new();
    reserve(&mut v, n, what)?;
    v.extend(it);
    Ok(v)
}

/// Fails fast with `TooLarge { what }` when `bytes` cannot be had at all: reserves
/// them and frees them at once (no page is touched). Only a shortcut before long
/// work; the allocations that follow are fallible themselves.
pub(crate) fn probe(bytes: usize, what: &'static str) -> Result<(), Error> {
    let mut v: Vec<u8> = Vec::new();
    reserve(&mut v, bytes, what)
}

/// What a buffer of `n_inputs · n_features` elements is called in `TooLarge`.
pub(crate) const SYNAPSES_IN: &str = "n_inputs * n_features";
/// What a buffer of `n_features · n_actions` elements is called in `TooLarge`.
pub(crate) const SYNAPSES_OUT: &str = "n_features * n_actions";
/// What a buffer of `n_features` (or `n_inputs`, `n_actions`) elements is called.
pub(crate) const FEATURES: &str = "n_features";

/// What a failed reservation while decoding says (`serde`'s custom error); the
/// checkpoint decoder turns it into `TooLarge`.
#[cfg(feature = "serde")]
pub(crate) const DECODE_TOO_LARGE: &str = "too large to allocate";

/// Deserialises a `Vec` growing it fallibly (`#[serde(deserialize_with)]` on the state's
/// arrays): serde's own `Vec` aborts when its memory cannot be had. At most 2^20
/// elements are reserved on the declared length, so a length that the input cannot
/// hold ends as the format's error, not as an allocation.
#[cfg(feature = "serde")]
pub(crate) fn de_vec<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: serde::Deserialize<'de>,
{
    use core::marker::PhantomData;
    use serde::de::{Error as _, SeqAccess, Visitor};

    struct Fallible<T>(PhantomData<T>);
    impl<'de, T: serde::Deserialize<'de>> Visitor<'de> for Fallible<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.write_str("a sequence")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut v = Vec::new();
            let hint = seq.size_hint().unwrap_or(0).min(1 << 20);
            let full = |_| A::Error::custom(DECODE_TOO_LARGE);
            v.try_reserve_exact(hint).map_err(full)?;
            while let Some(x) = seq.next_element()? {
                v.try_reserve(1).map_err(full)?;
                v.push(x);
            }
            Ok(v)
        }
    }
    d.deserialize_seq(Fallible(PhantomData))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_size_that_cannot_be_held_is_too_large_not_an_abort() {
        assert_eq!(
            filled(0u64, usize::MAX / 4, "n").unwrap_err(),
            Error::TooLarge { what: "n" }
        );
        assert_eq!(filled(1u8, 3, "n").unwrap(), [1, 1, 1]);
        assert_eq!(copied(&[1, 2], "n").unwrap(), [1, 2]);
        assert_eq!(collected(2, 0..2, "n").unwrap(), [0, 1]);
    }
}

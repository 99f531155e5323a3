//! Matrices over the feature axis as the step stores them: each row cut into blocks of
//! [`BLOCK_FEATURES`] = 64 features, every block 64-byte aligned (four cache lines, four AVX-512
//! registers), the last one padded with zeros.
//!
//! W is `[n_in, n_feat]` and W' is kept as `[n_act, n_feat]` (`output`), so in both
//! the feature index runs along the rows, and every pass of the step (eq. 1, 4, 12-15,
//! 24-25) works a block at a time with the per-feature quantities (1/s_j, G_j, M_j, the
//! column sums) held in registers across the rows. Each lane does the scalar
//! operations of its feature in the scalar order, so results are those of the
//! row-by-row loops they replace, bit for bit.
//!
//! Why blocks rather than the dense `Vec<f32>` of MODEL.md §1.1: with 250 features a row
//! is 1,000 bytes, so most rows start off a cache-line boundary, and a 16-lane load or
//! store that straddles two lines costs about twice one that does not; and the 10
//! features past the last full 16-lane vector would run in 4-lane and scalar loops.
//! Aligned, padded blocks avoid both (BENCHMARKS.md). A block holds four registers'
//! worth so that four independent sums are in flight in each pass. The padding lanes
//! hold W = e = 0 and are never reported: every per-feature value loaded for them is
//! 0, which keeps them 0.

use alloc::vec::Vec;

use crate::{Error, memory};

/// Features per block: four AVX-512 registers of `f32`.
pub(crate) const BLOCK_FEATURES: usize = 64;

/// One block of a row: [`BLOCK_FEATURES`] consecutive features, 64-byte aligned.
#[repr(C, align(64))]
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Block(pub(crate) [f32; BLOCK_FEATURES]);

impl Block {
    pub(crate) const ZERO: Block = Block([0.0; BLOCK_FEATURES]);
}

/// Number of blocks that cover `n` features.
pub(crate) const fn blocks_for(n: usize) -> usize {
    n.div_ceil(BLOCK_FEATURES)
}

/// A `rows × cols` matrix in `blocks_for(cols)` columns of [`Block`]s, stored column of
/// blocks by column of blocks: block `b` of rows 0, 1, ... is contiguous, the order in
/// which every pass reads them (no row stride, so no cache-set or 4K-alias conflicts
/// when a row is a power of two in bytes, and a plain stream on large fields).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Blocked {
    data: Vec<Block>,
    rows: usize,
    cols: usize,
    nb: usize,
}

impl Blocked {
    /// All zeros, or `TooLarge { what }` when the memory cannot be had.
    pub(crate) fn zeros(rows: usize, cols: usize, what: &'static str) -> Result<Self, Error> {
        let nb = blocks_for(cols);
        let n = rows.checked_mul(nb).ok_or(Error::TooLarge { what })?;
        Ok(Self {
            data: memory::filled(Block::ZERO, n, what)?,
            rows,
            cols,
            nb,
        })
    }

    /// From a dense row-major `[rows, cols]` matrix (W, e).
    pub(crate) fn from_rows(
        src: &[f32],
        rows: usize,
        cols: usize,
        what: &'static str,
    ) -> Result<Self, Error> {
        let mut m = Self::zeros(rows, cols, what)?;
        for r in 0..rows {
            for c in 0..cols {
                *m.at_mut(r, c) = src[r * cols + c];
            }
        }
        Ok(m)
    }

    /// From a dense row-major `[cols, rows]` matrix, transposed (W', e' of MODEL.md §1.1).
    pub(crate) fn from_columns(
        src: &[f32],
        rows: usize,
        cols: usize,
        what: &'static str,
    ) -> Result<Self, Error> {
        let mut m = Self::zeros(rows, cols, what)?;
        for c in 0..cols {
            for r in 0..rows {
                *m.at_mut(r, c) = src[c * rows + r];
            }
        }
        Ok(m)
    }

    /// Write back as a dense row-major `[rows, cols]` matrix.
    #[cfg(test)]
    pub(crate) fn to_rows(&self, dst: &mut [f32]) {
        for r in 0..self.rows {
            for c in 0..self.cols {
                dst[r * self.cols + c] = self.at(r, c);
            }
        }
    }

    /// Write back as a dense row-major `[cols, rows]` matrix (transposed).
    pub(crate) fn to_columns(&self, dst: &mut [f32]) {
        for c in 0..self.cols {
            for r in 0..self.rows {
                dst[c * self.rows + r] = self.at(r, c);
            }
        }
    }

    pub(crate) fn rows(&self) -> usize {
        self.rows
    }

    pub(crate) fn cols(&self) -> usize {
        self.cols
    }

    /// Blocks per row.
    pub(crate) fn nb(&self) -> usize {
        self.nb
    }

    /// Entry `(r, c)`.
    #[inline(always)]
    pub(crate) fn at(&self, r: usize, c: usize) -> f32 {
        self.data[c / BLOCK_FEATURES * self.rows + r].0[c % BLOCK_FEATURES]
    }

    #[inline(always)]
    pub(crate) fn at_mut(&mut self, r: usize, c: usize) -> &mut f32 {
        &mut self.data[c / BLOCK_FEATURES * self.rows + r].0[c % BLOCK_FEATURES]
    }

    /// Block `b` of row `r`.
    #[cfg(test)]
    pub(crate) fn block(&self, r: usize, b: usize) -> &[f32; BLOCK_FEATURES] {
        &self.data[b * self.rows + r].0
    }

    /// Block `b` of every row, as a slice (`rows` blocks).
    #[inline(always)]
    pub(crate) fn column_blocks(&self, b: usize) -> &[Block] {
        &self.data[b * self.rows..(b + 1) * self.rows]
    }

    /// Block `b` of every row, row by row (contiguous in memory).
    #[inline(always)]
    pub(crate) fn column(&self, b: usize) -> impl Iterator<Item = &[f32; BLOCK_FEATURES]> {
        self.data[b * self.rows..(b + 1) * self.rows]
            .iter()
            .map(|blk| &blk.0)
    }

    /// Block `b` of every row, row by row, to change.
    #[inline(always)]
    pub(crate) fn column_mut(
        &mut self,
        b: usize,
    ) -> impl Iterator<Item = &mut [f32; BLOCK_FEATURES]> {
        self.data[b * self.rows..(b + 1) * self.rows]
            .iter_mut()
            .map(|blk| &mut blk.0)
    }

    /// Every entry 0 (`reset_traces`).
    pub(crate) fn fill_zero(&mut self) {
        self.data.fill(Block::ZERO);
    }
}

/// Features `b·BLOCK_FEATURES .. b·BLOCK_FEATURES + BLOCK_FEATURES` of a per-feature vector, zero past its end.
#[inline(always)]
pub(crate) fn load(v: &[f32], b: usize) -> [f32; BLOCK_FEATURES] {
    load_n::<BLOCK_FEATURES>(v, b)
}

/// Store the lanes of block `b` that are features of `v` (the padding is dropped).
#[inline(always)]
pub(crate) fn store(v: &mut [f32], b: usize, x: &[f32; BLOCK_FEATURES]) {
    store_n::<BLOCK_FEATURES>(v, b, x)
}

/// [`load`] for blocks of `N` features (the packed layout's are 16).
#[inline(always)]
pub(crate) fn load_n<const N: usize>(v: &[f32], b: usize) -> [f32; N] {
    let j0 = b * N;
    match v.get(j0..j0 + N) {
        Some(full) => core::array::from_fn(|l| full[l]),
        None => core::array::from_fn(|l| v.get(j0 + l).copied().unwrap_or(0.0)),
    }
}

/// [`store`] for blocks of `N` features.
#[inline(always)]
pub(crate) fn store_n<const N: usize>(v: &mut [f32], b: usize, x: &[f32; N]) {
    let j0 = b * N;
    let n = v.len();
    if j0 + N <= n {
        v[j0..j0 + N].copy_from_slice(x);
    } else if j0 < n {
        v[j0..].copy_from_slice(&x[..n - j0]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec;

    #[test]
    fn dense_round_trips_and_padding() {
        let (rows, cols) = (3, 150);
        let src: Vec<f32> = (0..rows * cols).map(|k| k as f32).collect();
        let m = Blocked::from_rows(&src, rows, cols, "m").unwrap();
        assert_eq!(m.nb(), 3);
        assert_eq!(
            m.block(1, 2)[cols % BLOCK_FEATURES..],
            [0.0; 3 * BLOCK_FEATURES - 150][..]
        );
        let mut back = vec![0.0; rows * cols];
        m.to_rows(&mut back);
        assert_eq!(back, src);
        let t = Blocked::from_columns(&src, cols, rows, "t").unwrap();
        assert_eq!(t.at(5, 2), src[2 * cols + 5]);
        t.to_columns(&mut back);
        assert_eq!(back, src);
        assert_eq!(core::mem::align_of::<Block>(), 64);
    }

    #[test]
    fn load_and_store_pad_the_last_block() {
        let v: Vec<f32> = (0..68).map(|k| k as f32).collect();
        assert_eq!(load(&v, 0)[63], 63.0);
        let last = load(&v, 1);
        assert_eq!(&last[..4], &[64.0, 65.0, 66.0, 67.0]);
        assert_eq!(&last[4..], &[0.0; BLOCK_FEATURES - 4]);
        assert_eq!(load(&v, 2), [0.0; BLOCK_FEATURES]);
        let mut w = vec![0.0; 68];
        store(&mut w, 1, &[1.0; BLOCK_FEATURES]);
        assert_eq!(&w[63..], &[0.0, 1.0, 1.0, 1.0, 1.0]);
    }
}

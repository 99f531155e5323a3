//! The checkpoint bytes a `checkpoint_decode` input stands for (shared with the
//! reproducer printer, so that a crash can be shown as the checkpoint file it is).
#![allow(dead_code)]

use rrl_core::checkpoint::{self, FORMAT_VERSION, MAGIC, crc32};
use rrl_core::{Network, NetworkConfig};

use crate::common::Bytes;

/// The first byte picks the mode: 0 the rest raw, 1 the rest as a payload with a
/// correct header, 2 a mutated real checkpoint.
pub fn checkpoint_bytes(data: &[u8]) -> Vec<u8> {
    let mut b = Bytes::new(data);
    match b.u8() % 3 {
        0 => b.rest().to_vec(),
        1 => wrap(b.rest()),
        _ => mutated(&mut b),
    }
}

pub fn wrap(body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(24 + body.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32(body).to_le_bytes());
    out.extend_from_slice(body);
    out
}

/// A real checkpoint of a small network, then mutated as the bytes say.
pub fn mutated(b: &mut Bytes<'_>) -> Vec<u8> {
    let cfg = NetworkConfig::with_sizes(
        1 + usize::from(b.u8() % 6),
        2 + usize::from(b.u8() % 14),
        1 + usize::from(b.u8() % 6),
    );
    let mut cfg = cfg;
    cfg.neighborhood = cfg.neighborhood.min(cfg.n_features - 1);
    cfg.local_neighborhood = cfg.local_neighborhood.min(cfg.n_features - 1);
    let Ok(mut net) = Network::new(cfg, u64::from(b.u8())) else {
        return Vec::new();
    };
    let zeros = vec![0.25f32; cfg.n_inputs];
    for t in 0..b.u8() % 8 {
        let _ = net.step(&zeros, Some(if t.is_multiple_of(3) { -1.0 } else { 0.8 }));
    }
    let bytes = checkpoint::encode(&net);
    let mut body = bytes[24..].to_vec();
    let n_mut = b.u8() % 8;
    for _ in 0..n_mut {
        if body.is_empty() {
            break;
        }
        let pos = usize::from(b.u16()) % body.len();
        match b.u8() % 4 {
            0 => body.truncate(pos),
            1 => body.insert(pos, b.u8()),
            _ => body[pos] = b.u8(),
        }
    }
    if b.u8().is_multiple_of(4) {
        // Keep the original header: length and CRC no longer match.
        let mut out = bytes[..24].to_vec();
        out.extend_from_slice(&body);
        out
    } else {
        wrap(&body)
    }
}

//! Checkpoints: one versioned, compact binary format for a whole network
//! (configuration, MODEL.md §1.1 state and the generator), so that a run saved at step t
//! and loaded continues bit for bit as if never interrupted.
//!
//! Layout (little-endian):
//!
//! | bytes | field |
//! |---|---|
//! | 8 | magic `b"RRLCKPT\0"` |
//! | 2 | format version ([`FORMAT_VERSION`]) |
//! | 2 | reserved, 0 |
//! | 8 | payload length |
//! | 4 | CRC-32 (IEEE) of the payload |
//! | n | payload: postcard of (config, state, generator) |
//!
//! Truncated, corrupted, wrong-version or wrong-size files are rejected with
//! [`Error::Checkpoint`] naming the problem; a payload that decodes is still checked by
//! [`Network::from_parts`] (sizes, masks, sums) before it becomes a network.

use alloc::vec::Vec;

use serde::{Deserialize, Serialize};

use crate::{Error, Network, NetworkConfig, NetworkState, NoiseRng};

#[cfg(feature = "std")]
mod file;
#[cfg(feature = "std")]
pub use file::{LoadError, load, write_atomic};

/// The first eight bytes of every checkpoint.
pub const MAGIC: [u8; 8] = *b"RRLCKPT\0";
/// The format version this build writes; it reads this one and every earlier one.
///
/// - 1: the configuration of Appendix D's parameters;
/// - 2: the configuration also holds `direct_punishment` (a version-1 checkpoint loads
///   with it at 0, the paper's rule, which is what it was saved with).
pub const FORMAT_VERSION: u16 = 2;
pub(crate) const HEADER: usize = 8 + 2 + 2 + 8 + 4;

#[derive(Deserialize)]
struct Payload {
    config: NetworkConfig,
    state: NetworkState,
    rng: [u8; 32],
    rng_spare: Option<u32>,
}

/// What [`Payload`] decodes, by reference (the same bytes: serde writes a reference as
/// the value), so that encoding copies no state.
#[derive(Serialize)]
struct PayloadRef<'a> {
    config: &'a NetworkConfig,
    state: &'a NetworkState,
    rng: [u8; 32],
    rng_spare: Option<u32>,
}

/// What a checkpoint that cannot be held in memory is called in `TooLarge`.
pub(crate) const WHAT: &str = "checkpoint";

/// Version 1's payload: the configuration without the fields version 2 added.
#[derive(Deserialize)]
struct PayloadV1 {
    config: ConfigV1,
    state: NetworkState,
    rng: [u8; 32],
    rng_spare: Option<u32>,
}

/// [`NetworkConfig`] as version 1 stored it, field for field in that order.
#[derive(Deserialize)]
struct ConfigV1 {
    n_inputs: usize,
    n_features: usize,
    n_actions: usize,
    neighborhood: usize,
    local_neighborhood: usize,
    gamma: f32,
    p_in: f32,
    p_out: f32,
    noise_f: f32,
    noise_a: f32,
    scale: f32,
    offset: f32,
    alpha: f32,
    alpha_out: f32,
    tau: f32,
    tau_out: f32,
    lambda: f32,
    mu: f32,
    upsilon: f32,
    accum_rate: f32,
}

impl From<PayloadV1> for Payload {
    fn from(p: PayloadV1) -> Self {
        let c = p.config;
        let config = NetworkConfig {
            n_inputs: c.n_inputs,
            n_features: c.n_features,
            n_actions: c.n_actions,
            neighborhood: c.neighborhood,
            local_neighborhood: c.local_neighborhood,
            gamma: c.gamma,
            p_in: c.p_in,
            p_out: c.p_out,
            noise_f: c.noise_f,
            noise_a: c.noise_a,
            scale: c.scale,
            offset: c.offset,
            alpha: c.alpha,
            alpha_out: c.alpha_out,
            tau: c.tau,
            tau_out: c.tau_out,
            lambda: c.lambda,
            mu: c.mu,
            upsilon: c.upsilon,
            accum_rate: c.accum_rate,
            direct_punishment: 0.0,
        };
        Payload {
            config,
            state: p.state,
            rng: p.rng,
            rng_spare: p.rng_spare,
        }
    }
}

/// Encode a network as checkpoint bytes.
pub fn encode(net: &Network) -> Vec<u8> {
    write_into(net, net.state(), Vec::new())
}

/// [`encode`], or `TooLarge` when the memory cannot be had (where `encode` aborts).
pub fn try_encode(net: &Network) -> Result<Vec<u8>, Error> {
    let state = net.try_state()?;
    let len = postcard::experimental::serialized_size(&payload(net, state))
        .map_err(|_| Error::TooLarge { what: WHAT })?;
    let mut out = Vec::new();
    crate::memory::reserve(&mut out, HEADER.saturating_add(len), WHAT)?;
    Ok(write_into(net, state, out))
}

fn payload<'a>(net: &'a Network, state: &'a NetworkState) -> PayloadRef<'a> {
    let (rng, rng_spare) = net.rng().to_state();
    PayloadRef {
        config: net.config(),
        state,
        rng,
        rng_spare,
    }
}

/// The header and payload appended to `out` (empty); with its capacity reserved
/// beforehand, nothing more is allocated.
fn write_into(net: &Network, state: &NetworkState, mut out: Vec<u8>) -> Vec<u8> {
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes());
    out.extend_from_slice(&[0; 12]); // payload length and CRC, written below
    // Serialising plain data into a Vec cannot fail.
    let mut out = postcard::to_extend(&payload(net, state), out).unwrap_or_default();
    if out.len() < HEADER {
        return out;
    }
    let body = &out[HEADER..];
    let (len, crc) = ((body.len() as u64).to_le_bytes(), crc32(body).to_le_bytes());
    out[12..20].copy_from_slice(&len);
    out[20..24].copy_from_slice(&crc);
    out
}

/// The header's format version, payload length and CRC, after its magic, version and
/// reserved bytes are checked (in that order); `bytes` may be longer than the header.
pub(crate) fn check_header(bytes: &[u8]) -> Result<(u16, u64, u32), Error> {
    let bad = |problem| Err(Error::Checkpoint { problem });
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return bad("not an rrl checkpoint (bad magic number)");
    }
    if bytes.len() < HEADER {
        return bad("truncated header");
    }
    let version = u16::from_le_bytes([bytes[8], bytes[9]]);
    if version == 0 || version > FORMAT_VERSION {
        return bad("unsupported format version (this build reads versions 1 and 2)");
    }
    if bytes[10] != 0 || bytes[11] != 0 {
        return bad("reserved header bytes are not zero");
    }
    let mut len = [0u8; 8];
    len.copy_from_slice(&bytes[12..20]);
    let mut crc = [0u8; 4];
    crc.copy_from_slice(&bytes[20..24]);
    Ok((version, u64::from_le_bytes(len), u32::from_le_bytes(crc)))
}

/// The payload's length against what follows the header.
pub(crate) fn check_length(len: u64, body: u64) -> Result<(), Error> {
    let bad = |problem| Err(Error::Checkpoint { problem });
    if body < len {
        return bad("truncated payload");
    }
    if body > len {
        return bad("trailing bytes after the payload");
    }
    Ok(())
}

/// Decode checkpoint bytes into a network, checking everything on the way.
pub fn decode(bytes: &[u8]) -> Result<Network, Error> {
    let (version, len, crc) = check_header(bytes)?;
    let body = &bytes[HEADER..];
    check_length(len, body.len() as u64)?;
    decode_body(body, version, crc)
}

/// The payload after its length was checked: CRC, postcard (of format `version`), then
/// the network's checks.
pub(crate) fn decode_body(body: &[u8], version: u16, crc: u32) -> Result<Network, Error> {
    if crc32(body) != crc {
        return Err(Error::Checkpoint {
            problem: "checksum mismatch (the file is corrupted)",
        });
    }
    let decoded = match version {
        1 => postcard::from_bytes::<PayloadV1>(body).map(Payload::from),
        _ => postcard::from_bytes::<Payload>(body),
    };
    let p = match decoded {
        Ok(p) => p,
        // Only the state's fallible arrays raise serde's custom error (`memory::de_vec`).
        Err(postcard::Error::SerdeDeCustom) => return Err(Error::TooLarge { what: WHAT }),
        Err(_) => {
            return Err(Error::Checkpoint {
                problem: "payload does not decode",
            });
        }
    };
    Network::from_parts(p.config, p.state, NoiseRng::from_state(p.rng, p.rng_spare))
}

/// The checkpoint's content as pretty JSON, for inspection: `format_version`,
/// `config`, `state` (MODEL.md §1.1's keys, matrices row-major as flat arrays) and the
/// generator. Not a second format: load checkpoints with [`decode`].
#[cfg(feature = "json")]
pub fn to_json(net: &Network) -> String {
    let (rng, rng_spare) = net.rng().to_state();
    let doc = serde_json::json!({
        "format_version": FORMAT_VERSION,
        "config": net.config(),
        "state": net.state(),
        "rng": rng,
        "rng_spare": rng_spare,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

/// CRC-32 (IEEE 802.3, reflected, as zip and PNG use).
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            let mask = (crc & 1).wrapping_neg();
            crc = (crc >> 1) ^ (0xEDB8_8320 & mask);
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_the_standard_check_string() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }
}

//! Checkpoints: save at step t, load, continue — bit for bit the uninterrupted run;
//! every kind of bad file rejected with a named problem, never loaded as garbage.
#![cfg(feature = "checkpoint")]

use rrl_core::checkpoint::{self, FORMAT_VERSION};
use rrl_core::{Error, Network, NetworkConfig};

fn input(t: usize) -> [f32; 22] {
    let mut x = [0.0f32; 22];
    for (i, xi) in x.iter_mut().enumerate() {
        *xi = ((t * 31 + i * 17) % 97) as f32 / 97.0;
    }
    x
}

fn advance(net: &mut Network, from: usize, to: usize) -> Vec<usize> {
    (from..to)
        .map(|t| {
            net.step(&input(t), Some(if t % 9 == 0 { -1.0 } else { 0.8 }))
                .unwrap()
                .action
        })
        .collect()
}

#[test]
fn save_load_continue_equals_the_uninterrupted_run() {
    let mut a = Network::new(NetworkConfig::paper(), 21).unwrap();
    advance(&mut a, 0, 150);
    let bytes = checkpoint::encode(&a);
    let mut b = checkpoint::decode(&bytes).unwrap();
    assert_eq!(advance(&mut a, 150, 400), advance(&mut b, 150, 400));
    assert_eq!(a.state(), b.state());
    assert_eq!(a.rng(), b.rng());
}

fn corrupt(f: impl Fn(&mut Vec<u8>)) -> Error {
    let net = Network::new(NetworkConfig::with_sizes(5, 20, 3), 1).unwrap();
    let mut bytes = checkpoint::encode(&net);
    f(&mut bytes);
    checkpoint::decode(&bytes).expect_err("a bad checkpoint was accepted")
}

fn problem(e: Error) -> &'static str {
    match e {
        Error::Checkpoint { problem } => problem,
        other => panic!("expected Error::Checkpoint, got {other:?}"),
    }
}

#[test]
fn each_kind_of_bad_file_is_named() {
    assert!(problem(corrupt(|b| b[0] = b'X')).contains("magic"));
    assert!(problem(corrupt(|b| b.truncate(10))).contains("truncated header"));
    assert!(problem(corrupt(|b| b.truncate(b.len() - 1))).contains("truncated payload"));
    assert!(problem(corrupt(|b| b.push(0))).contains("trailing"));
    assert!(
        problem(corrupt(
            |b| b[8..10].copy_from_slice(&(FORMAT_VERSION + 1).to_le_bytes())
        ))
        .contains("version")
    );
    assert!(
        problem(corrupt(|b| {
            let n = b.len();
            b[n - 7] ^= 0x40;
        }))
        .contains("checksum")
    );
    assert!(problem(corrupt(|b| b.clear())).contains("magic"));
}

#[test]
fn a_payload_with_a_consistent_checksum_is_still_validated() {
    // Re-encode a state whose weights break the invariants: the decoder must refuse.
    let net = Network::new(NetworkConfig::with_sizes(5, 20, 3), 1).unwrap();
    let bytes = checkpoint::encode(&net);
    let mut body = bytes[24..].to_vec();
    // Flip a byte inside the payload, then fix the CRC so only validation can catch it.
    let mid = body.len() / 2;
    body[mid] ^= 0x01;
    let mut forged = bytes[..24].to_vec();
    forged[20..24].copy_from_slice(&checkpoint::crc32(&body).to_le_bytes());
    forged.extend_from_slice(&body);
    // Either it no longer decodes, or it decodes to a state that validation rejects, or
    // (if the flip hit a harmless bit) it is a valid network: never a panic or garbage.
    if let Ok(n) = checkpoint::decode(&forged) {
        assert!(n.state().validate(n.config()).is_ok());
    }
}

#[test]
fn every_single_byte_flip_is_rejected_or_harmless() {
    let net = Network::new(NetworkConfig::with_sizes(3, 8, 2), 4).unwrap();
    let bytes = checkpoint::encode(&net);
    for i in 0..bytes.len() {
        let mut b = bytes.clone();
        b[i] ^= 0xFF;
        assert!(
            checkpoint::decode(&b).is_err(),
            "flip at byte {i} was accepted"
        );
    }
}

#[cfg(feature = "std")]
#[test]
fn atomic_write_replaces_the_file_and_a_failed_write_leaves_it() {
    let dir = std::env::temp_dir().join(format!("rrl-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("net.rrl");
    let net = Network::new(NetworkConfig::paper(), 2).unwrap();
    checkpoint::write_atomic(&path, &checkpoint::encode(&net)).unwrap();
    let loaded = checkpoint::decode(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(loaded.state(), net.state());
    // A write into a missing directory fails and touches nothing else.
    let missing = dir.join("no-such-dir").join("net.rrl");
    assert!(checkpoint::write_atomic(&missing, b"x").is_err());
    assert_eq!(std::fs::read(&path).unwrap(), checkpoint::encode(&net));
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(Result::ok)
        .collect();
    assert_eq!(leftovers.len(), 1, "a temporary file was left behind");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(feature = "json")]
#[test]
fn the_json_export_holds_the_spec_keys_and_round_trips_the_state() {
    let mut net = Network::new(NetworkConfig::with_sizes(4, 10, 3), 3).unwrap();
    advance_small(&mut net);
    let doc: serde_json::Value = serde_json::from_str(&checkpoint::to_json(&net)).unwrap();
    assert_eq!(doc["format_version"], FORMAT_VERSION);
    for key in [
        "w_in",
        "mask_in",
        "w_out",
        "mask_out",
        "elig_in",
        "elig_out",
        "max_z",
        "pred_w",
        "pred_trace",
        "solid",
        "g",
        "p",
        "has_prev",
        "action",
    ] {
        assert!(doc["state"].get(key).is_some(), "{key} missing");
    }
    let state: rrl_core::NetworkState = serde_json::from_value(doc["state"].clone()).unwrap();
    assert_eq!(&state, net.state());
}

#[cfg(feature = "json")]
fn advance_small(net: &mut Network) {
    for t in 0..20 {
        net.step(&[(t % 4) as f32 / 4.0; 4], Some(0.8)).unwrap();
    }
}

/// A version-1 checkpoint (written before `direct_punishment` existed: 22 x 40 x 6,
/// seed 3, saved after step 49 of `advance`) loads with the paper's rule and continues
/// as the build that wrote it did: these are the actions it took at steps 50-79.
#[test]
fn a_version_1_checkpoint_loads_and_continues_as_it_was_saved() {
    let bytes = include_bytes!("data/checkpoint_v1.rrl");
    assert_eq!(u16::from_le_bytes([bytes[8], bytes[9]]), 1);
    let mut net = checkpoint::decode(bytes).unwrap();
    assert_eq!(net.config().direct_punishment, 0.0);
    assert_eq!(net.config().n_features, 40);
    let expected = [
        2, 4, 5, 3, 2, 2, 0, 2, 5, 1, 2, 2, 4, 2, 4, 2, 4, 2, 5, 2, 4, 2, 1, 4, 1, 4, 2, 5, 1, 0,
    ];
    assert_eq!(advance(&mut net, 50, 80), expected);
    // Saved again, it is a version-2 checkpoint that decodes to the same network.
    let again = checkpoint::encode(&net);
    assert_eq!(u16::from_le_bytes([again[8], again[9]]), FORMAT_VERSION);
    assert_eq!(checkpoint::decode(&again).unwrap().state(), net.state());
}

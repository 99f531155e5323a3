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
    assert_eq!(checkpoint::try_encode(&a).unwrap(), bytes);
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

/// A fresh folder under the system's temporary one, named for the test.
#[cfg(feature = "std")]
fn scratch_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rrl-ckpt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[cfg(all(feature = "std", unix))]
fn mkfifo(path: &std::path::Path) {
    let ok = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .unwrap();
    assert!(ok.success());
}

#[cfg(all(feature = "std", unix))]
#[test]
fn loading_reads_only_regular_files_and_only_the_bytes_the_header_promises() {
    use checkpoint::LoadError;
    let dir = scratch_dir("load");
    // A device and a pipe without a writer: refused before anything is read (reading
    // /dev/zero whole ran out of memory; opening the pipe blocked forever).
    let fifo = dir.join("pipe.rrl");
    mkfifo(&fifo);
    for path in [std::path::Path::new("/dev/zero"), &fifo, &dir] {
        match checkpoint::load(path) {
            Err(LoadError::Io(e)) => assert!(e.to_string().contains("not a regular file")),
            other => panic!("{}: {:?}", path.display(), other.map(|_| ())),
        }
    }
    // 64 GiB (sparse) behind a bad magic, or behind a header whose length the file
    // does not hold: refused from the header alone.
    let big = dir.join("big.rrl");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(64 << 30).unwrap();
    let bad = |path: &std::path::Path| match checkpoint::load(path) {
        Err(LoadError::Invalid(Error::Checkpoint { problem })) => problem,
        other => panic!("{:?}", other.map(|_| ())),
    };
    assert!(bad(&big).contains("bad magic"));
    let net = Network::new(NetworkConfig::with_sizes(3, 8, 2), 0).unwrap();
    let mut bytes = checkpoint::encode(&net);
    bytes[12..20].copy_from_slice(&(1u64 << 40).to_le_bytes());
    std::fs::write(&big, &bytes).unwrap();
    assert!(bad(&big).contains("truncated payload"));
    bytes[12..20].copy_from_slice(&2u64.to_le_bytes());
    std::fs::write(&big, &bytes).unwrap();
    assert!(bad(&big).contains("trailing bytes"));
    let good = dir.join("good.rrl");
    checkpoint::write_atomic(&good, &checkpoint::encode(&net)).unwrap();
    assert_eq!(checkpoint::load(&good).unwrap().state(), net.state());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(all(feature = "std", unix))]
#[test]
fn saving_through_a_symlink_replaces_its_target_and_a_pipe_is_refused() {
    let dir = scratch_dir("links");
    let net = Network::new(NetworkConfig::with_sizes(3, 8, 2), 0).unwrap();
    let bytes = checkpoint::encode(&net);
    std::fs::create_dir(dir.join("real")).unwrap();
    let target = dir.join("real").join("net.rrl");
    std::fs::write(&target, b"old").unwrap();
    let link = dir.join("net.rrl");
    std::os::unix::fs::symlink("real/net.rrl", &link).unwrap();
    checkpoint::write_atomic(&link, &bytes).unwrap();
    assert!(
        std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink()
    );
    assert_eq!(std::fs::read(&target).unwrap(), bytes);
    // A dangling link: the file it names is created.
    let dangling = dir.join("later.rrl");
    std::os::unix::fs::symlink("real/later.rrl", &dangling).unwrap();
    checkpoint::write_atomic(&dangling, &bytes).unwrap();
    assert_eq!(
        std::fs::read(dir.join("real").join("later.rrl")).unwrap(),
        bytes
    );
    // A pipe or a folder at the path is left as it is.
    let fifo = dir.join("pipe.rrl");
    mkfifo(&fifo);
    assert!(checkpoint::write_atomic(&fifo, &bytes).is_err());
    assert!(checkpoint::write_atomic(&dir.join("real"), &bytes).is_err());
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(all(feature = "std", target_os = "linux"))]
#[test]
fn a_save_removes_the_temporary_files_of_saves_that_were_killed() {
    let dir = scratch_dir("stale");
    // A process id above Linux's maximum (2^22) never runs; 1 always does.
    let dead = dir.join(".net.rrl.tmp-99999999-0");
    let live = dir.join(".net.rrl.tmp-1-0");
    let other = dir.join(".other.rrl.tmp-99999999-0");
    for p in [&dead, &live, &other] {
        std::fs::write(p, b"partial").unwrap();
    }
    let net = Network::new(NetworkConfig::with_sizes(3, 8, 2), 0).unwrap();
    checkpoint::write_atomic(&dir.join("net.rrl"), &checkpoint::encode(&net)).unwrap();
    assert!(!dead.exists(), "a dead save's temporary file was kept");
    assert!(live.exists() && other.exists());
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

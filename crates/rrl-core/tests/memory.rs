//! Sizes that validate but need more memory than the process may have are
//! `Error::TooLarge`, not an abort ("memory allocation failed"). The checks run in a
//! child process under an address-space limit (`ulimit -v`), so that a failure aborts
//! the child, not the test harness, and nothing depends on the machine's memory.

#![cfg(target_os = "linux")]

use std::process::Command;

use rrl_core::{Error, Network, NetworkConfig};

/// Runs the ignored test `name` of this binary in a child limited to `kib` KiB of
/// address space; passes when the child passed.
fn in_limited_child(name: &str, kib: u64) {
    let exe = std::env::current_exe().unwrap();
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {kib} && exec \"$0\" --exact {name} --ignored --test-threads=1"
        ))
        .arg(exe)
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() && text.contains("1 passed"),
        "child {name}: {:?}\n{text}",
        out.status
    );
}

#[test]
fn networks_too_large_for_memory_are_errors_not_aborts() {
    in_limited_child("child_too_large_networks", 1 << 19);
}

#[test]
#[ignore = "run by networks_too_large_for_memory_are_errors_not_aborts under a memory limit"]
fn child_too_large_networks() {
    for (n_in, n_feat, n_act) in [(1, 1 << 28, 1), (1 << 14, 1 << 14, 6), (6, 1 << 25, 8)] {
        let c = NetworkConfig::with_sizes(n_in, n_feat, n_act);
        assert_eq!(c.validate(), Ok(()));
        match Network::new(c, 0) {
            Err(Error::TooLarge { .. }) => {}
            other => panic!("{n_in} x {n_feat} x {n_act}: {:?}", other.map(|_| ())),
        }
    }
    // A network that fits, whose copies do not: clones until memory runs out, then
    // ballast up to the last 16 MiB, and neither a clone nor a checkpoint fits.
    let net = Network::new(NetworkConfig::with_sizes(1 << 8, 1 << 14, 6), 0).unwrap();
    let mut held = Vec::new();
    let err = loop {
        match net.try_clone() {
            Ok(n) => held.push(n),
            Err(e) => break e,
        }
    };
    assert!(matches!(err, Error::TooLarge { .. }), "{err}");
    assert!(net.try_state().is_ok());
    let mut ballast: Vec<Vec<u8>> = Vec::new();
    loop {
        let mut chunk = Vec::new();
        if chunk.try_reserve_exact(16 << 20).is_err() {
            break;
        }
        ballast.push(chunk);
    }
    assert!(matches!(net.try_clone(), Err(Error::TooLarge { .. })));
    #[cfg(feature = "checkpoint")]
    assert!(matches!(
        rrl_core::checkpoint::try_encode(&net),
        Err(Error::TooLarge { .. })
    ));
    drop((held, ballast));
    assert!(net.try_clone().is_ok());
}

//! Bit-exactness is a contract: a short run from seed 0 is pinned here, so that any
//! change to the arithmetic (an operation reordered, a fused multiply-add, a different
//! generator) shows. If a change is deliberate, update the constants and say so in
//! CHANGELOG.md.

use rrl_core::{Network, NetworkConfig, NetworkState};

/// FNV-1a over the bits of every value in the state.
fn fingerprint(s: &NetworkState) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: u32| {
        for b in x.to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for v in [
        &s.w_in,
        &s.w_out,
        &s.elig_in,
        &s.elig_out,
        &s.max_z,
        &s.pred_w,
        &s.pred_trace,
        &s.solid,
        &s.g,
    ] {
        v.iter().for_each(|x| eat(x.to_bits()));
    }
    s.mask_in
        .iter()
        .chain(&s.mask_out)
        .for_each(|&m| eat(u32::from(m)));
    eat(s.p.to_bits());
    eat(s.action as u32);
    h
}

fn golden_run() -> (Vec<usize>, u64) {
    let mut net = Network::new(NetworkConfig::paper(), 0).unwrap();
    let mut actions = Vec::new();
    let mut reward = None;
    for t in 0..200u32 {
        // A deterministic, input-dependent stand-in for a world: a "wall" sweeps past.
        let d = (t % 40) as f32 / 40.0;
        let mut x = [0.0f32; 22];
        x[0] = f32::from(u8::from(t % 40 == 39));
        for (k, xi) in x[2..].iter_mut().enumerate() {
            let c = (k % 4) as f32 / 3.0;
            *xi = libm::expf(-(d - c) * (d - c) * 4.5);
        }
        let a = net.step(&x, reward).unwrap().action;
        reward = Some(if x[0] > 0.0 || a >= 3 { -1.0 } else { 0.8 });
        actions.push(a);
    }
    (actions, fingerprint(net.state()))
}

#[test]
fn seed_0_run_is_pinned_bit_for_bit() {
    let (actions, print) = golden_run();
    let head: Vec<usize> = actions[..24].to_vec();
    assert_eq!(head, GOLDEN_HEAD, "first actions changed");
    assert_eq!(
        actions.iter().sum::<usize>(),
        GOLDEN_ACTION_SUM,
        "action sequence changed"
    );
    assert_eq!(
        print, GOLDEN_FINGERPRINT,
        "state bits changed: {print:#018x}"
    );
}

#[test]
fn the_same_seed_gives_the_same_run() {
    assert_eq!(golden_run(), golden_run());
}

const GOLDEN_HEAD: [usize; 24] = [
    5, 4, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2,
];
const GOLDEN_ACTION_SUM: usize = 405;
const GOLDEN_FINGERPRINT: u64 = 0xaad4_5f61_7e69_2fde;

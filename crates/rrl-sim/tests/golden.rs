//! Golden rollout: pins the arithmetic of motion and sensing. If this fails after
//! a deliberate change (or a rapier/parry upgrade), re-measure and update the pin.

use rrl_sim::{Arena, CarConfig, World};

fn fnv1a(bits: impl IntoIterator<Item = u32>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for b in bits {
        for byte in b.to_le_bytes() {
            h ^= u64::from(byte);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

fn rollout_hash(arena: &str, seed: u64, noisy: bool, slide: bool) -> u64 {
    let mut config = CarConfig {
        slide,
        ..CarConfig::default()
    };
    if noisy {
        for s in &mut config.sonars {
            s.noise_sigma = 0.01;
            s.dropout = 0.02;
        }
    }
    let mut w = World::new(&Arena::builtin(arena).unwrap(), config, seed).unwrap();
    let mut bits = Vec::new();
    for t in 0..200usize {
        let o = w.step((t * 7 + t / 5) % 6).unwrap();
        bits.extend([o.pose.x, o.pose.y, o.pose.heading].map(f32::to_bits));
        bits.extend(o.reading.sonar.map(f32::to_bits));
        bits.push(u32::from(o.bumper_front) | (u32::from(o.bumper_rear) << 1));
    }
    fnv1a(bits)
}

#[test]
fn golden_rollouts_are_unchanged() {
    let got = [
        rollout_hash("room", 2024, false, true),
        rollout_hash("lab", 7, true, true),
    ];
    println!("golden: {got:#018x?}");
    assert_eq!(got, GOLDEN, "the simulator's arithmetic changed");
}

/// Without sliding, the car stops at every first contact, exactly as before sliding
/// existed: these are the pins of that simulator.
#[test]
fn golden_rollouts_without_sliding_are_unchanged() {
    let got = [
        rollout_hash("room", 2024, false, false),
        rollout_hash("lab", 7, true, false),
    ];
    assert_eq!(got, GOLDEN_STOP, "the simulator's arithmetic changed");
}

const GOLDEN: [u64; 2] = [0x0670_9590_a821_6b2a, 0xbd34_966c_c87a_5874];
const GOLDEN_STOP: [u64; 2] = [0x232b_0818_cab0_0ca1, 0x5a5a_324e_1136_53b8];

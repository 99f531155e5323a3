//! Demonstrators and the demonstrated closed loop (MODEL.md §1.3).

use rrl_core::{Network, NetworkConfig};
use rrl_sim::closed_loop::{self, Demonstration, LoopConfig};
use rrl_sim::demonstrator::demonstrator_rng;
use rrl_sim::{Arena, CarConfig, Coding, Demonstrator, Reading, Teacher, World};

fn reading(front: bool, sonar: [f32; 5]) -> Reading {
    Reading {
        bumper_front: front,
        bumper_rear: false,
        sonar,
    }
}

#[test]
fn wander_reverses_after_a_bump_turns_to_the_open_side_and_goes_straight_otherwise() {
    let d = Demonstrator {
        epsilon: 0.0,
        ..Demonstrator::wander()
    };
    let mut rng = demonstrator_rng(0);
    // Front bump, the left more open: reverse with the nose turning left (RR).
    assert_eq!(
        d.choose(None, &reading(true, [3.0, 0.2, 0.5, 3.0, 3.0]), &mut rng),
        5
    );
    // ... the right more open: LR.
    assert_eq!(
        d.choose(None, &reading(true, [0.5, 0.2, 3.0, 3.0, 3.0]), &mut rng),
        3
    );
    // Near the front, the right more open: right forward.
    assert_eq!(
        d.choose(
            Some(1),
            &reading(false, [0.9, 1.0, 2.0, 3.0, 3.0]),
            &mut rng
        ),
        2
    );
    // After LR, RF: go on turning away.
    assert_eq!(d.choose(Some(3), &reading(false, [3.0; 5]), &mut rng), 2);
    // Open ahead: straight forward.
    assert_eq!(d.choose(Some(1), &reading(false, [3.0; 5]), &mut rng), 1);
}

#[test]
fn demonstrators_parse_from_toml_and_bad_ones_are_refused() {
    let d = Demonstrator::from_toml_str(
        "epsilon = 0.2\n[[rules]]\nwhen = { hit = \"any\" }\naction = \"reverse_open\"\n\
         [[rules]]\nwhen = \"otherwise\"\naction = 1\n",
    )
    .unwrap();
    assert_eq!(d.rules.len(), 2);
    let bad = Demonstrator::from_toml_str("[[rules]]\nwhen = \"otherwise\"\naction = 6\n");
    assert!(bad.unwrap_err().to_string().contains("rules[0].action"));
    assert!(Demonstrator::from_toml_str("epsilon = 2.0\nrules = []\n").is_err());
    assert!(Demonstrator::builtin("nobody").is_err());
    assert_eq!(
        Demonstrator::builtin("wander").unwrap(),
        Demonstrator::wander()
    );
}

fn world_net() -> (World, Network, Coding) {
    let arena = Arena::builtin("room").unwrap();
    let world = World::new(&arena, CarConfig::default(), 7).unwrap();
    let net = Network::new(NetworkConfig::paper(), 7).unwrap();
    (world, net, Coding::default())
}

#[test]
fn a_demonstrated_run_logs_who_drove_and_none_is_the_plain_loop() {
    let cfg = LoopConfig {
        steps: 200,
        episode_steps: None,
        record_g: false,
    };
    let schedule = Teacher::exploration().into();
    let (mut w1, mut n1, coding) = world_net();
    let plain = closed_loop::run(&mut w1, &mut n1, &coding, &schedule, &cfg).unwrap();
    let (mut w2, mut n2, _) = world_net();
    let none =
        closed_loop::run_demonstrated(&mut w2, &mut n2, &coding, &schedule, &cfg, None).unwrap();
    assert_eq!(plain, none);
    assert!(plain.demonstrated.iter().all(|d| !d));

    let demo = Demonstration {
        demonstrator: Demonstrator::wander(),
        steps: 120,
        reward: 0.5,
        seed: 3,
    };
    let (mut w3, mut n3, _) = world_net();
    let log =
        closed_loop::run_demonstrated(&mut w3, &mut n3, &coding, &schedule, &cfg, Some(&demo))
            .unwrap();
    assert_eq!(log.len(), 200);
    assert_eq!(log.demonstrated.iter().filter(|d| **d).count(), 120);
    assert!(log.demonstrated[..120].iter().all(|d| *d));
    // Wander drives mostly straight forward in the room.
    let sf = log.action[..120].iter().filter(|a| **a == 1).count();
    assert!(sf > 40, "SF {sf} of 120");
}

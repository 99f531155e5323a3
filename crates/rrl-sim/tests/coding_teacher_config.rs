//! Sensor coding by hand-computed values, teachers by (hit, action) tables, config errors.

use rrl_sim::{Arena, CarConfig, Coding, Reading, SimError, Teacher, World};

fn reading(front: bool, rear: bool, sonar: [f32; 5]) -> Reading {
    Reading {
        bumper_front: front,
        bumper_rear: rear,
        sonar,
    }
}

#[test]
fn coding_k4_dmax3_by_hand() {
    // Centres 0, 1, 2, 3 m; sigma = 0.5 m, so unit k = exp(-2 (d - k)^2).
    let c = Coding::new(4, 3.0).unwrap();
    assert_eq!(c.n_inputs(), 22);
    let mut out = [0.0f32; 22];
    c.encode(&reading(false, true, [0.0, 1.5, 3.0, 0.5, 9.0]), &mut out)
        .unwrap();
    let e = |x: f32| (-2.0 * x * x).exp();
    let expected: [f32; 22] = [
        0.0,
        1.0, //
        1.0,
        e(1.0),
        e(2.0),
        e(3.0), // d = 0
        e(1.5),
        e(0.5),
        e(0.5),
        e(1.5), // d = 1.5: 0.011109, 0.606531, 0.606531, 0.011109
        e(3.0),
        e(2.0),
        e(1.0),
        1.0, // d = 3
        e(0.5),
        e(0.5),
        e(1.5),
        e(2.5), // d = 0.5
        e(3.0),
        e(2.0),
        e(1.0),
        1.0, // beyond d_max codes as d_max
    ];
    for (i, (a, b)) in out.iter().zip(expected).enumerate() {
        assert!((a - b).abs() < 1e-6, "unit {i}: {a} vs {b}");
    }
    assert!((out[7] - 0.606_530_7).abs() < 1e-6 && (out[6] - 0.011_108_996).abs() < 1e-7);
    assert!(matches!(
        c.encode(&Reading::default(), &mut [0.0; 21]),
        Err(SimError::BufferSize { .. })
    ));
    assert!(Coding::new(1, 3.0).is_err() && Coding::new(4, f32::NAN).is_err());
}

#[test]
fn shipped_policies_table() {
    let (none, front, rear) = (
        reading(false, false, [3.0; 5]),
        reading(true, false, [3.0; 5]),
        reading(false, true, [3.0; 5]),
    );
    // (policy, [R for no hit, actions 0..6], [R for a hit with actions 0..6])
    let table: [(&str, [f32; 6], [f32; 6]); 5] = [
        ("policy1", [0.0; 6], [-1.0; 6]),
        ("policy2", [0.8; 6], [0.0; 6]),
        ("policy3a", [0.8; 6], [-0.4; 6]),
        ("policy3b", [0.8; 6], [-1.0; 6]),
        ("exploration", [0.1, 0.3, 0.1, -0.8, -0.8, -0.8], [-1.0; 6]),
    ];
    for (name, free, hit) in table {
        let t = Teacher::builtin(name).unwrap();
        for a in 0..6 {
            assert_eq!(t.reinforcement(a, &none), free[a], "{name} action {a}");
            assert_eq!(
                t.reinforcement(a, &front),
                hit[a],
                "{name} front hit, action {a}"
            );
            assert_eq!(
                t.reinforcement(a, &rear),
                hit[a],
                "{name} rear hit, action {a}"
            );
        }
    }
    assert_eq!(Teacher::builtin("3B").unwrap(), Teacher::policy3b());
    assert!(Teacher::builtin("policy9").is_err());
}

#[test]
fn teacher_from_toml_with_every_condition() {
    let t = Teacher::from_toml_str(
        r#"
        [[rules]]
        when = { hit = "rear" }
        r = -0.5
        [[rules]]
        when = { sonar = { index = 1, op = "<", metres = 0.5 } }
        r = -0.2
        [[rules]]
        when = { actions = [3, 5] }
        r = -0.1
        [[rules]]
        when = { action_class = "forward_turn" }
        r = 0.1
        [[rules]]
        when = "otherwise"
        r = 0.7
        "#,
    )
    .unwrap();
    assert_eq!(t.reinforcement(1, &reading(false, true, [3.0; 5])), -0.5);
    assert_eq!(
        t.reinforcement(1, &reading(true, false, [3.0, 0.3, 3.0, 3.0, 3.0])),
        -0.2
    );
    assert_eq!(t.reinforcement(5, &reading(false, false, [3.0; 5])), -0.1);
    assert_eq!(t.reinforcement(2, &reading(false, false, [3.0; 5])), 0.1);
    assert_eq!(t.reinforcement(4, &reading(false, false, [3.0; 5])), 0.7);
    assert!(Teacher::from_toml_str("[[rules]]\nwhen = { actions = [7] }\nr = 1.0\n").is_err());
    assert!(
        Teacher::from_toml_str(
            "[[rules]]\nwhen = { sonar = { index = 5, op = \">\", metres = 1.0 } }\nr = 1.0\n"
        )
        .is_err()
    );
}

#[test]
fn bad_config_values_are_typed_errors_naming_the_field() {
    let arena = Arena::builtin("room").unwrap();
    let field = |c: CarConfig| match World::new(&arena, c, 0) {
        Err(SimError::InvalidConfig { field, .. }) => field,
        other => panic!("expected InvalidConfig, got {other:?}"),
    };
    assert_eq!(
        field(CarConfig {
            speed: -0.1,
            ..CarConfig::default()
        }),
        "speed"
    );
    assert_eq!(
        field(CarConfig {
            speed: f32::NAN,
            ..CarConfig::default()
        }),
        "speed"
    );
    assert_eq!(
        field(CarConfig {
            speed: CarConfig::MAX_SPEED * 2.0,
            ..CarConfig::default()
        }),
        "speed"
    );
    assert_eq!(
        field(CarConfig {
            segments: 0,
            ..CarConfig::default()
        }),
        "segments"
    );
    let mut c = CarConfig::default();
    c.sonars[1].n_rays = 0;
    assert_eq!(field(c), "sonars[1].n_rays");
    let mut c = CarConfig::default();
    c.sonars[4].d_min = 5.0;
    assert_eq!(field(c), "sonars[4].d_min");
    let mut w = World::new(&arena, CarConfig::default(), 0).unwrap();
    assert!(matches!(w.step(6), Err(SimError::InvalidAction(6))));
}

#[test]
fn vec_world_steps_like_single_worlds() {
    let arena = Arena::builtin("lab").unwrap();
    let mut v = rrl_sim::VecWorld::new(&arena, CarConfig::default(), 3, 10).unwrap();
    let mut singles: Vec<_> = (0..3)
        .map(|i| World::new(&arena, CarConfig::default(), 10 + i).unwrap())
        .collect();
    let mut outcomes = [rrl_sim::StepOutcome::default(); 3];
    for t in 0..50 {
        let actions = [t % 6, (t + 1) % 6, (t * 5) % 6];
        v.step(&actions, &mut outcomes).unwrap();
        for i in 0..3 {
            assert_eq!(outcomes[i], singles[i].step(actions[i]).unwrap());
        }
    }
    let coding = Coding::default();
    let mut obs = vec![0.0; 3 * coding.n_inputs()];
    v.encode(&coding, &mut obs).unwrap();
    assert!(v.step(&[0, 1], &mut outcomes).is_err());
    assert!(v.step(&[0, 1, 6], &mut outcomes).is_err());
}

#[test]
fn vec_world_step_active_leaves_inactive_worlds_alone() {
    let arena = Arena::builtin("room").unwrap();
    let mut v = rrl_sim::VecWorld::new(&arena, CarConfig::default(), 2, 3).unwrap();
    let mut single = World::new(&arena, CarConfig::default(), 3).unwrap();
    let parked = v.worlds()[1].snapshot();
    let mut outcomes = [rrl_sim::StepOutcome::default(); 2];
    for t in 0..20 {
        // world 1 is inactive: its (invalid) action is ignored, it does not move
        v.step_active(&[t % 6, 99], &[true, false], &mut outcomes)
            .unwrap();
        assert_eq!(outcomes[0], single.step(t % 6).unwrap());
        assert_eq!(outcomes[1], rrl_sim::StepOutcome::default());
    }
    assert_eq!(v.worlds()[1].snapshot(), parked);
    assert!(
        v.step_active(&[6, 0], &[true, true], &mut outcomes)
            .is_err()
    );
    assert!(v.step_active(&[0, 0], &[true], &mut outcomes).is_err());
}

#[cfg(feature = "serde")]
#[test]
fn configs_deserialise_with_defaults_for_missing_fields() {
    let c: CarConfig = toml::from_str("speed = 0.5\nsteering_deg = 20\n").unwrap();
    assert_eq!(
        c,
        CarConfig {
            speed: 0.5,
            steering_deg: 20.0,
            ..CarConfig::default()
        }
    );
    c.validate().unwrap();
    let s: rrl_sim::SonarConfig = toml::from_str("n_rays = 3\nlayer = \"tall\"\n").unwrap();
    assert_eq!(
        (s.n_rays, s.layer, s.cone_deg),
        (3, rrl_sim::SonarLayer::Tall, 30.0)
    );
    let coding: Coding = toml::from_str("k = 6\nd_max = 2.5\n").unwrap();
    assert_eq!(coding.n_inputs(), 32);
}

#[test]
fn teacher_rewards_beyond_the_networks_bound_are_refused_naming_the_rule() {
    // The network refuses |R| > 1e6 (MAX_REWARD): such a rule stopped a run at its
    // first hit without saying which rule it was.
    for r in ["-1e7", "1000000.5", "3e38"] {
        let text = format!(
            "[[rules]]\nwhen = {{ hit = \"front\" }}\nr = 0.5\n[[rules]]\nwhen = {{ hit = \"any\" }}\nr = {r}\n"
        );
        match Teacher::from_toml_str(&text) {
            Err(SimError::InvalidConfig { field, .. }) => assert_eq!(field, "rules[1].r"),
            other => panic!("r = {r}: {other:?}"),
        }
    }
    let ok = "[[rules]]\nwhen = \"otherwise\"\nr = -1e6\n";
    assert!(Teacher::from_toml_str(ok).is_ok());
}

#[test]
fn teacher_toml_errors_are_teacher_errors_not_arena_errors() {
    let e = Teacher::from_toml_str("[[rules]\nr = 1").unwrap_err();
    assert!(matches!(e, SimError::TeacherSyntax(_)), "{e:?}");
    assert!(e.to_string().starts_with("teacher rules: "), "{e}");
    assert!(e.to_string().contains("line 1"), "{e}");
}

#[test]
fn a_faulty_reading_is_named_as_a_reading_not_a_config() {
    let coding = Coding::default();
    let mut out = [0.0; 22];
    for (sonar, bad) in [(0, f32::NAN), (3, -1.0), (4, f32::INFINITY)] {
        let mut ranges = [1.0; 5];
        ranges[sonar] = bad;
        let e = coding
            .encode(&reading(false, false, ranges), &mut out)
            .unwrap_err();
        assert!(
            matches!(e, SimError::InvalidReading { sonar: s } if s == sonar),
            "{e:?}"
        );
    }
}

#[test]
fn vec_world_worlds_share_the_scene_and_step_like_single_worlds_with_noise() {
    let arena = Arena::builtin("clutter").unwrap();
    let mut config = CarConfig::default();
    config.sonars.iter_mut().for_each(|s| {
        s.noise_sigma = 0.05;
        s.dropout = 0.1;
    });
    let mut v = rrl_sim::VecWorld::new(&arena, config.clone(), 4, 7).unwrap();
    let mut outcomes = [rrl_sim::StepOutcome::default(); 4];
    let mut singles: Vec<_> = (0..4)
        .map(|i| World::new(&arena, config.clone(), 7 + i).unwrap())
        .collect();
    for t in 0..40 {
        let actions = [t % 6, (t + 2) % 6, (t * 5) % 6, 1];
        v.step(&actions, &mut outcomes).unwrap();
        for i in 0..4 {
            assert_eq!(outcomes[i], singles[i].step(actions[i]).unwrap());
        }
    }
    // A count no memory holds is an error, not an abort.
    match rrl_sim::VecWorld::new(&arena, config, usize::MAX / 2, 0) {
        Err(SimError::TooLarge { what }) => assert_eq!(what, "num_worlds"),
        other => panic!("{:?}", other.map(|v| v.len())),
    }
}

/// MODEL.md §2's one `d_max`: a coding's range becomes every sonar's, and the sonars
/// then read that range when nothing echoes (the coding's last unit).
#[test]
fn a_codings_range_is_the_sonars_range() {
    let coding = Coding::new(4, 1.5).unwrap();
    let mut car = CarConfig::default();
    car.sonars[2].d_min = 0.2;
    let car = car.with_coding_range(&coding);
    assert!(car.sonars.iter().all(|s| s.d_max == 1.5));
    assert_eq!(car.sonars[2].d_min, 0.2, "only the range changes");
    car.validate().unwrap();
    let mut out = vec![0.0f32; coding.n_inputs()];
    coding
        .encode(&reading(false, false, [car.sonars[0].d_max; 5]), &mut out)
        .unwrap();
    assert_eq!(out[2 + coding.k - 1], 1.0, "no echo is the last unit");
}

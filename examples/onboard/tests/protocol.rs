//! The line protocol and the fault policy, driven through the library: tables of
//! lines and what they parse to or which fault they carry.

use rrl_core::coding::SensorCoding;
use rrl_core::{Network, NetworkConfig};
use rrl_onboard::cli::{self, Command};
use rrl_onboard::controller::{Controller, FaultAction, Outcome};
use rrl_onboard::protocol::{Fault, FaultKind, Frame, MAX_LINE, Request, parse, write_action};

fn frame(bf: bool, br: bool, sonar: [f32; 5], reward: Option<f32>) -> Request {
    Request::Frame(Frame {
        bumper_front: bf,
        bumper_rear: br,
        sonar,
        reward,
        demo: None,
    })
}

fn controller(fault_action: FaultAction) -> Controller {
    let net = Network::new(NetworkConfig::paper(), 0).unwrap();
    Controller::new(net, SensorCoding::default(), fault_action).unwrap()
}

#[test]
fn good_lines_parse_to_requests() {
    let table: &[(&[u8], Request)] = &[
        (
            b"F 0 0 1 2 3 0.5 10 -",
            frame(false, false, [1.0, 2.0, 3.0, 0.5, 10.0], None),
        ),
        (
            b"F 1 0 0 0.25 3 3 3 -1",
            frame(true, false, [0.0, 0.25, 3.0, 3.0, 3.0], Some(-1.0)),
        ),
        (
            b"  F\t0 1 1e0 2 3 4 5 0.8  \r",
            frame(false, true, [1.0, 2.0, 3.0, 4.0, 5.0], Some(0.8)),
        ),
        (b"R", Request::Reset),
        (b"S\r", Request::Save),
        (b" Q ", Request::Quit),
        (b"", Request::Ignore),
        (b"   \r", Request::Ignore),
        (b"# a comment", Request::Ignore),
        (b"  # F 0 0 1 2 3 4 5 -", Request::Ignore),
        (b"# caf\xe9 (latin-1)", Request::Ignore),
        (b"\t#\xff\xfe\r", Request::Ignore),
    ];
    for (line, expected) in table {
        let text = String::from_utf8_lossy(line);
        assert_eq!(parse(line), Ok(*expected), "line {text:?}");
    }
}

#[test]
fn faulty_sensor_values_parse_and_are_left_to_the_controller() {
    let Ok(Request::Frame(f)) = parse(b"F 0 0 nan inf -1 -inf 1 NaN") else {
        panic!("a frame with NaN/inf/negative ranges parses");
    };
    assert!(f.sonar[0].is_nan() && f.sonar[1] == f32::INFINITY && f.sonar[2] == -1.0);
    assert!(f.reward.is_some_and(f32::is_nan));
}

#[test]
fn bad_lines_carry_their_fault() {
    let long = vec![b'F'; MAX_LINE + 1];
    let table: &[(&[u8], Fault)] = &[
        (b"F 2 0 1 2 3 4 5 -", Fault::Bumper { field: 1 }),
        (b"F 0 -1 1 2 3 4 5 -", Fault::Bumper { field: 2 }),
        (b"F 0.0 0 1 2 3 4 5 -", Fault::Bumper { field: 1 }),
        (b"F 0 0 1 2 x 4 5 -", Fault::Number { field: 5 }),
        (b"F 0 0 1 2 3 4 5 none", Fault::Number { field: 8 }),
        (b"F 0 0 1,5 2 3 4 5 -", Fault::Number { field: 3 }),
        (
            b"F 0 0 1 2 3 4 5",
            Fault::Fields {
                expected: 9,
                got: 8,
            },
        ),
        (b"F 0 0 1 2 3 4 5 - 7", Fault::Demo),
        (
            b"F 0 0 1 2 3 4 5 - 1 7",
            Fault::Fields {
                expected: 9,
                got: 11,
            },
        ),
        (
            b"F",
            Fault::Fields {
                expected: 9,
                got: 1,
            },
        ),
        (
            b"R now",
            Fault::Fields {
                expected: 1,
                got: 2,
            },
        ),
        (b"f 0 0 1 2 3 4 5 -", Fault::Tag),
        (b"hello", Fault::Tag),
        (b"F0 0 1 2 3 4 5 -", Fault::Tag),
        (b"F 0 0 \xff 2 3 4 5 -", Fault::Encoding),
        (&long, Fault::Tag),
    ];
    for (line, expected) in table {
        let text = String::from_utf8_lossy(line);
        assert_eq!(parse(line), Err(*expected), "line {text:?}");
    }
}

#[test]
fn every_frame_is_answered_and_faults_are_counted_by_kind() {
    let mut ctl = controller(FaultAction::Hold);
    let table: &[(&[u8], Option<FaultKind>)] = &[
        (b"F 0 0 1 2 3 3 1 -", None),
        (b"F 0 0 1 2 3 3 1 0.8", None),
        (b"F 0 0 nan 2 3 3 1 0.8", Some(FaultKind::Sonar)),
        (b"F 0 0 1 inf 3 3 1 0.8", Some(FaultKind::Sonar)),
        (b"F 0 0 1 2 -0.5 -1 1 0.8", Some(FaultKind::Sonar)),
        (b"F 0 0 1 2 3 3 1 nan", Some(FaultKind::Reward)),
        (b"F 0 0 1 2 3 3 1 -inf", Some(FaultKind::Reward)),
        (b"F 0 3 1 2 3 3 1 0.8", Some(FaultKind::Bumper)),
        (b"F 0 0 1 2 3", Some(FaultKind::Fields)),
        (b"F 0 0 1 two 3 3 1 0.8", Some(FaultKind::Number)),
        (b"garbage", Some(FaultKind::Tag)),
        (b"F 0 0 1 2 3 3 1 \xfe", Some(FaultKind::Encoding)),
        (b"F 1 0 0.1 0.2 3 3 1 -1", None),
    ];
    for (line, expected) in table {
        let text = String::from_utf8_lossy(line);
        match ctl.handle_line(line) {
            Outcome::Action { action, fault } => {
                assert!(action < 6, "line {text:?}");
                assert_eq!(fault.map(|f| f.kind()), *expected, "line {text:?}");
            }
            other => panic!("line {text:?} answered {other:?}"),
        }
    }
    let f = ctl.faults();
    assert_eq!(f.get(FaultKind::Sonar), 3);
    assert_eq!(f.get(FaultKind::Reward), 2);
    assert_eq!(f.total(), 10);
    assert_eq!(ctl.frames(), table.len() as u64);
    assert!(
        ctl.network()
            .state()
            .w_in
            .iter()
            .chain(&ctl.network().state().w_out)
            .all(|w| w.is_finite()),
        "the network never sees NaN"
    );
}

#[test]
fn a_faulty_sonar_reads_as_no_echo_and_is_not_learned_from() {
    // The faulty frame is answered with the action for the same frame with the sonar
    // at d_max, and the weights do not change.
    let mut faulty = controller(FaultAction::Hold);
    let mut clean = controller(FaultAction::Hold);
    faulty.handle_line(b"F 0 0 1 2 3 3 1 -");
    clean.handle_line(b"F 0 0 1 2 3 3 1 -");
    let before = faulty.network().state().w_in.clone();
    let a = faulty.handle_line(b"F 0 0 1 nan 3 3 1 0.8");
    clean.handle_line(b"R"); // the fault resets the traces
    let b = clean.handle_line(b"F 0 0 1 3 3 3 1 0.8");
    let (Outcome::Action { action: a, fault }, Outcome::Action { action: b, .. }) = (a, b) else {
        panic!("frames are answered with actions");
    };
    assert_eq!(a, b);
    assert!(matches!(fault, Some(Fault::Sonar { sonar: 1, count: 1 })));
    assert_eq!(faulty.network().state().w_in, before);
    assert!(!faulty.network().state().has_prev);
}

#[test]
fn unusable_lines_get_the_fallback_action() {
    let mut fixed = controller(FaultAction::Fixed(rrl_core::actions::LR));
    assert_eq!(
        fixed.handle_line(b"nonsense"),
        Outcome::Action {
            action: 3,
            fault: Some(Fault::Tag)
        }
    );
    let mut hold = controller(FaultAction::Hold);
    assert!(matches!(
        hold.handle_line(b"nonsense"),
        Outcome::Action { action: 4, .. } // SR before any action
    ));
    let Outcome::Action { action: last, .. } = hold.handle_line(b"F 0 0 1 2 3 3 1 -") else {
        panic!()
    };
    assert!(matches!(
        hold.too_long(),
        Outcome::Action { action, fault: Some(Fault::TooLong) } if action == last
    ));
    assert_eq!(
        hold.handle_line(b"R 1").clone(),
        Outcome::Error(Fault::Fields {
            expected: 1,
            got: 2
        })
    );
}

#[test]
fn answers_are_formatted() {
    let mut out = Vec::new();
    write_action(&mut out, 1, None).unwrap();
    assert_eq!(out, b"A 1 SF");
    out.clear();
    write_action(&mut out, 5, Some(FaultKind::Sonar)).unwrap();
    assert_eq!(out, b"A 5 RR fault=sonar");
}

#[test]
fn command_line() {
    let args = |a: &[&str]| cli::parse(a.iter().map(|s| s.to_string()));
    let Ok(Command::Run(run)) = args(&[
        "--device",
        "/dev/ttyUSB0",
        "--checkpoint=ck.bin",
        "--save-every",
        "10",
        "--fault-action",
        "SR",
        "--seed",
        "7",
    ]) else {
        panic!()
    };
    assert_eq!(run.device.as_deref(), Some("/dev/ttyUSB0".as_ref()));
    assert_eq!(run.checkpoint.as_deref(), Some("ck.bin".as_ref()));
    assert_eq!((run.save_every, run.seed), (10, 7));
    assert_eq!(run.fault_action, FaultAction::Fixed(4));
    assert_eq!(args(&["-h"]), Ok(Command::Help));
    assert!(args(&["--save-every", "-1"]).is_err());
    assert!(args(&["--fault-action", "stop"]).is_err());
    assert!(args(&["--seed"]).is_err());
    assert!(args(&["--baud", "9600"]).is_err());
}

#[test]
fn a_frame_may_carry_a_demonstrated_action() {
    let demo = |d: Option<usize>| {
        Request::Frame(Frame {
            bumper_front: false,
            bumper_rear: false,
            sonar: [1.0, 2.0, 3.0, 3.0, 3.0],
            reward: Some(0.3),
            demo: d,
        })
    };
    assert_eq!(parse(b"F 0 0 1 2 3 3 3 0.3 LR").unwrap(), demo(Some(3)));
    assert_eq!(parse(b"F 0 0 1 2 3 3 3 0.3 5").unwrap(), demo(Some(5)));
    assert_eq!(parse(b"F 0 0 1 2 3 3 3 0.3 -").unwrap(), demo(None));
    assert_eq!(parse(b"F 0 0 1 2 3 3 3 0.3").unwrap(), demo(None));
    for bad in [&b"F 0 0 1 2 3 3 3 0.3 6"[..], b"F 0 0 1 2 3 3 3 0.3 lf"] {
        assert_eq!(parse(bad).unwrap_err(), Fault::Demo);
    }
    assert!(matches!(
        parse(b"F 0 0 1 2 3 3 3 0.3 SF x").unwrap_err(),
        Fault::Fields { got: 11, .. }
    ));
    // The controller takes the demonstrated action, and learns from it.
    let mut c = controller(FaultAction::Hold);
    for a in [4usize, 0, 2] {
        let line = format!("F 0 0 1 2 3 3 3 0.3 {a}");
        assert_eq!(
            c.handle_line(line.as_bytes()),
            Outcome::Action {
                action: a,
                fault: None
            }
        );
        assert!(c.demonstrated());
    }
    // Under a sonar fault: the demonstrated action, not learned from.
    assert!(matches!(
        c.handle_line(b"F 0 0 nan 2 3 3 3 0.3 RR"),
        Outcome::Action {
            action: 5,
            fault: Some(Fault::Sonar { .. })
        }
    ));
    c.handle_line(b"F 0 0 1 2 3 3 3 0.3 -");
    assert!(!c.demonstrated());
}

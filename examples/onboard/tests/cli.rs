//! The binary's command line, start-up errors and end of input, over plain pipes.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use rrl_onboard::protocol::BANNER;

const BIN: &str = env!("CARGO_BIN_EXE_rrl-onboard");

fn run(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A process that exits early closes its stdin: ignore the broken pipe.
    let _ = child.stdin.take().unwrap().write_all(input);
    child.wait_with_output().unwrap()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rrl-onboard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn help_version_and_bad_arguments() {
    let help = run(&["--help"], b"");
    assert!(help.status.success());
    let text = String::from_utf8(help.stdout).unwrap();
    for flag in [
        "--device",
        "--checkpoint",
        "--init",
        "--seed",
        "--save-every",
        "--fault-action",
        "PROTOCOL 1",
        "stty",
    ] {
        assert!(text.contains(flag), "--help mentions {flag}");
    }
    let version = run(&["-V"], b"");
    assert!(String::from_utf8_lossy(&version.stdout).contains("protocol 1"));
    for bad in [
        &["--frobnicate"][..],
        &["--save-every", "often"],
        &["--fault-action", "stop"],
        &["--seed"],
    ] {
        assert_eq!(run(bad, b"").status.code(), Some(2), "{bad:?}");
    }
}

#[test]
fn start_up_errors_exit_1_with_a_message() {
    let dir = scratch("startup");
    let corrupt = dir.join("corrupt.ckpt");
    std::fs::write(&corrupt, b"RRLCKPT\0 not really").unwrap();
    let regular = dir.join("frames.txt");
    std::fs::write(&regular, b"F 0 0 1 1 1 1 1 -\n").unwrap();
    let cases: [(&[&str], &str); 4] = [
        (&["--checkpoint", corrupt.to_str().unwrap()], "corrupt.ckpt"),
        (&["--init", "/nonexistent/sim.ckpt"], "sim.ckpt"),
        (&["--device", regular.to_str().unwrap()], "regular file"),
        (&["--device", "/nonexistent/ttyUSB0"], "ttyUSB0"),
    ];
    for (args, needle) in cases {
        let out = run(args, b"");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
    assert_eq!(
        std::fs::read(&corrupt).unwrap(),
        b"RRLCKPT\0 not really",
        "a checkpoint that does not load is never overwritten"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn end_of_input_saves_and_summarises() {
    let dir = scratch("eof");
    let ck = dir.join("robot.ckpt");
    let input = b"# frames from a log\nF 0 0 1 2 3 3 1 -\nF 0 0 1 1.5 3 3 1 0.8\n\nF 1 0 1 0.1 3 3 1 0.8\nF 0 0 1 2 3 3 1 -1";
    let out = run(&["--checkpoint", ck.to_str().unwrap()], input);
    let stdout = String::from_utf8(out.stdout).unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines[0], BANNER);
    assert_eq!(lines.len(), 1 + 4, "one answer per frame: {stdout}");
    assert!(lines[1..].iter().all(|l| l.starts_with("A ")), "{stdout}");
    assert!(stderr.contains("(end of input, frame 4)"), "{stderr}");
    assert!(
        stderr.contains("summary: frames=4 saves=1 faults: total=0"),
        "{stderr}"
    );
    let net = rrl_core::checkpoint::decode(&std::fs::read(&ck).unwrap()).unwrap();
    assert!(net.state().has_prev, "learned from the frames");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn without_a_checkpoint_nothing_is_saved_and_s_says_so() {
    let out = run(&[], b"F 0 0 1 2 3 3 1 -\nS\nQ\n");
    assert!(out.status.success());
    let stdout = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines[2], "E save no --checkpoint given");
    assert_eq!(lines[3], "OK quit");
}

#[test]
fn comment_lines_get_no_answer_whatever_their_bytes_and_length() {
    // A `#` line that is not UTF-8 was answered with an encoding fault (and reset the
    // traces), so firmware that pairs requests with answers fell out of step; so was a
    // comment longer than a line may be.
    let mut input = Vec::new();
    input.extend_from_slice(b"# caf\xe9 latin-1\n");
    input.extend_from_slice(b"  #\xff\xfe\n");
    input.extend_from_slice(b"#");
    input.extend_from_slice(&[b'x'; 300]);
    input.extend_from_slice(b"\n\t# ok\r\n");
    input.extend_from_slice(b"F 0 0 1 2 3 3 3 -\n");
    input.extend_from_slice(b"\xe9 not a comment\n");
    let out = run(&[], &input);
    assert!(out.status.success(), "{out:?}");
    let text = String::from_utf8(out.stdout).unwrap();
    let answers: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(answers.len(), 2, "{text}");
    assert!(
        answers[0].starts_with("A ") && !answers[0].contains("fault"),
        "{text}"
    );
    assert!(answers[1].contains("fault=encoding"), "{text}");
}

//! The built binary driven through a pseudo-terminal, in closed loop with the
//! simulator: every frame the binary answers is played in an `rrl_sim::World`, the
//! teacher's reward goes with the next frame. The same frames replayed through the
//! library's [`Controller`] give the reference each checkpoint must equal, bit for bit.

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::os::fd::{AsRawFd, OwnedFd};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use nix::sys::signal::{Signal, kill};
use nix::sys::termios::{SetArg, cfmakeraw, tcgetattr, tcsetattr};
use nix::unistd::Pid;
use rrl_core::checkpoint;
use rrl_core::coding::SensorCoding;
use rrl_core::{Network, NetworkConfig};
use rrl_onboard::controller::{Controller, FaultAction, Outcome};
use rrl_onboard::protocol::BANNER;
use rrl_sim::closed_loop::{self, LoopConfig};
use rrl_sim::{Arena, CarConfig, Coding, Reading, Teacher, World};

const BIN: &str = env!("CARGO_BIN_EXE_rrl-onboard");
const TIMEOUT: Duration = Duration::from_secs(20);

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rrl-onboard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A pseudo-terminal in raw mode (no echo, no newline translation), as
/// `stty raw -echo` sets a serial line up.
struct Pty {
    writer: File,
    lines: Receiver<String>,
    slave: OwnedFd,
}

impl Pty {
    fn open() -> Self {
        let pty = nix::pty::openpty(None, None).unwrap();
        let mut t = tcgetattr(&pty.slave).unwrap();
        cfmakeraw(&mut t);
        tcsetattr(&pty.slave, SetArg::TCSANOW, &t).unwrap();
        let master = File::from(pty.master);
        let reader = BufReader::new(master.try_clone().unwrap());
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in reader.lines() {
                let Ok(line) = line else { break };
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Self {
            writer: master,
            lines,
            slave: pty.slave,
        }
    }

    /// The slave's path, for `--device`.
    fn slave_path(&self) -> PathBuf {
        std::fs::read_link(format!("/proc/self/fd/{}", self.slave.as_raw_fd())).unwrap()
    }

    fn send(&mut self, line: &str) {
        self.writer.write_all(line.as_bytes()).unwrap();
        self.writer.write_all(b"\n").unwrap();
        self.writer.flush().unwrap();
    }

    fn recv(&self) -> String {
        self.lines
            .recv_timeout(TIMEOUT)
            .expect("an answer line within the timeout")
    }
}

/// Spawn the binary on the pty: with `--device` (the robot's serial line) or on its
/// stdin/stdout.
fn spawn(pty: &Pty, device: bool, args: &[&str]) -> Child {
    let mut cmd = Command::new(BIN);
    if device {
        cmd.arg("--device")
            .arg(pty.slave_path())
            .stdin(Stdio::null());
        cmd.stdout(Stdio::null());
    } else {
        cmd.stdin(Stdio::from(pty.slave.try_clone().unwrap()))
            .stdout(Stdio::from(pty.slave.try_clone().unwrap()));
    }
    let child = cmd.args(args).stderr(Stdio::piped()).spawn().unwrap();
    assert_eq!(
        pty.recv(),
        BANNER,
        "the answer stream opens with the banner"
    );
    child
}

/// The frame line for a reading and the reward for the previous action.
fn frame_line(reading: &Reading, reward: Option<f32>) -> String {
    let b = |x: bool| u8::from(x);
    let s = reading.sonar;
    let r = reward.map_or_else(|| "-".to_owned(), |r| r.to_string());
    format!(
        "F {} {} {} {} {} {} {} {r}",
        b(reading.bumper_front),
        b(reading.bumper_rear),
        s[0],
        s[1],
        s[2],
        s[3],
        s[4]
    )
}

/// `A <k> <NAME>` with nothing else: the action.
fn parse_answer(answer: &str) -> usize {
    let fields: Vec<&str> = answer.split(' ').collect();
    assert_eq!(fields.len(), 3, "well-formed answer: {answer:?}");
    assert_eq!(fields[0], "A", "{answer:?}");
    let k: usize = fields[1].parse().unwrap();
    assert_eq!(fields[2], rrl_core::actions::NAMES[k], "{answer:?}");
    k
}

/// The car in the room under the paper's teacher (policy 3B), driven by the binary.
struct Sim {
    world: World,
    teacher: Teacher,
    reward: Option<f32>,
}

/// The coding the binary runs (`SensorCoding::default()`), as the simulator's `Coding`.
fn coding() -> Coding {
    let onboard = SensorCoding::default();
    Coding {
        k: onboard.k,
        d_max: onboard.d_max,
    }
}

/// The simulated car, with the sonars' range of that coding (MODEL.md §2).
fn car() -> CarConfig {
    CarConfig::default().with_coding_range(&coding())
}

impl Sim {
    fn new(seed: u64) -> Self {
        let arena = Arena::builtin("room").unwrap();
        Self {
            world: World::new(&arena, car(), seed).unwrap(),
            teacher: Teacher::policy3b(),
            reward: None,
        }
    }

    /// Send one frame, check the answer against the reference, play the action;
    /// the frame line and the action.
    fn step(&mut self, pty: &mut Pty, reference: &mut Controller) -> (String, usize) {
        let line = frame_line(&self.world.reading(), self.reward);
        pty.send(&line);
        let action = parse_answer(&pty.recv());
        assert_eq!(
            reference.handle_line(line.as_bytes()),
            Outcome::Action {
                action,
                fault: None
            },
            "the binary answers as the library does"
        );
        let out = self.world.step(action).unwrap();
        self.reward = Some(self.teacher.reinforcement(action, &out.reading));
        (line, action)
    }
}

fn controller(net: Network) -> Controller {
    Controller::new(net, SensorCoding::default(), FaultAction::Hold).unwrap()
}

/// Wait until the file at `path` holds exactly `expected` (the binary saves after
/// answering, so the answer may come first).
fn wait_for_file(path: &Path, expected: &[u8], what: &str) {
    let start = Instant::now();
    while std::fs::read(path).ok().as_deref() != Some(expected) {
        assert!(
            start.elapsed() < TIMEOUT,
            "{what}: checkpoint never matched"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn stderr_of(child: Child) -> (std::process::ExitStatus, String) {
    let out = child.wait_with_output().unwrap();
    (
        out.status,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn closed_loop_saves_every_n_frames_and_on_sigterm_then_restarts_from_the_checkpoint() {
    let dir = scratch("closed-loop");
    let ck = dir.join("robot.ckpt");
    let ck_arg = ck.to_str().unwrap();
    let mut pty = Pty::open();
    let mut sim = Sim::new(5);

    // First run: a fresh network, saves every 25 frames, stopped by SIGTERM.
    let child = spawn(
        &pty,
        true,
        &["--checkpoint", ck_arg, "--save-every", "25", "--seed", "3"],
    );
    let mut reference = controller(Network::new(NetworkConfig::paper(), 3).unwrap());
    for t in 1..=110 {
        sim.step(&mut pty, &mut reference);
        if t % 25 == 0 {
            let expected = checkpoint::encode(reference.network());
            wait_for_file(&ck, &expected, &format!("periodic save at frame {t}"));
        }
    }
    kill(Pid::from_raw(child.id() as i32), Signal::SIGTERM).unwrap();
    let (status, stderr) = stderr_of(child);
    assert!(status.success(), "exit 0 after SIGTERM: {status}\n{stderr}");
    assert!(stderr.contains("summary: frames=110 "), "{stderr}");
    assert!(stderr.contains("faults: total=0 "), "{stderr}");
    let at_sigterm = std::fs::read(&ck).unwrap();
    assert_eq!(
        at_sigterm,
        checkpoint::encode(reference.network()),
        "saved on SIGTERM"
    );

    // Second run: the checkpoint exists, so it is loaded (and --init is not read);
    // the run continues from it, the car where it was, and ends with Q.
    let child = spawn(
        &pty,
        true,
        &["--checkpoint", ck_arg, "--init", "/nonexistent/sim.ckpt"],
    );
    let mut reference = controller(checkpoint::decode(&at_sigterm).unwrap());
    sim.reward = None; // a new process: the first reward is not learned from anyway
    for _ in 0..40 {
        sim.step(&mut pty, &mut reference);
    }
    pty.send("Q");
    assert_eq!(pty.recv(), "OK quit");
    let (status, stderr) = stderr_of(child);
    assert!(status.success(), "{stderr}");
    assert!(
        stderr.contains(&format!("network from checkpoint {ck_arg}")),
        "{stderr}"
    );
    let resumed = std::fs::read(&ck).unwrap();
    assert_eq!(
        resumed,
        checkpoint::encode(reference.network()),
        "continued from it"
    );
    assert_ne!(resumed, at_sigterm, "and learned on");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_checkpoint_trained_in_simulation_is_loaded_with_init_and_used() {
    let dir = scratch("init");
    let sim_ck = dir.join("sim.ckpt");
    let ck = dir.join("robot.ckpt");
    // Train in simulation (closed_loop::run, policy 3B) and save it.
    let arena = Arena::builtin("room").unwrap();
    let mut world = World::new(&arena, car(), 1).unwrap();
    let mut trained = Network::new(NetworkConfig::paper(), 11).unwrap();
    let cfg = LoopConfig {
        steps: 300,
        episode_steps: None,
        record_g: false,
    };
    let schedule = Teacher::policy3b().into();
    closed_loop::run(&mut world, &mut trained, &coding(), &schedule, &cfg).unwrap();
    let sim_bytes = checkpoint::encode(&trained);
    checkpoint::write_atomic(&sim_ck, &sim_bytes).unwrap();

    // The binary on its stdin/stdout (the pty), started from the trained network.
    let mut pty = Pty::open();
    let child = spawn(
        &pty,
        false,
        &[
            "--init",
            sim_ck.to_str().unwrap(),
            "--checkpoint",
            ck.to_str().unwrap(),
            "--save-every",
            "0",
        ],
    );
    let mut reference = controller(trained.clone());
    let mut sim = Sim::new(2);
    let played: Vec<_> = (0..30)
        .map(|_| sim.step(&mut pty, &mut reference))
        .collect();
    pty.send("S");
    assert_eq!(pty.recv(), format!("OK saved {}", ck.display()));
    wait_for_file(&ck, &checkpoint::encode(reference.network()), "S");
    pty.send("Q");
    assert_eq!(pty.recv(), "OK quit");
    let (status, stderr) = stderr_of(child);
    assert!(status.success(), "{stderr}");
    assert!(stderr.contains("network from --init"), "{stderr}");
    assert!(
        stderr.contains("saves=2 "),
        "S and Q, nothing periodic: {stderr}"
    );
    assert_eq!(
        std::fs::read(&ck).unwrap(),
        checkpoint::encode(reference.network()),
        "the trained network was used and learned on"
    );
    assert_eq!(
        std::fs::read(&sim_ck).unwrap(),
        sim_bytes,
        "--init is never written"
    );
    let mut fresh = controller(Network::new(NetworkConfig::paper(), 0).unwrap());
    assert!(
        played.iter().any(|(line, action)| {
            !matches!(fresh.handle_line(line.as_bytes()), Outcome::Action { action: a, .. } if a == *action)
        }),
        "a fresh network would have answered otherwise"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn faulty_frames_are_counted_answered_and_survived() {
    let dir = scratch("faults");
    let ck = dir.join("robot.ckpt");
    let mut pty = Pty::open();
    let child = spawn(
        &pty,
        true,
        &["--checkpoint", ck.to_str().unwrap(), "--fault-action", "SR"],
    );
    let mut sim = Sim::new(9);
    let good = |sim: &Sim| frame_line(&sim.world.reading(), sim.reward);
    let faulty: [(&str, &str); 9] = [
        ("F 0 0 nan 1 1 1 1 0.8", "sonar"),
        ("F 0 0 1 -0.2 1 1 1 0.8", "sonar"),
        ("F 0 0 1 1 inf 1 1 0.8", "sonar"),
        ("F 0 2 1 1 1 1 1 0.8", "bumper"),
        ("F 0 0 1 1 1 1", "fields"),
        ("F 0 0 1 1 1 1 1 NaN", "reward"),
        ("F 0 0 1 one 1 1 1 0.8", "number"),
        ("FRAME", "tag"),
        ("R", ""),
    ];
    let mut answered = 0;
    for (line, kind) in faulty {
        // A good frame from the simulation, then a faulty one.
        let frame = good(&sim);
        pty.send(&frame);
        let action = parse_answer(&pty.recv());
        sim.reward = Some(
            sim.teacher
                .reinforcement(action, &sim.world.step(action).unwrap().reading),
        );
        pty.send(line);
        let answer = pty.recv();
        answered += 1;
        if kind.is_empty() {
            assert_eq!(answer, "OK reset");
            continue;
        }
        let (action, fault) = answer.rsplit_once(' ').unwrap();
        assert_eq!(fault, format!("fault={kind}"), "{line:?} -> {answer:?}");
        let k = parse_answer(action);
        if matches!(kind, "bumper" | "fields" | "number" | "tag") {
            assert_eq!(k, rrl_core::actions::SR, "--fault-action SR for {line:?}");
        }
        sim.reward = None;
    }
    assert_eq!(answered, faulty.len());
    kill(Pid::from_raw(child.id() as i32), Signal::SIGINT).unwrap();
    let (status, stderr) = stderr_of(child);
    assert!(status.success(), "{stderr}");
    assert!(
        stderr.contains(
            "frames=17 saves=1 faults: total=8 encoding=0 too_long=0 tag=1 fields=1 number=1 \
             bumper=1 sonar=3 reward=1 network=0 save=0"
        ),
        "{stderr}"
    );
    assert!(
        stderr.contains("fault sonar: sonar 1 (forward)"),
        "{stderr}"
    );
    let net = checkpoint::decode(&std::fs::read(&ck).unwrap()).unwrap();
    let s = net.state();
    assert!(
        s.w_in
            .iter()
            .chain(&s.w_out)
            .chain(&s.pred_w)
            .all(|x| x.is_finite()),
        "the network never saw NaN"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn demonstrated_frames_from_the_rc_stick_are_answered_and_learned_from() {
    use rrl_sim::demonstrator::demonstrator_rng;
    let dir = scratch("demo");
    let ck = dir.join("robot.ckpt");
    let ck_arg = ck.to_str().unwrap();
    let mut pty = Pty::open();
    let child = spawn(&pty, true, &["--checkpoint", ck_arg, "--seed", "4"]);
    let mut reference = controller(Network::new(NetworkConfig::paper(), 4).unwrap());
    let mut sim = Sim::new(9);
    let wander = rrl_sim::Demonstrator::wander();
    let mut rng = demonstrator_rng(1);
    let mut previous = None;
    // The stick drives the first 60 frames (wander standing in for the person).
    for _ in 0..60 {
        let reading = sim.world.reading();
        let a = wander.choose(previous, &reading, &mut rng);
        let name = rrl_core::actions::NAMES[a];
        let line = format!("{} {name}", frame_line(&reading, sim.reward));
        pty.send(&line);
        assert_eq!(pty.recv(), format!("A {a} {name} demo"));
        assert_eq!(
            reference.handle_line(line.as_bytes()),
            Outcome::Action {
                action: a,
                fault: None
            }
        );
        assert!(reference.demonstrated());
        let out = sim.world.step(a).unwrap();
        sim.reward = Some(sim.teacher.reinforcement(a, &out.reading));
        previous = Some(a);
    }
    // Then the network drives (`-` in the demo field, or no field at all).
    for t in 0..40 {
        if t % 2 == 0 {
            sim.step(&mut pty, &mut reference);
        } else {
            let line = format!("{} -", frame_line(&sim.world.reading(), sim.reward));
            pty.send(&line);
            let action = parse_answer(&pty.recv());
            assert!(matches!(
                reference.handle_line(line.as_bytes()),
                Outcome::Action { action: a, fault: None } if a == action
            ));
            let out = sim.world.step(action).unwrap();
            sim.reward = Some(sim.teacher.reinforcement(action, &out.reading));
        }
    }
    // A demonstrated action that is none: answered, counted.
    pty.send("F 0 0 1 1 1 3 3 - FLY");
    assert!(pty.recv().ends_with("fault=demo"), "bad demo field");
    reference.handle_line(b"F 0 0 1 1 1 3 3 - FLY");
    pty.send("Q");
    assert_eq!(pty.recv(), "OK quit");
    let (status, stderr) = stderr_of(child);
    assert!(status.success(), "{stderr}");
    assert!(stderr.contains("demo=1"), "{stderr}");
    assert_eq!(
        std::fs::read(&ck).unwrap(),
        checkpoint::encode(reference.network()),
        "the binary learned from the demonstration as the library does"
    );
    let _ = std::fs::remove_dir_all(dir);
}

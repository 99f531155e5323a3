//! The `rrl-onboard` binary: the line protocol on stdin/stdout or a serial device,
//! checkpoints, and signals. See `--help` and the README.

use std::fs;
use std::io::{self, BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::{Arc, Mutex, MutexGuard};

use anyhow::{Context, Result, bail};
use rrl_core::coding::SensorCoding;
use rrl_core::{Network, NetworkConfig, checkpoint};
use rrl_onboard::cli::{self, Args, Command};
use rrl_onboard::controller::{Controller, Outcome};
use rrl_onboard::lines::{self, Line};
use rrl_onboard::protocol::{self, BANNER, FaultKind, MAX_LINE, PROTOCOL_VERSION, write_action};
use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};

fn main() -> ExitCode {
    match cli::parse(std::env::args().skip(1)) {
        Err(message) => {
            eprintln!("rrl-onboard: {message}");
            ExitCode::from(2)
        }
        Ok(Command::Help) => {
            print!("{}", cli::HELP);
            ExitCode::SUCCESS
        }
        Ok(Command::Version) => {
            println!(
                "rrl-onboard {} (protocol {PROTOCOL_VERSION})",
                env!("CARGO_PKG_VERSION")
            );
            ExitCode::SUCCESS
        }
        Ok(Command::Run(args)) => run(&args).unwrap_or_else(|e| {
            eprintln!("rrl-onboard: error: {e:#}");
            ExitCode::FAILURE
        }),
    }
}

/// The controller and where it is saved, shared with the signal thread. The main
/// thread holds the lock while it handles a line, so a signal saves between frames.
struct Session {
    ctl: Controller,
    checkpoint: Option<PathBuf>,
    saves: u64,
}

impl Session {
    /// Write the checkpoint (atomically); `Ok(None)` when there is no `--checkpoint`.
    fn save(&mut self) -> io::Result<Option<&Path>> {
        let Some(path) = &self.checkpoint else {
            return Ok(None);
        };
        checkpoint::write_atomic(path, &checkpoint::encode(self.ctl.network()))?;
        self.saves += 1;
        Ok(Some(path))
    }

    /// Save, reporting on stderr; a failure is counted as a `save` fault.
    fn save_reporting(&mut self, why: &str) -> bool {
        let frames = self.ctl.frames();
        match self.save() {
            Ok(Some(path)) => {
                eprintln!(
                    "rrl-onboard: saved {} ({why}, frame {frames})",
                    path.display()
                );
                true
            }
            Ok(None) => true,
            Err(e) => {
                self.ctl.count_fault(FaultKind::Save);
                eprintln!("rrl-onboard: fault save: {why} save failed: {e}");
                false
            }
        }
    }

    /// The final save and the fault summary; whether the save succeeded.
    fn finish(&mut self, why: &str) -> bool {
        let saved = self.save_reporting(why);
        eprintln!(
            "rrl-onboard: summary: frames={} saves={} faults: {}",
            self.ctl.frames(),
            self.saves,
            self.ctl.faults()
        );
        saved
    }
}

fn lock(session: &Mutex<Session>) -> MutexGuard<'_, Session> {
    session
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn run(args: &Args) -> Result<ExitCode> {
    let (net, source) = load_network(args)?;
    let ctl = Controller::new(net, SensorCoding::default(), args.fault_action)
        .context("the network does not fit the sensor coding (22 inputs, 6 actions)")?;
    eprintln!(
        "rrl-onboard: protocol {PROTOCOL_VERSION}; network from {source}; saving to {}",
        args.checkpoint.as_deref().map_or_else(
            || "nowhere (no --checkpoint)".into(),
            |p| p.display().to_string()
        )
    );
    let session = Arc::new(Mutex::new(Session {
        ctl,
        checkpoint: args.checkpoint.clone(),
        saves: 0,
    }));
    watch_signals(Arc::clone(&session))?;
    match &args.device {
        None => serve(&session, io::stdin().lock(), io::stdout().lock(), args),
        Some(path) => {
            let meta =
                fs::metadata(path).with_context(|| format!("--device {}", path.display()))?;
            if meta.is_file() {
                bail!(
                    "--device {} is a regular file; redirect it to stdin instead",
                    path.display()
                );
            }
            let device = fs::OpenOptions::new()
                .read(true)
                .write(true)
                .open(path)
                .with_context(|| format!("opening --device {}", path.display()))?;
            let writer = device.try_clone()?;
            serve(&session, BufReader::new(device), writer, args)
        }
    }
}

/// `--checkpoint` if it exists, else `--init`, else a fresh paper network.
fn load_network(args: &Args) -> Result<(Network, String)> {
    // Only a regular file is read, its header first (see `checkpoint::load`).
    let read = |path: &Path| -> Result<Network> {
        checkpoint::load(path).with_context(|| format!("loading {}", path.display()))
    };
    if let Some(path) = args.checkpoint.as_deref().filter(|p| p.exists()) {
        return Ok((read(path)?, format!("checkpoint {}", path.display())));
    }
    if let Some(path) = &args.init {
        return Ok((read(path)?, format!("--init {}", path.display())));
    }
    let net = Network::new(NetworkConfig::paper(), args.seed)?;
    Ok((net, format!("a fresh paper network, seed {}", args.seed)))
}

/// On SIGINT, SIGTERM or SIGHUP: save between two frames, summarise, exit 0.
fn watch_signals(session: Arc<Mutex<Session>>) -> Result<()> {
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .context("installing signal handlers")?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                let mut s = lock(&session);
                eprintln!("rrl-onboard: signal {signal}: saving and exiting");
                let saved = s.finish("signal");
                std::process::exit(if saved { 0 } else { 1 });
            }
        })?;
    Ok(())
}

enum End {
    Input,
    Quit,
    Lost(io::Error),
}

/// The main loop: one line in, at most one answer line out, flushed at once.
fn serve(
    session: &Mutex<Session>,
    mut input: impl BufRead,
    mut output: impl Write,
    args: &Args,
) -> Result<ExitCode> {
    writeln!(output, "{BANNER}")?;
    output.flush()?;
    let mut line = Vec::with_capacity(MAX_LINE);
    let mut answer = Vec::with_capacity(128);
    let mut line_no = 0u64;
    let mut quit_saved = false;
    let end = loop {
        let read = match lines::read_line(&mut input, &mut line, MAX_LINE) {
            Ok(Line::Eof) => break End::Input,
            Ok(read) => read,
            Err(e) => break End::Lost(e),
        };
        line_no += 1;
        // The lock is held while the line is handled, not while the answer is written:
        // a signal is not held up by a stalled line.
        let mut s = lock(session);
        let outcome = match read {
            Line::TooLong if protocol::is_ignored(&line) => Outcome::Ignore,
            Line::TooLong => s.ctl.too_long(),
            _ => s.ctl.handle_line(&line),
        };
        answer.clear();
        match outcome {
            Outcome::Ignore => continue,
            Outcome::Action { action, fault } => {
                if let Some(f) = fault {
                    eprintln!(
                        "rrl-onboard: line {line_no}: fault {}: {f}",
                        f.kind().name()
                    );
                }
                write_action(&mut answer, action, fault.map(|f| f.kind()))?;
                if s.ctl.demonstrated() {
                    write!(answer, " demo")?;
                }
            }
            Outcome::Error(f) => {
                eprintln!(
                    "rrl-onboard: line {line_no}: fault {}: {f}",
                    f.kind().name()
                );
                write!(answer, "E {} {f}", f.kind().name())?;
            }
            Outcome::Reset => write!(answer, "OK reset")?,
            Outcome::Save | Outcome::Quit => {
                let quit = outcome == Outcome::Quit;
                let saved = if quit {
                    quit_saved = s.finish("quit");
                    quit_saved
                } else {
                    s.save_reporting("request")
                };
                match (saved, &s.checkpoint, quit) {
                    (false, _, _) => write!(answer, "E save the checkpoint could not be written")?,
                    (true, _, true) => write!(answer, "OK quit")?,
                    (true, Some(path), false) => write!(answer, "OK saved {}", path.display())?,
                    (true, None, false) => write!(answer, "E save no --checkpoint given")?,
                }
            }
        }
        answer.push(b'\n');
        let save_due = matches!(outcome, Outcome::Action { .. })
            && args.save_every > 0
            && s.ctl.frames().is_multiple_of(args.save_every);
        drop(s);
        if let Err(e) = output.write_all(&answer).and_then(|()| output.flush()) {
            break End::Lost(e);
        }
        if outcome == Outcome::Quit {
            break End::Quit;
        }
        if save_due {
            lock(session).save_reporting("periodic");
        }
    };
    let mut s = lock(session);
    let saved = match end {
        End::Quit => quit_saved,
        End::Input => s.finish("end of input"),
        End::Lost(e) => {
            eprintln!("rrl-onboard: the line was lost: {e}");
            s.finish("line lost");
            false
        }
    };
    Ok(if saved {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

//! The command line: parsed by hand (a handful of flags), then checked.

use std::path::PathBuf;

use crate::controller::FaultAction;

/// `--help` text.
pub const HELP: &str = "\
rrl-onboard: the rrl learning controller on the robot.

Reads sensor frames, one per line, from stdin (or --device), answers one action per
frame on stdout (or the device), and learns online from the teacher's reward.

USAGE:
    rrl-onboard [OPTIONS]

OPTIONS:
    --device PATH        Serial device (tty, pty) to read frames from and write answers
                         to, opened read+write. Default: stdin / stdout. The line is not
                         configured: set it up first, e.g. `stty -F PATH 115200 raw -echo`.
                         A regular file is refused (redirect it to stdin instead).
    --checkpoint PATH    Start from this checkpoint if the file exists; save to it every
                         --save-every frames, on `S`, on `Q`, at end of input and on
                         SIGINT/SIGTERM/SIGHUP (atomic writes). Without it nothing is saved.
    --init PATH          Start from this checkpoint (e.g. trained in simulation) when
                         --checkpoint does not exist yet. It is never written.
    --seed N             Seed of a fresh paper network (when neither checkpoint exists).
                         Default: 0.
    --save-every N       Save every N answered frames; 0: only on S, Q, end, signal.
                         Default: 100.
    --fault-action A     Action answered for a line that cannot be used at all: `hold`
                         (repeat the last action; SR before the first) or LF SF RF LR SR
                         RR or 0-5. Default: hold.
    -h, --help           Print this help.
    -V, --version        Print the version.

PROTOCOL 1 (the answer stream starts with `# rrl-onboard protocol 1`):
    F <bf> <br> <left> <forward> <right> <up> <rear> <reward>  ->  A <action> <name>
        bumpers 0|1; ranges in metres; reward: R for the previous action, or `-`
    F ... <reward> <demo>  ->  A <demo> <name> demo
        a demonstrated action (the RC stick), 0-5 or LF SF RF LR SR RR (`-`: none):
        taken and learned from (MODEL.md 1.3)
    R  -> OK reset      new episode (eligibility and predictor traces reset)
    S  -> OK saved <path> | E save <message>
    Q  -> OK quit       save and exit
    blank lines and `# ...` comments: no answer
    A frame with a fault is answered `A <action> <name> fault=<kind>`; see the README
    for the fault policy. Faults are reported on stderr and summed up on exit.

EXIT: 0 after Q, end of input or a signal (checkpoint saved); 1 on a startup error,
a lost input, or a failed final save; 2 on a bad command line.
";

/// The checked command line.
#[derive(Clone, Debug, PartialEq)]
pub struct Args {
    /// `--device`: `None` for stdin/stdout.
    pub device: Option<PathBuf>,
    /// `--checkpoint`.
    pub checkpoint: Option<PathBuf>,
    /// `--init`.
    pub init: Option<PathBuf>,
    /// `--seed`.
    pub seed: u64,
    /// `--save-every` (0: never periodically).
    pub save_every: u64,
    /// `--fault-action`.
    pub fault_action: FaultAction,
}

/// What the command line asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Run the controller.
    Run(Args),
    /// Print [`HELP`].
    Help,
    /// Print the version.
    Version,
}

/// Parse the arguments (without the program name). The error is a message for stderr.
pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Command, String> {
    let mut out = Args {
        device: None,
        checkpoint: None,
        init: None,
        seed: 0,
        save_every: 100,
        fault_action: FaultAction::Hold,
    };
    let mut args = args.into_iter();
    while let Some(flag) = args.next() {
        let (flag, inline) = match flag.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f.to_owned(), Some(v.to_owned())),
            _ => (flag, None),
        };
        let mut value = || {
            inline
                .clone()
                .or_else(|| args.next())
                .ok_or_else(|| format!("{flag} needs a value"))
        };
        match flag.as_str() {
            "-h" | "--help" => return Ok(Command::Help),
            "-V" | "--version" => return Ok(Command::Version),
            "--device" => out.device = Some(value()?.into()),
            "--checkpoint" => out.checkpoint = Some(value()?.into()),
            "--init" => out.init = Some(value()?.into()),
            "--seed" => out.seed = number(&flag, &value()?)?,
            "--save-every" => out.save_every = number(&flag, &value()?)?,
            "--fault-action" => {
                let v = value()?;
                out.fault_action = FaultAction::parse(&v).ok_or_else(|| {
                    format!("--fault-action: `{v}` is none of hold, LF, SF, RF, LR, SR, RR, 0-5")
                })?;
            }
            other => return Err(format!("unknown argument `{other}` (see --help)")),
        }
    }
    Ok(Command::Run(out))
}

fn number(flag: &str, v: &str) -> Result<u64, String> {
    v.parse()
        .map_err(|_| format!("{flag}: `{v}` is not a non-negative integer"))
}

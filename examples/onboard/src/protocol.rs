//! The line protocol (version 1): requests from the robot, answers to it, and the
//! faults a line can carry. Parsing is syntax only and never allocates; whether a
//! parsed range or reward is usable is decided by the controller.
//!
//! Requests, one per line, fields separated by ASCII whitespace:
//!
//! | request | meaning | answer |
//! |---|---|---|
//! | `F <bf> <br> <left> <forward> <right> <up> <rear> <reward> [<demo>]` | a sensor frame | `A <action> <name>` (` demo` after it when demonstrated) |
//! | `R` | new episode (`reset_traces`) | `OK reset` |
//! | `S` | save the checkpoint now | `OK saved <path>` or `E save <message>` |
//! | `Q` | save and quit | `OK quit` |
//!
//! `<bf>`, `<br>`: bumpers, `0` or `1`. Ranges in metres (`nan`, `inf`, negative:
//! a faulty sonar). `<reward>`: the teacher's R for the previous action, or `-`.
//! `<demo>`, optional: the action a person demonstrates (the RC transmitter's stick as
//! the robot's board reads it), `0`-`5` or `LF SF RF LR SR RR`, or `-` for none
//! (MODEL.md §1.3).
//! Blank lines and lines starting with `#` are ignored (no answer).

use core::fmt;

use rrl_core::coding::N_SONARS;

/// Version of the protocol this build speaks.
pub const PROTOCOL_VERSION: u32 = 1;
/// The first line written on the answer stream.
pub const BANNER: &str = "# rrl-onboard protocol 1";
/// Longest request line accepted, in bytes (without the line ending).
pub const MAX_LINE: usize = 256;
/// Fields of a frame line, the tag `F` included.
pub const FRAME_FIELDS: usize = 3 + N_SONARS + 1;
/// Names of a frame's fields, by position (0 is the tag).
pub const FIELD_NAMES: [&str; DEMO_FRAME_FIELDS] = [
    "tag",
    "bumper_front",
    "bumper_rear",
    "left",
    "forward",
    "right",
    "up",
    "rear",
    "reward",
    "demo",
];

/// Fields of a frame line that carries a demonstrated action (MODEL.md §1.3).
pub const DEMO_FRAME_FIELDS: usize = FRAME_FIELDS + 1;

/// One sensor frame as sent by the robot (not yet checked for faulty values).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Front bumper touching.
    pub bumper_front: bool,
    /// Rear bumper touching.
    pub bumper_rear: bool,
    /// Ranges (m) of the sonars left, forward, right, up, rear; may be NaN, infinite or
    /// negative here (a faulty sonar).
    pub sonar: [f32; N_SONARS],
    /// The teacher's R for the previous action (`None` for `-`); may be non-finite here.
    pub reward: Option<f32>,
    /// The demonstrated action (MODEL.md §1.3), when the frame carries one.
    pub demo: Option<usize>,
}

/// A parsed request line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Request {
    /// A blank line or a `#` comment: no answer.
    Ignore,
    /// `F ...`: a sensor frame.
    Frame(Frame),
    /// `R`: start a new episode.
    Reset,
    /// `S`: save the checkpoint now.
    Save,
    /// `Q`: save and quit.
    Quit,
}

/// What kind of fault a line or a step had; faults are counted by kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// The line is not UTF-8 text.
    Encoding,
    /// The line is longer than [`MAX_LINE`].
    TooLong,
    /// The first field is none of `F`, `R`, `S`, `Q`.
    Tag,
    /// Wrong number of fields.
    Fields,
    /// A range or the reward is not a number.
    Number,
    /// A bumper is not `0` or `1`.
    Bumper,
    /// A range is NaN, infinite or negative (a faulty sonar).
    Sonar,
    /// The reward is NaN or infinite.
    Reward,
    /// The network refused the step (e.g. numerical overflow).
    Network,
    /// A checkpoint could not be written.
    Save,
    /// The demonstrated action is none of `0`-`5`, `LF SF RF LR SR RR` or `-`.
    Demo,
}

impl FaultKind {
    /// Every kind, in the order of the fault summary.
    pub const ALL: [FaultKind; 11] = [
        FaultKind::Encoding,
        FaultKind::TooLong,
        FaultKind::Tag,
        FaultKind::Fields,
        FaultKind::Number,
        FaultKind::Bumper,
        FaultKind::Sonar,
        FaultKind::Reward,
        FaultKind::Network,
        FaultKind::Save,
        FaultKind::Demo,
    ];

    /// The kind's name on the wire and in the summary.
    pub const fn name(self) -> &'static str {
        match self {
            FaultKind::Encoding => "encoding",
            FaultKind::TooLong => "too_long",
            FaultKind::Tag => "tag",
            FaultKind::Fields => "fields",
            FaultKind::Number => "number",
            FaultKind::Bumper => "bumper",
            FaultKind::Sonar => "sonar",
            FaultKind::Reward => "reward",
            FaultKind::Network => "network",
            FaultKind::Save => "save",
            FaultKind::Demo => "demo",
        }
    }

    /// Index into [`FaultKind::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// A fault of one line or step, with what was wrong.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    /// See [`FaultKind::Encoding`].
    Encoding,
    /// See [`FaultKind::TooLong`].
    TooLong,
    /// See [`FaultKind::Tag`].
    Tag,
    /// See [`FaultKind::Fields`]: `got` fields where the request takes `expected`.
    Fields {
        /// Fields the request takes (tag included).
        expected: usize,
        /// Fields on the line.
        got: usize,
    },
    /// See [`FaultKind::Number`]: the field (index into [`FIELD_NAMES`]).
    Number {
        /// Index of the field.
        field: usize,
    },
    /// See [`FaultKind::Bumper`]: the field (1 front, 2 rear).
    Bumper {
        /// Index of the field.
        field: usize,
    },
    /// See [`FaultKind::Sonar`]: the first faulty sonar (0 left .. 4 rear) and how many.
    Sonar {
        /// First faulty sonar.
        sonar: usize,
        /// Number of faulty sonars in the frame.
        count: usize,
    },
    /// See [`FaultKind::Reward`].
    Reward,
    /// See [`FaultKind::Network`].
    Network(rrl_core::Error),
    /// See [`FaultKind::Demo`].
    Demo,
}

impl Fault {
    /// The kind this fault is counted under.
    pub const fn kind(&self) -> FaultKind {
        match self {
            Fault::Encoding => FaultKind::Encoding,
            Fault::TooLong => FaultKind::TooLong,
            Fault::Tag => FaultKind::Tag,
            Fault::Fields { .. } => FaultKind::Fields,
            Fault::Number { .. } => FaultKind::Number,
            Fault::Bumper { .. } => FaultKind::Bumper,
            Fault::Sonar { .. } => FaultKind::Sonar,
            Fault::Reward => FaultKind::Reward,
            Fault::Network(_) => FaultKind::Network,
            Fault::Demo => FaultKind::Demo,
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Fault::Encoding => write!(f, "line is not UTF-8 text"),
            Fault::TooLong => write!(f, "line longer than {MAX_LINE} bytes"),
            Fault::Tag => write!(f, "unknown request (expected F, R, S or Q)"),
            Fault::Fields { expected, got } => {
                write!(f, "{got} fields, the request takes {expected}")
            }
            Fault::Number { field } => {
                write!(f, "field {field} ({}) is not a number", FIELD_NAMES[field])
            }
            Fault::Bumper { field } => {
                write!(f, "field {field} ({}) is not 0 or 1", FIELD_NAMES[field])
            }
            Fault::Sonar { sonar, count } => write!(
                f,
                "sonar {sonar} ({}) reads NaN, infinite or negative ({count} faulty); \
                 read as no echo, not learned from",
                FIELD_NAMES[3 + sonar]
            ),
            Fault::Reward => write!(f, "reward is NaN or infinite; discarded"),
            Fault::Network(e) => write!(f, "network refused the step: {e}"),
            Fault::Demo => write!(
                f,
                "field {FRAME_FIELDS} (demo) is not an action (0-5, LF SF RF LR SR RR) or -"
            ),
        }
    }
}

/// Whether a line (or the first [`MAX_LINE`] bytes of a longer one) gets no answer:
/// blank, or a comment (`#` after ASCII blanks), whatever bytes follow, UTF-8 or not.
/// Decided on the bytes, so that a comment never draws a fault the robot would take
/// for the answer to its next request.
pub fn is_ignored(line: &[u8]) -> bool {
    let line = line.trim_ascii();
    line.is_empty() || line[0] == b'#'
}

/// Parse one request line (without its line ending; a trailing `\r` is ignored).
/// Syntax only: `nan`, `inf` and negative ranges parse, and are faults for the
/// controller to handle.
pub fn parse(line: &[u8]) -> Result<Request, Fault> {
    if is_ignored(line) {
        return Ok(Request::Ignore);
    }
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    let text = core::str::from_utf8(line).map_err(|_| Fault::Encoding)?;
    let text = text.trim_ascii();
    let mut fields = text.split_ascii_whitespace();
    let got = text.split_ascii_whitespace().count();
    let command = |r: Request| match got {
        1 => Ok(r),
        _ => Err(Fault::Fields { expected: 1, got }),
    };
    match fields.next() {
        Some("R") => command(Request::Reset),
        Some("S") => command(Request::Save),
        Some("Q") => command(Request::Quit),
        Some("F") if got != FRAME_FIELDS && got != DEMO_FRAME_FIELDS => Err(Fault::Fields {
            expected: FRAME_FIELDS,
            got,
        }),
        Some("F") => parse_frame(&mut fields).map(Request::Frame),
        _ => Err(Fault::Tag),
    }
}

fn parse_frame<'a>(fields: &mut impl Iterator<Item = &'a str>) -> Result<Frame, Fault> {
    let mut next = || fields.next().unwrap_or("");
    let bumper = |s: &str, field| match s {
        "0" => Ok(false),
        "1" => Ok(true),
        _ => Err(Fault::Bumper { field }),
    };
    let bumper_front = bumper(next(), 1)?;
    let bumper_rear = bumper(next(), 2)?;
    let mut sonar = [0.0f32; N_SONARS];
    for (s, d) in sonar.iter_mut().enumerate() {
        *d = next().parse().map_err(|_| Fault::Number { field: 3 + s })?;
    }
    let reward = match next() {
        "-" => None,
        r => Some(r.parse().map_err(|_| Fault::Number {
            field: FRAME_FIELDS - 1,
        })?),
    };
    let names = rrl_core::actions::NAMES;
    let demo = match next() {
        "" | "-" => None,
        a => Some(
            names
                .iter()
                .position(|n| *n == a)
                .or_else(|| a.parse().ok().filter(|k| *k < names.len()))
                .ok_or(Fault::Demo)?,
        ),
    };
    Ok(Frame {
        bumper_front,
        bumper_rear,
        sonar,
        reward,
        demo,
    })
}

/// The answer line for a frame (without line ending): `A <action> <name>`, and
/// ` fault=<kind>` when the frame had a fault.
pub fn write_action(
    out: &mut impl std::io::Write,
    action: usize,
    fault: Option<FaultKind>,
) -> std::io::Result<()> {
    let name = rrl_core::actions::NAMES.get(action).copied().unwrap_or("?");
    write!(out, "A {action} {name}")?;
    if let Some(kind) = fault {
        write!(out, " fault={}", kind.name())?;
    }
    Ok(())
}

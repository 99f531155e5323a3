//! The controller: one frame in, one action out, learning online, with the fault
//! policy of the README. No I/O here, and no allocation per frame.
//!
//! Fault policy (a robot needs an action every frame, the network must never see NaN,
//! and it must never learn from a reward it cannot pair with a state and an action):
//!
//! * a line that does not parse (`encoding`, `too_long`, `tag`, `fields`, `number`,
//!   `bumper`), or a step the network refuses (`network`): answered with the
//!   fallback action ([`FaultAction`]); the traces are reset;
//! * a faulty sonar (`sonar`: NaN, infinite or negative range, as
//!   [`rrl_core::Error::InvalidReading`] reports it): the faulty ranges are read as
//!   "no echo" (`d_max`) and the network's action for that reading is answered with
//!   [`Network::act`] (no learning); the traces are reset;
//! * a non-finite reward (`reward`) with good sensors: the reward is discarded, the
//!   traces are reset and the network steps without it (its own action, no learning).
//!
//! A frame with a demonstrated action (MODEL.md §1.3) is stepped with
//! [`Network::demonstrate`] (ρ = [`rrl_core::DEMONSTRATION_REWARD`]) and answered with
//! that action; under a sonar fault it is answered with the demonstrated action and
//! not learned from.
//!
//! Resetting the traces makes the next good frame the first of a new episode, so its
//! reward (for the fallback action) is not learned from either.

use rrl_core::coding::{N_SONARS, SensorCoding};
use rrl_core::{Error, Network};

use crate::protocol::{Fault, FaultKind, Frame, Request, parse};

/// The action answered when a frame cannot be used at all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultAction {
    /// Repeat the last action answered ([`HOLD_DEFAULT`] before the first).
    Hold,
    /// Always this action (0 LF .. 5 RR).
    Fixed(usize),
}

/// The action `hold` gives before any action was answered: straight reverse.
pub const HOLD_DEFAULT: usize = rrl_core::actions::SR;

impl FaultAction {
    /// Parse `hold`, an action name (`LF` .. `RR`) or an index `0`..`5`.
    pub fn parse(s: &str) -> Option<Self> {
        if s == "hold" {
            return Some(Self::Hold);
        }
        let names = rrl_core::actions::NAMES;
        names
            .iter()
            .position(|n| *n == s)
            .or_else(|| s.parse().ok().filter(|k| *k < names.len()))
            .map(Self::Fixed)
    }
}

/// Faults counted by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaultCounts(pub [u64; FaultKind::ALL.len()]);

impl FaultCounts {
    /// Count one fault.
    pub fn add(&mut self, kind: FaultKind) {
        self.0[kind.index()] += 1;
    }

    /// Faults of one kind.
    pub fn get(&self, kind: FaultKind) -> u64 {
        self.0[kind.index()]
    }

    /// All faults.
    pub fn total(&self) -> u64 {
        self.0.iter().sum()
    }
}

impl core::fmt::Display for FaultCounts {
    /// `total=N encoding=N too_long=N ...`, every kind, zeros included.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "total={}", self.total())?;
        for kind in FaultKind::ALL {
            write!(f, " {}={}", kind.name(), self.get(kind))?;
        }
        Ok(())
    }
}

/// What a request line asks of the caller, after the controller has handled it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// Blank line or comment: no answer.
    Ignore,
    /// Answer `A <action> <name>` (with ` fault=<kind>` when `fault` is set).
    Action {
        /// The action to take, 0..6.
        action: usize,
        /// The frame's fault, if it had one (already counted).
        fault: Option<Fault>,
    },
    /// A request that is not a frame did not parse: answer `E <kind> <message>`.
    Error(Fault),
    /// Traces were reset: answer `OK reset`.
    Reset,
    /// The caller saves and answers.
    Save,
    /// The caller saves, answers `OK quit` and stops.
    Quit,
}

/// The network, the coding, the input buffer and the fault bookkeeping.
#[derive(Debug)]
pub struct Controller {
    net: Network,
    coding: SensorCoding,
    inputs: Vec<f32>,
    fault_action: FaultAction,
    last_action: Option<usize>,
    demonstrated: bool,
    frames: u64,
    faults: FaultCounts,
}

impl Controller {
    /// A controller around `net`, which must take the coding's inputs (22 for the
    /// default K = 4) and have 6 actions. The traces are reset: whatever the network
    /// did before, the first frame starts a new episode.
    pub fn new(
        mut net: Network,
        coding: SensorCoding,
        fault_action: FaultAction,
    ) -> Result<Self, Error> {
        coding.validate()?;
        if net.config().n_inputs != coding.n_inputs() {
            return Err(Error::InputLength {
                expected: coding.n_inputs(),
                got: net.config().n_inputs,
            });
        }
        if net.config().n_actions != rrl_core::actions::NAMES.len() {
            return Err(Error::InvalidParameter {
                name: "n_actions",
                expected: "6 (MODEL.md §3)",
            });
        }
        net.reset_traces();
        Ok(Self {
            inputs: vec![0.0; coding.n_inputs()],
            net,
            coding,
            fault_action,
            last_action: None,
            demonstrated: false,
            frames: 0,
            faults: FaultCounts::default(),
        })
    }

    /// The network (to checkpoint it).
    pub fn network(&self) -> &Network {
        &self.net
    }

    /// Whether the last answered action was a demonstrated one (MODEL.md §1.3).
    pub fn demonstrated(&self) -> bool {
        self.demonstrated
    }

    /// Frames answered so far (with or without a fault).
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Faults so far, by kind.
    pub fn faults(&self) -> &FaultCounts {
        &self.faults
    }

    /// Count a fault that happened outside the controller (a failed save).
    pub fn count_fault(&mut self, kind: FaultKind) {
        self.faults.add(kind);
    }

    /// Handle one request line (without its `\n`). A line that does not parse is
    /// answered as a frame (with the fallback action), except a command (`R`, `S`,
    /// `Q`) with extra fields, which is answered `E fields ...`.
    pub fn handle_line(&mut self, line: &[u8]) -> Outcome {
        match parse(line) {
            Ok(Request::Ignore) => Outcome::Ignore,
            Ok(Request::Frame(frame)) => self.frame(&frame),
            Ok(Request::Reset) => {
                self.net.reset_traces();
                Outcome::Reset
            }
            Ok(Request::Save) => Outcome::Save,
            Ok(Request::Quit) => Outcome::Quit,
            Err(fault @ Fault::Fields { expected: 1, .. }) => {
                self.faults.add(fault.kind());
                Outcome::Error(fault)
            }
            Err(fault) => self.fallback(fault),
        }
    }

    /// The answer to a line longer than [`crate::protocol::MAX_LINE`] (its start was
    /// read, the rest discarded): the fallback action.
    pub fn too_long(&mut self) -> Outcome {
        self.fallback(Fault::TooLong)
    }

    /// One frame: code it, step the network (learning from the reward), answer.
    pub fn frame(&mut self, frame: &Frame) -> Outcome {
        let mut sonar = frame.sonar;
        let mut sensor_fault = None;
        // Each pass reads one more faulty range as no echo: at most N_SONARS retries.
        for _ in 0..=N_SONARS {
            match self.coding.encode(
                frame.bumper_front,
                frame.bumper_rear,
                &sonar,
                &mut self.inputs,
            ) {
                Ok(()) => break,
                Err(Error::InvalidReading { sonar: s }) => {
                    sonar[s] = self.coding.d_max;
                    sensor_fault = Some(match sensor_fault {
                        Some(Fault::Sonar { sonar, count }) => Fault::Sonar {
                            sonar,
                            count: count + 1,
                        },
                        _ => Fault::Sonar { sonar: s, count: 1 },
                    });
                }
                Err(e) => return self.fallback(Fault::Network(e)),
            }
        }
        let rho = rrl_core::DEMONSTRATION_REWARD;
        let (result, fault) = match (sensor_fault, frame.reward, frame.demo) {
            (Some(fault), _, Some(a)) => {
                self.net.reset_traces();
                (Ok(a), Some(fault))
            }
            (Some(fault), _, None) => {
                self.net.reset_traces();
                (self.net.act(&self.inputs).map(|r| r.action), Some(fault))
            }
            (None, Some(r), demo) if !r.is_finite() => {
                self.net.reset_traces();
                let result = match demo {
                    Some(a) => self.net.demonstrate(&self.inputs, None, a, rho),
                    None => self.net.step(&self.inputs, None),
                };
                (result.map(|r| r.action), Some(Fault::Reward))
            }
            (None, reward, Some(a)) => (
                self.net
                    .demonstrate(&self.inputs, reward, a, rho)
                    .map(|r| r.action),
                None,
            ),
            (None, reward, None) => (self.net.step(&self.inputs, reward).map(|r| r.action), None),
        };
        match result {
            Ok(action) => {
                if let Some(f) = fault {
                    self.faults.add(f.kind());
                }
                let outcome = self.answer(action, fault);
                self.demonstrated = frame.demo.is_some();
                outcome
            }
            Err(e) => self.fallback(Fault::Network(e)),
        }
    }

    fn fallback(&mut self, fault: Fault) -> Outcome {
        self.faults.add(fault.kind());
        self.net.reset_traces();
        let action = match self.fault_action {
            FaultAction::Hold => self.last_action.unwrap_or(HOLD_DEFAULT),
            FaultAction::Fixed(k) => k,
        };
        self.answer(action, Some(fault))
    }

    fn answer(&mut self, action: usize, fault: Option<Fault>) -> Outcome {
        self.frames += 1;
        self.demonstrated = false;
        self.last_action = Some(action);
        Outcome::Action { action, fault }
    }
}

//! Demonstrators (MODEL.md §1.3's demonstrated step): reactive controllers that drive
//! the car while the network learns by watching. A demonstrator is written in the rule
//! format of a teacher (MODEL.md §4), with an action in place of a reinforcement: the
//! first rule whose condition holds *for the reading now* picks the action. Conditions
//! on an action (`action_class`, `actions`) look at the demonstrator's previous action.
//!
//! ```toml
//! epsilon = 0.1                      # chance of a uniformly random forward move instead
//! [[rules]]
//! when = { hit = "front" }
//! action = "reverse_open"           # reverse, turning the nose to the more open side
//! [[rules]]
//! when = { sonar = { index = 1, op = "<", metres = 0.7 } }
//! action = "forward_open"           # forward, turning to the more open side
//! [[rules]]
//! when = "otherwise"
//! action = 1                        # an action index (MODEL.md §3): SF
//! ```
//!
//! "More open" compares the left and right sonars (indices 0 and 2); a tie is broken
//! by the demonstrator's seeded generator. When no rule holds the action is SF.

use rand_core::SeedableRng;
use serde::{Deserialize, Serialize};

use crate::config::N_ACTIONS;
use crate::control::teacher::{Bumper, Cmp, Condition, SonarTest};
use crate::error::SimError;
use crate::rng::{self, SimRng};
use crate::world::Reading;

/// What a demonstrator's rule does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Choice {
    /// An action index 0..6 (MODEL.md §3).
    Action(usize),
    /// A move that depends on which side is more open.
    Open(OpenMove),
}

/// A turn toward the more open side (left sonar against right sonar).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OpenMove {
    /// LF when the left is more open, RF when the right is.
    ForwardOpen,
    /// Reverse so that the nose turns to the more open side: RR (nose left) when the
    /// left is more open, LR (nose right) when the right is.
    ReverseOpen,
}

/// One rule: when `when` holds, drive `action`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DemoRule {
    /// The condition, on the reading now (and the previous action).
    pub when: Condition,
    /// The action it drives.
    pub action: Choice,
}

/// A reactive controller in the rule format of a teacher.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Demonstrator {
    /// The rules, first match wins.
    pub rules: Vec<DemoRule>,
    /// Chance, each step, of a uniformly random forward move (LF, SF, RF) in place of
    /// the rules' choice, in [0, 1]: it breaks the bump/reverse two-cycles that purely
    /// deterministic reactive rules fall into.
    #[serde(default)]
    pub epsilon: f32,
}

const BUILTIN_NAMES: [&str; 1] = ["wander"];

fn rule(when: Condition, action: Choice) -> DemoRule {
    DemoRule { when, action }
}

fn near(index: usize, metres: f32) -> Condition {
    Condition::Sonar(SonarTest {
        index,
        op: Cmp::Less,
        metres,
    })
}

impl Demonstrator {
    /// `wander`, in order: front bumper → reverse, turning the nose to the more open
    /// side; rear bumper → forward to the more open side; forward sonar under 0.5 m →
    /// reverse as after a bump; after LR (RR) → RF (LF), to go on turning away; forward
    /// sonar under 1.2 m or up sonar under 1.0 m → forward to the more open side; left
    /// (right) sonar under 0.8 m → right (left) forward; otherwise straight forward; and
    /// one step in ten a uniformly random forward move. Decent, not perfect: walls met
    /// at a slant return no echo (the sonar's incidence limit), so it still bumps into
    /// them now and then (docs/DEMONSTRATION.md and `benches/results/demonstration.json` have
    /// its numbers).
    pub fn wander() -> Self {
        use Choice::{Action, Open};
        use OpenMove::{ForwardOpen, ReverseOpen};
        Self {
            rules: vec![
                rule(Condition::Hit(Bumper::Front), Open(ReverseOpen)),
                rule(Condition::Hit(Bumper::Rear), Open(ForwardOpen)),
                rule(near(1, 0.5), Open(ReverseOpen)),
                rule(Condition::Actions(vec![3]), Action(2)),
                rule(Condition::Actions(vec![5]), Action(0)),
                rule(near(1, 1.2), Open(ForwardOpen)),
                rule(near(3, 1.0), Open(ForwardOpen)),
                rule(near(0, 0.8), Action(2)),
                rule(near(2, 0.8), Action(0)),
                rule(Condition::Otherwise, Action(1)),
            ],
            epsilon: 0.1,
        }
    }

    /// Names accepted by [`Demonstrator::builtin`].
    pub fn builtin_names() -> &'static [&'static str] {
        &BUILTIN_NAMES
    }

    /// A shipped demonstrator by name (`wander`).
    pub fn builtin(name: &str) -> Result<Self, SimError> {
        match name.to_ascii_lowercase().as_str() {
            "wander" => Ok(Self::wander()),
            _ => Err(SimError::UnknownName {
                kind: "demonstrator",
                name: name.to_owned(),
                known: BUILTIN_NAMES.join(", "),
            }),
        }
    }

    /// Parses and validates a demonstrator from TOML.
    pub fn from_toml_str(text: &str) -> Result<Self, SimError> {
        let d: Demonstrator = toml::from_str(text).map_err(SimError::TeacherSyntax)?;
        d.validate()?;
        Ok(d)
    }

    /// Checks action and sonar indices and `epsilon`.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(0.0..=1.0).contains(&self.epsilon) {
            return Err(SimError::config("epsilon", "must be in [0, 1]"));
        }
        // The conditions are a teacher's: check them as a teacher's rules.
        let as_teacher = crate::Teacher {
            rules: self
                .rules
                .iter()
                .map(|r| crate::teacher::Rule {
                    when: r.when.clone(),
                    r: 0.0,
                })
                .collect(),
        };
        as_teacher.validate()?;
        for (i, r) in self.rules.iter().enumerate() {
            if let Choice::Action(a) = r.action
                && a >= N_ACTIONS
            {
                return Err(SimError::config(
                    format!("rules[{i}].action"),
                    "action indices are 0..6",
                ));
            }
        }
        Ok(())
    }

    /// The action for the reading now, given the previous action (`None` at the start
    /// of an episode); `rng` draws the exploration and breaks ties.
    pub fn choose(&self, previous: Option<usize>, reading: &Reading, rng: &mut SimRng) -> usize {
        let prev = previous.unwrap_or(usize::MAX);
        let choice = self
            .rules
            .iter()
            .find(|r| r.when.holds(prev, reading))
            .map_or(Choice::Action(1), |r| r.action);
        // One draw per step whatever the rule, so that the stream does not depend on it.
        let explore = rng::uniform(rng) < self.epsilon;
        let coin = rng::index(rng, 3);
        if explore {
            return coin;
        }
        let (left, right) = (reading.sonar[0], reading.sonar[2]);
        let left_open = if left == right {
            coin.is_multiple_of(2)
        } else {
            left > right
        };
        match choice {
            Choice::Action(a) => a,
            Choice::Open(OpenMove::ForwardOpen) => {
                if left_open {
                    0
                } else {
                    2
                }
            }
            Choice::Open(OpenMove::ReverseOpen) => {
                if left_open {
                    5
                } else {
                    3
                }
            }
        }
    }
}

/// A demonstrator's generator from a seed.
pub fn demonstrator_rng(seed: u64) -> SimRng {
    SimRng::seed_from_u64(seed)
}

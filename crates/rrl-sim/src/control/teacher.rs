//! Teachers (MODEL.md §4): an ordered list of rules; the first whose condition holds gives R.
//!
//! In a TOML (or JSON) config a teacher reads, for example:
//!
//! ```toml
//! [[rules]]
//! when = { hit = "any" }            # "front" | "rear" | "any"
//! r = -1.0
//! [[rules]]
//! when = { action_class = "straight_forward" }   # | "forward_turn" | "reverse"
//! r = 0.3
//! [[rules]]
//! when = { actions = [3, 5] }       # any of these action indices
//! r = -0.5
//! [[rules]]
//! when = { sonar = { index = 1, op = "<", metres = 0.5 } }   # index 0..5: left, forward, right, up, rear
//! r = -0.2
//! [[rules]]
//! when = "otherwise"
//! r = 0.8
//! ```
//!
//! When no rule matches, R is 0.

use serde::{Deserialize, Serialize};

use crate::config::{N_ACTIONS, N_SONARS};
use crate::error::SimError;
use crate::world::Reading;

/// Which bumper a hit condition looks at.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bumper {
    /// The front bumper.
    Front,
    /// The rear bumper.
    Rear,
    /// Either.
    Any,
}

/// A class of actions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionClass {
    /// SF (1).
    StraightForward,
    /// LF or RF (0, 2).
    ForwardTurn,
    /// LR, SR or RR (3, 4, 5).
    Reverse,
}

/// A comparison of a sonar range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cmp {
    /// Range strictly below the threshold.
    #[serde(rename = "<")]
    Less,
    /// Range strictly above the threshold.
    #[serde(rename = ">")]
    Greater,
}

/// A sonar test: `reading.sonar[index] op metres`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SonarTest {
    /// Sonar index (0 left, 1 forward, 2 right, 3 up, 4 rear).
    pub index: usize,
    /// The comparison.
    pub op: Cmp,
    /// Threshold (m).
    pub metres: f32,
}

/// A rule's condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Condition {
    /// A bumper touched an obstacle during the step.
    Hit(Bumper),
    /// The action taken is of this class.
    ActionClass(ActionClass),
    /// The action taken is one of these indices.
    Actions(Vec<usize>),
    /// A sonar range comparison (on the reading after the step).
    Sonar(SonarTest),
    /// Always holds.
    Otherwise,
}

impl Condition {
    /// Whether the condition holds for `action` and the reading after it.
    pub fn holds(&self, action: usize, reading: &Reading) -> bool {
        match self {
            Condition::Hit(Bumper::Front) => reading.bumper_front,
            Condition::Hit(Bumper::Rear) => reading.bumper_rear,
            Condition::Hit(Bumper::Any) => reading.hit(),
            Condition::ActionClass(ActionClass::StraightForward) => action == 1,
            Condition::ActionClass(ActionClass::ForwardTurn) => action == 0 || action == 2,
            Condition::ActionClass(ActionClass::Reverse) => (3..N_ACTIONS).contains(&action),
            Condition::Actions(set) => set.contains(&action),
            Condition::Sonar(t) => reading.sonar.get(t.index).is_some_and(|d| match t.op {
                Cmp::Less => *d < t.metres,
                Cmp::Greater => *d > t.metres,
            }),
            Condition::Otherwise => true,
        }
    }
}

/// One rule: when `when` holds, the reinforcement is `r`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    /// The condition.
    pub when: Condition,
    /// The reinforcement it gives, typically in [-1, 1].
    pub r: f32,
}

/// An ordered list of rules.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Teacher {
    /// The rules, first match wins.
    pub rules: Vec<Rule>,
}

const BUILTIN_NAMES: [&str; 5] = ["policy1", "policy2", "policy3a", "policy3b", "exploration"];

fn rule(when: Condition, r: f32) -> Rule {
    Rule { when, r }
}

impl Teacher {
    /// Checks action indices, sonar indices and values.
    pub fn validate(&self) -> Result<(), SimError> {
        for (i, rule) in self.rules.iter().enumerate() {
            // The network refuses rewards beyond MAX_REWARD, so a rule giving one would
            // stop a run at its first match; it is refused here, where it can be named.
            if !(rule.r.is_finite() && rule.r.abs() <= rrl_core::MAX_REWARD) {
                return Err(SimError::config(
                    format!("rules[{i}].r"),
                    format!(
                        "must be finite and at most 1e6 in magnitude, got {}",
                        rule.r
                    ),
                ));
            }
            match &rule.when {
                Condition::Actions(set) if set.iter().any(|a| *a >= N_ACTIONS) => {
                    return Err(SimError::config(
                        format!("rules[{i}].when.actions"),
                        "action indices are 0..6",
                    ));
                }
                Condition::Sonar(t) if t.index >= N_SONARS || !t.metres.is_finite() => {
                    return Err(SimError::config(
                        format!("rules[{i}].when.sonar"),
                        "index must be 0..5, metres finite",
                    ));
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Parses and validates a teacher from TOML.
    pub fn from_toml_str(text: &str) -> Result<Self, SimError> {
        let t: Teacher = toml::from_str(text).map_err(SimError::TeacherSyntax)?;
        t.validate()?;
        Ok(t)
    }

    /// The reinforcement for `action` given the reading after it: the first
    /// matching rule's `r`, or 0 when none matches.
    pub fn reinforcement(&self, action: usize, reading: &Reading) -> f32 {
        self.rules
            .iter()
            .find(|r| r.when.holds(action, reading))
            .map_or(0.0, |r| r.r)
    }

    /// Policy 1, punish only: hit → -1; otherwise 0.
    pub fn policy1() -> Self {
        Self {
            rules: vec![
                rule(Condition::Hit(Bumper::Any), -1.0),
                rule(Condition::Otherwise, 0.0),
            ],
        }
    }

    /// Policy 2, reward only: hit → 0; otherwise +0.8.
    pub fn policy2() -> Self {
        Self {
            rules: vec![
                rule(Condition::Hit(Bumper::Any), 0.0),
                rule(Condition::Otherwise, 0.8),
            ],
        }
    }

    /// Policy 3A, punishment smaller than reward: hit → -0.4; otherwise +0.8.
    pub fn policy3a() -> Self {
        Self {
            rules: vec![
                rule(Condition::Hit(Bumper::Any), -0.4),
                rule(Condition::Otherwise, 0.8),
            ],
        }
    }

    /// Policy 3B, obstacle avoidance (the paper's): hit → -1; otherwise +0.8.
    pub fn policy3b() -> Self {
        Self {
            rules: vec![
                rule(Condition::Hit(Bumper::Any), -1.0),
                rule(Condition::Otherwise, 0.8),
            ],
        }
    }

    /// Exploration (the paper's): hit → -1; straight forward → +0.3;
    /// forward turn → +0.1; reverse → -0.8.
    pub fn exploration() -> Self {
        Self {
            rules: vec![
                rule(Condition::Hit(Bumper::Any), -1.0),
                rule(Condition::ActionClass(ActionClass::StraightForward), 0.3),
                rule(Condition::ActionClass(ActionClass::ForwardTurn), 0.1),
                rule(Condition::ActionClass(ActionClass::Reverse), -0.8),
            ],
        }
    }

    /// Names accepted by [`Teacher::builtin`].
    pub fn builtin_names() -> &'static [&'static str] {
        &BUILTIN_NAMES
    }

    /// A shipped policy by name (`policy1`, `policy2`, `policy3a`, `policy3b`,
    /// `exploration`; also `1`, `2`, `3a`, `3b`).
    pub fn builtin(name: &str) -> Result<Self, SimError> {
        match name.to_ascii_lowercase().trim_start_matches("policy") {
            "1" => Ok(Self::policy1()),
            "2" => Ok(Self::policy2()),
            "3a" => Ok(Self::policy3a()),
            "3b" => Ok(Self::policy3b()),
            "exploration" => Ok(Self::exploration()),
            _ => Err(SimError::UnknownName {
                kind: "teacher",
                name: name.to_owned(),
                known: BUILTIN_NAMES.join(", "),
            }),
        }
    }
}

//! Staged learning (the paper's first proposed direction): a schedule of teachers,
//! each in force until a step count is reached or a criterion holds.

use serde::{Deserialize, Serialize};

use crate::control::teacher::Teacher;
use crate::error::SimError;

/// When a stage ends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Until {
    /// Never: the last stage.
    Forever,
    /// After this many steps in the stage.
    Steps(usize),
    /// Once the hit rate over the last `window` steps of the stage is below `rate`
    /// (for example 0.05 over 100 steps).
    HitRateBelow {
        /// Fraction of steps with a hit, in [0, 1].
        rate: f32,
        /// Steps in the window (at least 1); the criterion is not tested before the
        /// stage has run this many steps.
        window: usize,
    },
}

/// One stage: a teacher and when it ends.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// The teacher in force.
    pub teacher: Teacher,
    /// When the next stage takes over.
    pub until: Until,
}

/// An ordered list of stages; a single teacher is a one-stage schedule.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Schedule {
    /// The stages, in order. After the last one ends, it stays in force.
    pub stages: Vec<Stage>,
}

impl From<Teacher> for Schedule {
    fn from(teacher: Teacher) -> Self {
        Self {
            stages: vec![Stage {
                teacher,
                until: Until::Forever,
            }],
        }
    }
}

impl Schedule {
    /// Check every stage; the error names it (`stages[1].until.window`).
    pub fn validate(&self) -> Result<(), SimError> {
        if self.stages.is_empty() {
            return Err(SimError::config("stages", "need at least one stage"));
        }
        for (i, s) in self.stages.iter().enumerate() {
            s.teacher
                .validate()
                .map_err(|e| SimError::config(format!("stages[{i}].teacher"), e.to_string()))?;
            match s.until {
                Until::HitRateBelow { rate, window } => {
                    if !(0.0..=1.0).contains(&rate) {
                        return Err(SimError::config(
                            format!("stages[{i}].until.rate"),
                            "must be in [0, 1]",
                        ));
                    }
                    if window == 0 {
                        return Err(SimError::config(
                            format!("stages[{i}].until.window"),
                            "must be at least 1",
                        ));
                    }
                }
                Until::Steps(0) => {
                    return Err(SimError::config(
                        format!("stages[{i}].until.steps"),
                        "must be at least 1",
                    ));
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// Where a run is in its schedule: the stage, its step count and its window of hits.
#[derive(Clone, Debug)]
pub struct Progress {
    stage: usize,
    steps_in_stage: usize,
    /// Ring buffer of the last `window` hits of the stage (for `HitRateBelow`).
    hits: Vec<bool>,
    n_hits: usize,
}

impl Progress {
    /// At the start of the first stage.
    pub fn new(schedule: &Schedule) -> Self {
        let mut p = Self {
            stage: 0,
            steps_in_stage: 0,
            hits: Vec::new(),
            n_hits: 0,
        };
        p.enter(schedule, 0);
        p
    }

    fn enter(&mut self, schedule: &Schedule, stage: usize) {
        self.stage = stage;
        self.steps_in_stage = 0;
        self.n_hits = 0;
        let window = match schedule.stages[stage].until {
            Until::HitRateBelow { window, .. } => window,
            _ => 0,
        };
        self.hits.clear();
        self.hits.resize(window, false);
    }

    /// Index of the stage in force.
    pub fn stage(&self) -> usize {
        self.stage
    }

    /// Record one step's hit; moves to the next stage when the current one ends.
    pub fn record(&mut self, schedule: &Schedule, hit: bool) {
        let until = &schedule.stages[self.stage].until;
        if !self.hits.is_empty() {
            let slot = self.steps_in_stage % self.hits.len();
            self.n_hits = self.n_hits + usize::from(hit) - usize::from(self.hits[slot]);
            self.hits[slot] = hit;
        }
        self.steps_in_stage += 1;
        let done = match *until {
            Until::Forever => false,
            Until::Steps(n) => self.steps_in_stage >= n,
            Until::HitRateBelow { rate, window } => {
                self.steps_in_stage >= window && (self.n_hits as f32) < rate * window as f32
            }
        };
        if done && self.stage + 1 < schedule.stages.len() {
            self.enter(schedule, self.stage + 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_stage(until: Until) -> Schedule {
        Schedule {
            stages: vec![
                Stage {
                    teacher: Teacher::policy3b(),
                    until,
                },
                Stage {
                    teacher: Teacher::exploration(),
                    until: Until::Forever,
                },
            ],
        }
    }

    #[test]
    fn a_step_count_switches_exactly_there() {
        let s = two_stage(Until::Steps(3));
        let mut p = Progress::new(&s);
        for t in 0..3 {
            assert_eq!(p.stage(), 0, "step {t}");
            p.record(&s, true);
        }
        assert_eq!(p.stage(), 1);
    }

    #[test]
    fn a_hit_rate_criterion_waits_for_a_full_window() {
        let s = two_stage(Until::HitRateBelow {
            rate: 0.3,
            window: 4,
        });
        let mut p = Progress::new(&s);
        for hit in [true, true, false, false, false] {
            p.record(&s, hit);
        }
        // window after 5 steps: [true, false, false, false] → 1 hit < 0.3·4 = 1.2
        assert_eq!(p.stage(), 1);
        let mut q = Progress::new(&s);
        for _ in 0..3 {
            q.record(&s, false);
        }
        assert_eq!(q.stage(), 0, "not before the window is full");
    }

    #[test]
    fn bad_stages_are_named() {
        let e = two_stage(Until::HitRateBelow {
            rate: 2.0,
            window: 4,
        })
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("stages[0].until.rate"), "{e}");
        assert!(Schedule { stages: vec![] }.validate().is_err());
    }
}

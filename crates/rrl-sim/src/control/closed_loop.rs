//! The paper's closed loop, all in Rust: sense → code (MODEL.md §2) → network step
//! (MODEL.md §1.2) → act → teacher (MODEL.md §4) → the reinforcement goes with the next step.
//!
//! One row of the [`Log`] per control step `t`: the action chosen at `t`, what the
//! network reported while choosing it (`r_internal`, the R' of the learning done at
//! `t` for the action of `t-1`; `prediction`), the outcome of the action (hit,
//! bumpers, pose and sonar after it) and the teacher's `reward` for it, which the
//! network receives at `t+1`.

use rrl_core::Network;

use crate::config::N_SONARS;
use crate::control::coding::Coding;
use crate::control::demonstrator::{Demonstrator, demonstrator_rng};
use crate::control::schedule::{Progress, Schedule};
use crate::error::SimError;
use crate::world::World;

/// Errors of a closed-loop run: the simulator's or the network's.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoopError {
    /// From the world, the coding or the schedule.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// From the network (input length, overflow, ...).
    #[error("network: {0}")]
    Network(#[from] rrl_core::Error),
}

/// How long to run and when to start an episode anew.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoopConfig {
    /// Control steps to run.
    pub steps: usize,
    /// Put the car back at a start pose (and call `reset_traces`) every this many
    /// steps; `None` learns continuously, as the paper does.
    pub episode_steps: Option<usize>,
    /// Keep G of every step (steps × n_features floats) for activity rasters.
    pub record_g: bool,
}

/// The first `steps` steps of a run driven by a demonstrator (MODEL.md §1.3): the
/// network learns by `Network::demonstrate` from the demonstrator's actions, then
/// drives on its own.
#[derive(Clone, Debug, PartialEq)]
pub struct Demonstration {
    /// Who drives.
    pub demonstrator: Demonstrator,
    /// How many steps, from the first.
    pub steps: usize,
    /// ρ, the reinforcement a demonstrated action carries (MODEL.md §1.3).
    pub reward: f32,
    /// Seed of the demonstrator's own generator (exploration, ties).
    pub seed: u64,
}

/// The per-step record of a run, one entry per control step in each column.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Log {
    /// The teacher's R for the action of this step (MODEL.md §4).
    pub reward: Vec<f32>,
    /// R' of this step's learning (eq. 20); 0 on the first step of an episode.
    pub r_internal: Vec<f32>,
    /// P_new of this step (B.7).
    pub prediction: Vec<f32>,
    /// The action chosen (MODEL.md §3).
    pub action: Vec<u8>,
    /// A bumper touched during the action.
    pub hit: Vec<bool>,
    /// The front bumper touched.
    pub bumper_front: Vec<bool>,
    /// The rear bumper touched.
    pub bumper_rear: Vec<bool>,
    /// Body-centre x after the action (m).
    pub x: Vec<f32>,
    /// Body-centre y after the action (m).
    pub y: Vec<f32>,
    /// Heading after the action (rad).
    pub heading: Vec<f32>,
    /// Sonar ranges after the action (m), `N_SONARS` per step, row-major.
    pub sonar: Vec<f32>,
    /// Index of the teacher stage in force.
    pub stage: Vec<u16>,
    /// Episode number (0 when learning continuously).
    pub episode: Vec<u32>,
    /// Number of local winners (eq. 2) in this step.
    pub n_winners: Vec<u32>,
    /// The action was a demonstrator's (MODEL.md §1.3), not the network's choice.
    pub demonstrated: Vec<bool>,
    /// G of every step, row-major steps × n_features (empty unless `record_g`).
    pub g: Vec<f32>,
}

impl Log {
    /// A log with room for `n` steps (and `g_len` values of G), or `TooLarge` when the
    /// memory cannot be had (no abort).
    fn try_with_capacity(n: usize, g_len: usize) -> Result<Self, LoopError> {
        let mut log = Self::default();
        let too_large = |_| {
            LoopError::Network(rrl_core::Error::TooLarge {
                what: "log (steps)",
            })
        };
        for v in [
            &mut log.reward,
            &mut log.r_internal,
            &mut log.prediction,
            &mut log.x,
            &mut log.y,
            &mut log.heading,
        ] {
            v.try_reserve_exact(n).map_err(too_large)?;
        }
        for v in [
            &mut log.hit,
            &mut log.bumper_front,
            &mut log.bumper_rear,
            &mut log.demonstrated,
        ] {
            v.try_reserve_exact(n).map_err(too_large)?;
        }
        log.action.try_reserve_exact(n).map_err(too_large)?;
        log.stage.try_reserve_exact(n).map_err(too_large)?;
        log.episode.try_reserve_exact(n).map_err(too_large)?;
        log.n_winners.try_reserve_exact(n).map_err(too_large)?;
        let sonar = n.checked_mul(N_SONARS).ok_or(rrl_core::Error::TooLarge {
            what: "log (steps)",
        })?;
        log.sonar.try_reserve_exact(sonar).map_err(too_large)?;
        log.g.try_reserve_exact(g_len).map_err(|_| {
            LoopError::Network(rrl_core::Error::TooLarge {
                what: "record_g (steps * n_features)",
            })
        })?;
        Ok(log)
    }

    /// Number of steps logged.
    pub fn len(&self) -> usize {
        self.action.len()
    }

    /// Whether nothing was logged.
    pub fn is_empty(&self) -> bool {
        self.action.is_empty()
    }
}

/// Run the closed loop for `cfg.steps` steps from the world's current reading.
/// The network and world are left as the run ends (trained, and where the car is).
pub fn run(
    world: &mut World,
    net: &mut Network,
    coding: &Coding,
    schedule: &Schedule,
    cfg: &LoopConfig,
) -> Result<Log, LoopError> {
    run_demonstrated(world, net, coding, schedule, cfg, None)
}

/// [`run`], with the first `demo.steps` steps driven by `demo.demonstrator` (MODEL.md
/// §1.3; the teacher's R is given as always, and the network learns through
/// `Network::demonstrate`). `None` is [`run`] exactly.
pub fn run_demonstrated(
    world: &mut World,
    net: &mut Network,
    coding: &Coding,
    schedule: &Schedule,
    cfg: &LoopConfig,
    demo: Option<&Demonstration>,
) -> Result<Log, LoopError> {
    schedule.validate()?;
    if let Some(d) = demo {
        d.demonstrator.validate()?;
        if !(d.reward.is_finite() && d.reward.abs() <= rrl_core::MAX_REWARD) {
            return Err(SimError::config(
                "demonstration.reward",
                "must be finite and at most 1e6 in magnitude",
            )
            .into());
        }
    }
    let mut demo_rng = demonstrator_rng(demo.map_or(0, |d| d.seed));
    if cfg.episode_steps == Some(0) {
        return Err(SimError::config("episode_steps", "must be at least 1").into());
    }
    let g_len = if cfg.record_g {
        cfg.steps
            .checked_mul(net.config().n_features)
            .ok_or(rrl_core::Error::TooLarge {
                what: "record_g (steps * n_features)",
            })?
    } else {
        0
    };
    let mut log = Log::try_with_capacity(cfg.steps, g_len)?;
    let mut inputs = vec![0.0f32; coding.n_inputs()];
    let mut reading = world.reading();
    coding.encode(&reading, &mut inputs)?;
    let mut previous = None;
    let mut progress = Progress::new(schedule);
    let mut reward = None;
    let mut episode = 0u32;
    for t in 0..cfg.steps {
        if cfg.episode_steps.is_some_and(|n| t > 0 && t % n == 0) {
            episode += 1;
            reading = world.reset(None);
            coding.encode(&reading, &mut inputs)?;
            net.reset_traces();
            reward = None;
            previous = None;
        }
        let demonstrator = demo.filter(|d| t < d.steps);
        let report = match demonstrator {
            Some(d) => {
                let a = d.demonstrator.choose(previous, &reading, &mut demo_rng);
                net.demonstrate(&inputs, reward, a, d.reward)?
            }
            None => net.step(&inputs, reward)?,
        };
        let action = report.action;
        log.r_internal.push(report.r_internal);
        log.prediction.push(report.prediction);
        log.n_winners
            .push(report.winners.iter().filter(|&&w| w).count() as u32);
        if cfg.record_g {
            log.g.extend_from_slice(report.g);
        }
        let out = world.step(action)?;
        let teacher = &schedule.stages[progress.stage()].teacher;
        let r = teacher.reinforcement(action, &out.reading);
        log.reward.push(r);
        log.action.push(action as u8);
        log.hit.push(out.hit);
        log.bumper_front.push(out.bumper_front);
        log.bumper_rear.push(out.bumper_rear);
        log.x.push(out.pose.x);
        log.y.push(out.pose.y);
        log.heading.push(out.pose.heading);
        log.sonar.extend_from_slice(&out.reading.sonar);
        log.stage.push(progress.stage() as u16);
        log.episode.push(episode);
        log.demonstrated.push(demonstrator.is_some());
        progress.record(schedule, out.hit);
        coding.encode(&out.reading, &mut inputs)?;
        reading = out.reading;
        previous = Some(action);
        reward = Some(r);
    }
    Ok(log)
}

//! [`VecWorld`]: N independent worlds stepped in one call (for vector envs).

use crate::arena::Arena;
use crate::config::CarConfig;
use crate::control::coding::Coding;
use crate::error::SimError;
use crate::world::{Reading, StepOutcome, World};

/// N worlds on one arena and config; world `i` is seeded with `seed + i`.
#[derive(Clone, Debug)]
pub struct VecWorld {
    worlds: Vec<World>,
}

fn check_len(name: &'static str, expected: usize, got: usize) -> Result<(), SimError> {
    if expected == got {
        Ok(())
    } else {
        Err(SimError::BufferSize {
            name,
            expected,
            got,
        })
    }
}

impl VecWorld {
    /// `n` worlds (n >= 1), world `i` seeded with `seed.wrapping_add(i)`. They share
    /// one scene, so each costs its pose, reading and generator only; when even those
    /// cannot be had, `TooLarge` (never an abort).
    pub fn new(arena: &Arena, config: CarConfig, n: usize, seed: u64) -> Result<Self, SimError> {
        if n == 0 {
            return Err(SimError::config("n", "need at least one world"));
        }
        let first = World::new(arena, config, seed)?;
        let mut worlds = Vec::new();
        worlds
            .try_reserve_exact(n)
            .map_err(|_| SimError::TooLarge { what: "num_worlds" })?;
        for i in 1..n as u64 {
            worlds.push(first.with_seed(seed.wrapping_add(i)));
        }
        worlds.insert(0, first); // within the capacity reserved: no allocation
        Ok(Self { worlds })
    }

    /// Number of worlds.
    pub fn len(&self) -> usize {
        self.worlds.len()
    }

    /// Always false (a `VecWorld` has at least one world).
    pub fn is_empty(&self) -> bool {
        self.worlds.is_empty()
    }

    /// The worlds.
    pub fn worlds(&self) -> &[World] {
        &self.worlds
    }

    /// The worlds, mutably (to reset or move one).
    pub fn worlds_mut(&mut self) -> &mut [World] {
        &mut self.worlds
    }

    /// Resets every world (world `i` re-seeded with `seed + i` when `seed` is given).
    pub fn reset(&mut self, seed: Option<u64>, readings: &mut [Reading]) -> Result<(), SimError> {
        check_len("readings", self.worlds.len(), readings.len())?;
        for (i, (w, r)) in self.worlds.iter_mut().zip(readings).enumerate() {
            *r = w.reset(seed.map(|s| s.wrapping_add(i as u64)));
        }
        Ok(())
    }

    /// Steps world `i` with `actions[i]` into `outcomes[i]`. All actions are
    /// checked first, so on error no world has moved.
    pub fn step(
        &mut self,
        actions: &[usize],
        outcomes: &mut [StepOutcome],
    ) -> Result<(), SimError> {
        check_len("actions", self.worlds.len(), actions.len())?;
        check_len("outcomes", self.worlds.len(), outcomes.len())?;
        if let Some(a) = actions.iter().find(|a| **a >= crate::config::N_ACTIONS) {
            return Err(SimError::InvalidAction(*a));
        }
        for ((w, a), o) in self.worlds.iter_mut().zip(actions).zip(outcomes) {
            *o = w.step(*a)?;
        }
        Ok(())
    }

    /// As [`VecWorld::step`], but only the worlds with `active[i]` move (for a
    /// vector env's autoreset); the others' actions are ignored and their outcomes
    /// left as they are. The active worlds' actions are checked first: on error no
    /// world has moved.
    pub fn step_active(
        &mut self,
        actions: &[usize],
        active: &[bool],
        outcomes: &mut [StepOutcome],
    ) -> Result<(), SimError> {
        check_len("actions", self.worlds.len(), actions.len())?;
        check_len("active", self.worlds.len(), active.len())?;
        check_len("outcomes", self.worlds.len(), outcomes.len())?;
        let mut live = actions.iter().zip(active).filter(|(_, on)| **on);
        if let Some((a, _)) = live.find(|(a, _)| **a >= crate::config::N_ACTIONS) {
            return Err(SimError::InvalidAction(*a));
        }
        let worlds = self.worlds.iter_mut().zip(actions).zip(active);
        for (((w, a), on), o) in worlds.zip(outcomes) {
            if *on {
                *o = w.step(*a)?;
            }
        }
        Ok(())
    }

    /// Codes every world's last reading into `out` (`len() * coding.n_inputs()`, row per world).
    pub fn encode(&self, coding: &Coding, out: &mut [f32]) -> Result<(), SimError> {
        let n = coding.n_inputs();
        check_len("out", self.worlds.len() * n, out.len())?;
        for (w, row) in self.worlds.iter().zip(out.chunks_exact_mut(n)) {
            coding.encode(&w.reading(), row)?;
        }
        Ok(())
    }
}

//! `rrl-onboard`: the rrl controller on the robot's own computer. Sensor frames come
//! in one per line (stdin or a serial device), one action goes out per frame, and the
//! network learns online from the teacher's reward, with checkpoints.
//!
//! The library holds what the binary is made of, so that tests drive it directly:
//! [`protocol`] (the line protocol and its faults), [`controller`] (one frame in, one
//! action out, and the fault policy), [`cli`] (the command line) and [`lines`]
//! (a bounded line reader that reuses its buffer).

pub mod cli;
pub mod controller;
pub mod lines;
pub mod protocol;

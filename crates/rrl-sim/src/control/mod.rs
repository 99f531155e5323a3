//! The paper's loop and what drives it: MODEL.md §2's coding of a reading (and the
//! car's sonar range that follows from it), MODEL.md §4's teachers, staged teachers,
//! and the closed loop that runs a network in a world.
//!
//! | module | holds |
//! |---|---|
//! | `coding` | [`crate::Coding`]: a reading into the network's inputs (MODEL.md §2); `CarConfig::with_coding_range` |
//! | `teacher` | [`crate::Teacher`]: rules from a reading and an action to R (MODEL.md §4) |
//! | `demonstrator` | [`crate::Demonstrator`]: rules from a reading to an action, who drives while the network learns by demonstration (MODEL.md §1.3) |
//! | `schedule` | staged teachers: one until a step count or a hit-rate criterion, then the next |
//! | `closed_loop` | code, step, act, teach, log: the paper's loop in Rust |

pub mod closed_loop;
pub(crate) mod coding;
pub mod demonstrator;
pub mod schedule;
pub mod teacher;

//! The simulator's error type: every fallible call returns [`SimError`].

use thiserror::Error;

/// Everything that can go wrong in `rrl-sim`. Nothing in the crate panics on bad
/// input; it returns one of these, naming the offending field.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A configuration value is out of range, NaN or infinite.
    #[error("invalid config: {field}: {reason}")]
    InvalidConfig {
        /// Path of the bad field, e.g. `sonars[1].n_rays`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An action index outside `0..6`.
    #[error("invalid action {0}: actions are 0 LF, 1 SF, 2 RF, 3 LR, 4 SR, 5 RR")]
    InvalidAction(usize),
    /// The arena file is not valid TOML or does not match the format (the message
    /// carries toml's line and column).
    #[error("arena file: {0}")]
    ArenaSyntax(#[from] toml::de::Error),
    /// The arena parsed but is semantically invalid.
    #[error("invalid arena: {field}: {reason}")]
    InvalidArena {
        /// Path of the bad field, e.g. `walls[2].points`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// No built-in arena or teacher of that name.
    #[error("unknown {kind} `{name}` (known: {known})")]
    UnknownName {
        /// `arena` or `teacher`.
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// Comma-separated list of the names that exist.
        known: String,
    },
    /// A car pose overlaps an obstacle or is not finite.
    #[error("pose ({x}, {y}, {heading}) is blocked: {reason}")]
    BlockedPose {
        /// x (m).
        x: f32,
        /// y (m).
        y: f32,
        /// heading (rad).
        heading: f32,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// A caller-supplied buffer has the wrong length.
    #[error("buffer `{name}` has length {got}, expected {expected}")]
    BufferSize {
        /// Which buffer.
        name: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// Reading an arena file failed.
    #[error("io: {0}")]
    Io(#[from] std::io::Error),
    /// A teacher's rules are not valid TOML or do not match the format (the message
    /// carries toml's line and column).
    #[error("teacher rules: {0}")]
    TeacherSyntax(toml::de::Error),
    /// A sensor reading handed to the coding is NaN, infinite or negative.
    #[error("sonar {sonar} reading is NaN, infinite or negative (faulty sensor)")]
    InvalidReading {
        /// The sonar: 0 left, 1 forward, 2 right, 3 up, 4 rear.
        sonar: usize,
    },
    /// More worlds (or other buffers) than memory can hold.
    #[error("`{what}` is too large to allocate")]
    TooLarge {
        /// What is too large.
        what: &'static str,
    },
}

impl SimError {
    /// Shorthand for [`SimError::InvalidConfig`].
    pub(crate) fn config(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidConfig {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// Shorthand for [`SimError::InvalidArena`].
    pub(crate) fn arena(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidArena {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite and inside `[lo, hi]`, naming `field` otherwise.
pub(crate) fn check_range(field: &str, value: f32, lo: f32, hi: f32) -> Result<(), SimError> {
    if !value.is_finite() {
        return Err(SimError::config(
            field,
            format!("must be finite, got {value}"),
        ));
    }
    if value < lo || value > hi {
        return Err(SimError::config(
            field,
            format!("must be in [{lo}, {hi}], got {value}"),
        ));
    }
    Ok(())
}

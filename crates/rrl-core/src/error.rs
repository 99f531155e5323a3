//! The crate's one error type: small, `Copy`, and naming the problem.

use core::fmt;

/// Everything that can go wrong in `rrl-core`. Every variant names what was wrong,
/// so that a message shown to a user points at the parameter, key or input at fault.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Error {
    /// A configuration parameter is outside its allowed range.
    InvalidParameter {
        /// The parameter's name as in MODEL.md §1 (`alpha`, `lambda_`, `neighborhood`, ...).
        name: &'static str,
        /// What the parameter must satisfy, e.g. `"in [0, 1]"`.
        expected: &'static str,
    },
    /// The input vector does not have `n_inputs` elements.
    InputLength {
        /// `n_inputs` of the network.
        expected: usize,
        /// The length that was passed.
        got: usize,
    },
    /// An input element is NaN or infinite.
    NonFiniteInput {
        /// Index of the first offending element.
        index: usize,
    },
    /// The reinforcement is NaN or infinite.
    NonFiniteReward,
    /// An input element's magnitude exceeds [`crate::MAX_INPUT`] (coded inputs lie in
    /// [0, 1]; far larger ones make the predictor diverge).
    InputTooLarge {
        /// Index of the first offending element.
        index: usize,
    },
    /// The reinforcement's magnitude exceeds [`crate::MAX_REWARD`].
    RewardTooLarge,
    /// The sizes would need more memory than can be allocated (or than
    /// [`crate::MAX_SYNAPSES`] allows).
    TooLarge {
        /// What is too large (`"n_inputs * n_features"`, `"log"`, ...).
        what: &'static str,
    },
    /// A sensor reading is NaN, infinite or negative (a faulty sensor).
    InvalidReading {
        /// The sonar: 0 left, 1 forward, 2 right, 3 up, 4 rear.
        sonar: usize,
    },
    /// A quantity computed during the step left its safe range (the step was refused
    /// before it changed any state): the predictor diverged (|R'| above
    /// [`crate::MAX_INTERNAL`], or P not finite). Inputs far outside [0, 1] or a large μ
    /// cause this; the name says which quantity.
    NumericalOverflow {
        /// `"z"` (net input), `"prediction"` or `"r_internal"`.
        quantity: &'static str,
    },
    /// An array given to `set_state` has the wrong number of elements.
    StateShape {
        /// The MODEL.md §1.1 key (`w_in`, `mask_in`, ...).
        key: &'static str,
        /// Number of elements expected.
        expected: usize,
        /// Number of elements given.
        got: usize,
    },
    /// A checkpoint is truncated, corrupted, of another format version, or does not
    /// decode.
    Checkpoint {
        /// What is wrong with it.
        problem: &'static str,
    },
    /// An array given to `set_state` breaks an invariant of MODEL.md §1.1 / 1.2.
    InvalidState {
        /// The MODEL.md §1.1 key.
        key: &'static str,
        /// What is wrong, e.g. `"weight off its mask"`.
        problem: &'static str,
    },
    /// A demonstrated action (`Network::demonstrate`, MODEL.md §1.3) is not one of the
    /// network's `n_actions` actions.
    ActionOutOfRange {
        /// The action given.
        action: usize,
        /// `n_actions` of the network.
        n_actions: usize,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Error::InvalidParameter { name, expected } => {
                write!(f, "invalid parameter `{name}`: must be {expected}")
            }
            Error::InputLength { expected, got } => {
                write!(
                    f,
                    "input vector has {got} elements, expected n_inputs = {expected}"
                )
            }
            Error::NonFiniteInput { index } => {
                write!(f, "input element {index} is NaN or infinite")
            }
            Error::NonFiniteReward => write!(f, "reward is NaN or infinite"),
            Error::InputTooLarge { index } => write!(
                f,
                "input element {index} exceeds {} in magnitude (coded inputs lie in [0, 1])",
                crate::MAX_INPUT
            ),
            Error::RewardTooLarge => {
                write!(f, "reward exceeds {:e} in magnitude", crate::MAX_REWARD)
            }
            Error::TooLarge { what } => write!(f, "`{what}` is too large to allocate"),
            Error::InvalidReading { sonar } => {
                write!(
                    f,
                    "sonar {sonar} reading is NaN, infinite or negative (faulty sensor)"
                )
            }
            Error::NumericalOverflow { quantity } => write!(
                f,
                "`{quantity}` overflowed: the predictor diverged and the step was refused \
                 (inputs far outside [0, 1], or mu too large)"
            ),
            Error::StateShape { key, expected, got } => write!(
                f,
                "state key `{key}` has {got} elements, expected {expected}"
            ),
            Error::Checkpoint { problem } => write!(f, "checkpoint rejected: {problem}"),
            Error::InvalidState { key, problem } => {
                write!(f, "state key `{key}` is invalid: {problem}")
            }
            Error::ActionOutOfRange { action, n_actions } => write!(
                f,
                "demonstrated action {action} is not an action of this network \
                 (n_actions = {n_actions}: 0..{n_actions})"
            ),
        }
    }
}

impl core::error::Error for Error {}

//! The shipped arenas (`arenas/*.toml`, embedded at compile time).

use crate::arena::Arena;
use crate::error::SimError;

/// `(name, TOML text)` of every shipped arena.
const BUILTINS: [(&str, &str); 4] = [
    ("room", include_str!("../../arenas/room.toml")),
    ("lab", include_str!("../../arenas/lab.toml")),
    ("corridor", include_str!("../../arenas/corridor.toml")),
    ("clutter", include_str!("../../arenas/clutter.toml")),
];

impl Arena {
    /// Names accepted by [`Arena::builtin`]: `room` (the paper's Figure 8: walls
    /// only, 6 m × 4 m), `lab`, `corridor`, `clutter`.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTINS.iter().map(|(n, _)| *n).collect()
    }

    /// A shipped arena by name.
    pub fn builtin(name: &str) -> Result<Self, SimError> {
        let (_, text) =
            BUILTINS
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| SimError::UnknownName {
                    kind: "arena",
                    name: name.to_owned(),
                    known: Self::builtin_names().join(", "),
                })?;
        Self::from_toml_str(text)
    }

    /// The TOML source of a shipped arena (to copy and edit).
    pub fn builtin_source(name: &str) -> Option<&'static str> {
        BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }
}

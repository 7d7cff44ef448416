//! One request per command: what each `aerostat` subcommand, Python function and web-page
//! call asks, as one value validated on construction, with one method that answers it and
//! returns the document the CLI prints (`--json`) or writes.
//!
//! The front ends only convert: the CLI its clap arguments (`TryFrom<&…Args>` in `src/cli/`),
//! Python its keywords (`python/src/`), `aerostat serve` the CLI's parser again. Files,
//! progress, printing and exit codes stay with them; what a request checks and how it is
//! answered is written here once. A message names a field as the caller spells it
//! ([`Names`]: `--node-spacing-m` on the command line, `node_spacing_m` in Python).
//!
//! | request | command | answer |
//! |---|---|---|
//! | [`Ascent`] | `ascent` | [`crate::ascent::Ascent`] |
//! | [`Profile`] | `profile` | [`crate::ascent::ProfileDoc`] |
//! | [`Verify`] | `verify` | [`crate::verify::Comparison`] |
//! | [`Envelope`] | `envelope`, `plot envelope` | [`crate::envelope::EnvelopeDoc`] |

mod single;

pub use single::{Answered, Ascent, Envelope, EnvelopeAnswer, Profile, Verify};

/// How a front end spells the fields a message names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Names {
    /// Command-line flags: `--node-spacing-m`, `--method segments`.
    Flags,
    /// Python keywords: `node_spacing_m`, `method="segments"`.
    Keywords,
}

impl Names {
    /// The field `snake_name` (`node_spacing_m`) as this front end writes it.
    pub fn field(self, snake_name: &str) -> String {
        match self {
            Names::Flags => format!("--{}", snake_name.replace('_', "-")),
            Names::Keywords => snake_name.to_owned(),
        }
    }

    /// The field `snake_name` set to the choice `value` (`--method segments`,
    /// `method="segments"`).
    pub fn choice(self, snake_name: &str, value: &str) -> String {
        match self {
            Names::Flags => format!("{} {value}", self.field(snake_name)),
            Names::Keywords => format!("{snake_name}=\"{value}\""),
        }
    }
}

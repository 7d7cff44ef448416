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
//! | [`Build`] | `build` (and the databases built on demand) | [`crate::store::Built`] |
//! | [`Query`] | `query`, `plot query` | [`crate::query::Answer`] |
//! | [`Batch`] | `batch` | [`crate::query::batch::BatchRow`]s |
//! | [`Design`] | `design`, `plot design` | [`crate::robust::DesignDoc`] |
//! | [`DesignBatch`] | `design-batch` | [`DesignBatchRow`]s |
//! | [`Climate`] | `climate` | [`ClimateDoc`] (rows to a sink, and the summary) |
//! | [`Availability`] | `design --profiles … --availability A` | [`AvailabilityDoc`] |

mod climate;
mod database;
mod robust;
mod single;

pub use crate::error::Names;
pub use climate::{Availability, AvailabilityDoc, Climate, ClimateDesign, ClimateDoc};
pub use database::{Batch, Build, GridSpec, Query};
pub use robust::{Design, DesignBatch, DesignBatchRow, DesignBatchStatus};
pub use single::{
    Answered, Ascent, Envelope, EnvelopeAnswer, MomentCurve, Profile, Trim, TrimSweep, Verify,
};

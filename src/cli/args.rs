//! The command line's top: the `aerostat` parser and its subcommands. Each subcommand's
//! arguments live beside its code (`ascent.rs`, `query.rs`, `plot/mod.rs`, …) and the flag
//! groups several share in `flags.rs`; this file only names them.

use clap::{Parser, Subcommand};

use super::flags::DesignArgs;
use super::plot::PlotCommand;
use super::{ascent::AscentArgs, batch::BatchArgs, build::BuildArgs, profile::ProfileArgs};
use super::{query::QueryArgs, verify::VerifyArgs};

/// Design tethered spherical helium balloons (Ni et al. 2025 quasi-static model).
#[derive(Debug, Parser)]
#[command(name = "aerostat", version, about, long_about = None)]
pub struct Cli {
    /// What to compute.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The ascent as tether is paid out: path, maximum altitude, tensions.
    ///
    /// Example: aerostat ascent --diameter-m 6 --wind-speed-m-per-s 4 --out path.csv
    Ascent(AscentArgs),
    /// The equilibrium at one released tether length: altitude, drift, tether nodes.
    ///
    /// Example: aerostat profile --length-m 1000 --json
    Profile(ProfileArgs),
    /// Cross-check one length with the segment, continuous and finite-element models.
    ///
    /// Example: aerostat verify --length-m 1000 --elements 40 --json
    Verify(VerifyArgs),
    /// Build the design database: a parallel sweep over diameter × tether length into Parquet.
    ///
    /// Example: aerostat build --d-max-m 10 --out data/design.parquet --threads 2
    Build(BuildArgs),
    /// Inverse design: give two of drift, altitude, diameter, length; get the other two.
    ///
    /// Example: aerostat query --x-m 4000 --h-m 4000
    Query(QueryArgs),
    /// Inverse design for every row of a CSV target list.
    ///
    /// Example: aerostat batch queries/paper.csv -o results.csv
    Batch(BatchArgs),
    /// One design (D, L) across a range of wind speeds: altitude, drift, tension, grounding.
    ///
    /// Example: aerostat envelope --d-m 8.4164 --l-m 6027.86 --wind-m-per-s 1:8
    Envelope(super::envelope::EnvelopeArgs),
    /// Robust inverse design: the smallest balloon (or shortest tether) meeting every
    /// requirement at every wind speed of a range.
    ///
    /// Example: aerostat design --wind-m-per-s 2:5 --min-altitude-m 3000 --max-stress-pa 90e6
    Design(super::design::DesignCommandArgs),
    /// Robust designs for every row of a CSV of requirement sets.
    ///
    /// Example: aerostat design-batch queries/robust.csv -o robust-results.csv
    DesignBatch(super::design::DesignBatchArgs),
    /// A design (D, L) in every measured profile of a site: availability, percentiles, the
    /// worst profiles, what each requirement loses; one row per profile.
    ///
    /// Example: aerostat climate --d-m 8 --l-m 3000 --profiles USM00072357-data.txt --min-altitude-m 2000 -o rows.csv
    Climate(super::climate::ClimateArgs),
    /// SQL over the design database (table `design`) and result files (needs the `polars`
    /// feature: cargo install --path . --features polars).
    ///
    /// Example: aerostat sql "SELECT * FROM design WHERE altitude_m > 3000 ORDER BY diameter_m LIMIT 5"
    Sql(super::sql::SqlArgs),
    /// Figures (SVG or PNG by the extension of --out).
    #[command(subcommand)]
    Plot(PlotCommand),
    /// The commands over HTTP on this machine: GET /api/COMMAND?flag=value answers with the
    /// command's --json document.
    ///
    /// Example: aerostat serve --port 8787   (then: curl 'http://127.0.0.1:8787/api/profile?length_m=1000')
    Serve(super::serve::ServeArgs),
    /// Print the resolved parameters as TOML (a starting point for --config).
    Config(DesignArgs),
}

//! The command line's top: the `aerostat` parser and its subcommands. Each subcommand's
//! arguments live beside its code (`ascent.rs`, `query.rs`, `plot/mod.rs`, …) and the flag
//! groups several share in `flags.rs`; this file names them, and holds `serve`'s own (the
//! server parses every other command's with [`Cli`], so its flags here keep the two apart).

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

use super::database::DEFAULT_DB;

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
    Serve(ServeArgs),
    /// Print the resolved parameters as TOML (a starting point for --config).
    Config(DesignArgs),
}

/// Longest `--time-limit-s` and `--read-timeout-s` [s] (a day).
const MAX_SECONDS: f64 = 86_400.0;

/// `aerostat serve`.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// TCP port (0: any free one; the URL printed says which).
    #[arg(
        long,
        value_name = "PORT",
        allow_hyphen_values = true,
        default_value_t = 8787
    )]
    pub port: u16,
    /// Interface to listen on. Only this machine can reach the default; anything else exposes
    /// the server to the network and is warned about.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// The design database the queries answer from.
    #[arg(long, value_name = "PATH", default_value = DEFAULT_DB)]
    pub db: PathBuf,
    /// Open the page in the default browser once listening.
    #[arg(long)]
    pub open: bool,
    /// Requests computed at once (1–256).
    #[arg(long, value_name = "N", allow_hyphen_values = true, default_value_t = 4,
          value_parser = clap::value_parser!(u16).range(1..=256))]
    pub workers: u16,
    /// Connections open at once, computing or still being read (1–4096); beyond, 503.
    #[arg(long, value_name = "N", allow_hyphen_values = true, default_value_t = 64,
          value_parser = clap::value_parser!(u16).range(1..=4096))]
    pub max_connections: u16,
    /// Largest request body [bytes] (a batch's target list, a wind profile; 1 B – 1 GiB).
    #[arg(long, value_name = "BYTES", allow_hyphen_values = true, default_value_t = 8 << 20,
          value_parser = clap::value_parser!(u64).range(1..=(1 << 30)))]
    pub max_body_bytes: u64,
    /// Longest a request may compute [s] (0 < S ≤ 86400): its work is then stopped and the
    /// answer is 503.
    #[arg(long, value_name = "S", default_value_t = 120.0, value_parser = seconds,
          allow_hyphen_values = true)]
    pub time_limit_s: f64,
    /// Longest a client may take to send its request, head and body [s] (0 < S ≤ 86400):
    /// then 408.
    #[arg(long, value_name = "S", default_value_t = 10.0, value_parser = seconds,
          allow_hyphen_values = true)]
    pub read_timeout_s: f64,
    /// A folder where robust designs (`/api/design`) may keep the seed database of each wind
    /// range they are asked for (~12 MB each). Without it the server writes none and
    /// `/api/design` says how to allow it.
    #[arg(long, value_name = "DIR")]
    pub seed_cache: Option<PathBuf>,
    /// Seed databases kept in `--seed-cache` at most (1–1000; the oldest removed beyond).
    #[arg(long, value_name = "N", allow_hyphen_values = true, default_value_t = 8,
          value_parser = clap::value_parser!(u16).range(1..=1000))]
    pub seed_cache_entries: u16,
}

/// A number of seconds within (0, 86400].
fn seconds(text: &str) -> std::result::Result<f64, String> {
    let s: f64 = text
        .parse()
        .map_err(|_| format!("{text:?} is not a number of seconds"))?;
    if s.is_finite() && s > 0.0 && s <= MAX_SECONDS {
        Ok(s)
    } else {
        Err(format!(
            "{text} is invalid: must be within (0, {MAX_SECONDS}] s"
        ))
    }
}

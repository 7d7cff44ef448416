//! `aerostat build`: the design database (see [`super::database`]).

use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

use aerostat::config::WindSpec;
use aerostat::request::{self, GridSpec, Names};

use super::database;
use super::flags::{DesignArgs, GridArgs};

/// `aerostat build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The design (everything but the diameter, which the grid sweeps).
    #[command(flatten)]
    pub design: DesignArgs,
    /// The grid.
    #[command(flatten)]
    pub grid: GridArgs,
    /// Output Parquet file (a shard defaults to data/design.shard-I-of-N.parquet).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Build only shard I of N (interleaved blocks of 8 diameters), e.g. 2/8.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub threads: Option<usize>,
    /// A wind axis: the reference wind speeds [m/s] to build at, A:B (--wind-samples evenly
    /// spaced) or a list 1,2,5,8 — every (D, L) row at each (column wind_speed_m_per_s).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub wind_m_per_s: Option<String>,
    /// Speeds of an A:B wind axis.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 8
    )]
    pub wind_samples: usize,
}

pub fn run(b: BuildArgs) -> Result<u8> {
    let shard = b
        .shard
        .as_deref()
        .map(aerostat::sweep::Shard::parse)
        .transpose()?;
    let out = b.out.clone().unwrap_or_else(|| match shard {
        Some(s) => std::path::PathBuf::from(format!(
            "data/design.shard-{}-of-{}.parquet",
            s.index, s.count
        )),
        None => std::path::PathBuf::from(database::DEFAULT_DB),
    });
    let winds = b
        .wind_m_per_s
        .as_deref()
        .map(|spec| WindSpec::parse("--wind-m-per-s", spec))
        .transpose()?;
    let request = request::Build::new(
        &b.design.overrides(),
        &GridSpec::from(&b.grid),
        winds.as_ref().map(|w| (w, b.wind_samples)),
        shard,
        b.threads,
        Names::Flags,
    )?;
    let summary = database::build(&request, &out)?;
    println!("{summary}");
    Ok(0)
}

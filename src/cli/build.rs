//! `aerostat build`: the design database (see [`super::database`]).

use anyhow::Result;

use super::{args, database};

pub fn run(b: args::BuildArgs) -> Result<u8> {
    let config = b.design.config()?;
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
        .map(|spec| aerostat::config::parse_wind_speeds("--wind-m-per-s", spec, b.wind_samples))
        .transpose()?;
    let summary = database::build(&config, &b.grid, winds.as_deref(), shard, b.threads, &out)?;
    println!("{summary}");
    Ok(0)
}

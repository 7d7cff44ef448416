//! Building a database: the sweep of a grid (or one shard of it, or at every speed of a wind
//! axis) run and written as one Parquet file with its metadata.

use std::path::Path;

use super::{write, DbMetadata, SCHEMA_VERSION};
use crate::config::Config;
use crate::error::Result;
use crate::sweep::{Shard, SweepGrid};

/// What [`build`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Built {
    /// The file's metadata.
    pub meta: DbMetadata,
    /// Rows written.
    pub rows: usize,
    /// Rows whose cell failed.
    pub failed: usize,
    /// Rows in the grounded state (wind-axis databases).
    pub grounded: usize,
}

/// Run the sweep of `grid` (or one `shard` of it) on the current rayon pool and write the
/// database to `path`, atomically; `progress` is called once per finished diameter.
///
/// # Errors
/// [`crate::error::Error::InvalidParameter`] for a bad grid or config, [`crate::error::Error::Io`] when the file cannot be
/// written.
pub fn build(
    config: &Config,
    grid: &SweepGrid,
    shard: Option<Shard>,
    path: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<Built> {
    build_in_winds(config, grid, None, shard, path, progress)
}

/// [`build`], or with `wind_axis_m_per_s` a database with a wind axis: every (D, L) cell at
/// each of those reference wind speeds ([`crate::sweep::run_in_winds`]), one dataset with the
/// [`crate::design::Column::WIND_AXIS`] columns and the speeds in its metadata.
///
/// Stopped when this thread's [`crate::cancel`] token is cancelled: the sweep ends after the
/// diameters in hand and nothing is written (the file is written only after the whole sweep).
///
/// # Errors
/// As [`build`], [`crate::error::Error::InvalidParameter`] for a bad speed,
/// [`crate::error::Error::Cancelled`].
pub fn build_in_winds(
    config: &Config,
    grid: &SweepGrid,
    wind_axis_m_per_s: Option<&[f64]>,
    shard: Option<Shard>,
    path: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<Built> {
    let start = std::time::Instant::now();
    let rows = match wind_axis_m_per_s {
        Some(speeds) => crate::sweep::run_in_winds(config, grid, speeds, shard, progress)?,
        None => crate::sweep::run(config, grid, shard, progress)?,
    };
    // a request stopped while its sweep ended writes nothing
    crate::cancel::check()?;
    let meta = DbMetadata {
        parameters: config.clone(),
        grid: grid.clone(),
        method: crate::tether::Method::Continuous.name().into(),
        crate_version: env!("CARGO_PKG_VERSION").into(),
        schema_version: SCHEMA_VERSION,
        shard,
        build_seconds: start.elapsed().as_secs_f64(),
        wind_axis_m_per_s: wind_axis_m_per_s.map(<[f64]>::to_vec),
    };
    write(path, &rows, &meta)?;
    Ok(Built {
        meta,
        rows: rows.len(),
        failed: rows.iter().filter(|r| !r.is_ok()).count(),
        grounded: rows.iter().filter(|r| r.status() == "grounded").count(),
    })
}

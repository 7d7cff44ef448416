//! Building and opening the design database from the command line: grid defaults, thread
//! pool, the progress bar (only on a terminal), and the build-on-demand used by the queries.

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;

use aerostat::config::Config;
use aerostat::store::{self, DesignTable};
use aerostat::sweep::{self, Shard, SweepGrid};

use super::flags::GridArgs;
use super::lock::FileLock;

/// Where `build` writes and the queries read by default.
pub const DEFAULT_DB: &str = "data/design.parquet";

/// The grid the flags describe, with the default smallest diameter resolved.
pub fn grid(config: &Config, g: &GridArgs) -> Result<SweepGrid> {
    let d_min_m = match g.d_min_m {
        Some(d) => d,
        None => sweep::smallest_flying_diameter_m(config, g.d_step_m)?,
    };
    let grid = SweepGrid {
        d_min_m,
        d_max_m: g.d_max_m,
        d_step_m: g.d_step_m,
        length_samples: g.length_samples,
    };
    grid.validate()?;
    Ok(grid)
}

/// Run the sweep and write the database; returns a one-paragraph summary.
pub fn build(
    config: &Config,
    g: &GridArgs,
    winds: Option<&[f64]>,
    shard: Option<Shard>,
    threads: Option<usize>,
    out: &Path,
) -> Result<String> {
    let grid = grid(config, g)?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let diameters = match winds {
        // a wind-axis shard computes every diameter that has one of its (wind, block) pairs
        Some(_) => grid.diameter_count(),
        None => (0..grid.diameter_count())
            .filter(|&i| shard.is_none_or(|s| s.holds(i)))
            .count(),
    };
    let bar = if std::io::stderr().is_terminal() {
        let b = ProgressBar::new(diameters as u64);
        b.set_style(
            ProgressStyle::with_template(
                "{elapsed_precise} [{bar:40}] {pos}/{len} diameters, eta {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        anyhow::ensure!(
            (1..=1024).contains(&n),
            "--threads = {n} is invalid: must be within [1, 1024]"
        );
        pool = pool.num_threads(n);
    }
    let pool = pool.build().context("cannot start the worker threads")?;
    let built =
        pool.install(|| store::build_in_winds(config, &grid, winds, shard, out, &|| bar.inc(1)))?;
    bar.finish_and_clear();
    let (seconds, failed) = (built.meta.build_seconds, built.failed);
    Ok(format!(
        "aerostat build: {} rows ({diameters} diameters {}–{} m × {} lengths{}{}), {failed} failed, {seconds:.1} s → {}",
        built.rows,
        grid.d_min_m,
        grid.d_max_m,
        grid.length_samples,
        winds.map_or(String::new(), |w| format!(
            " × {} wind speeds {}–{} m/s, {} rows grounded",
            w.len(),
            w[0],
            w[w.len() - 1],
            built.grounded
        )),
        shard.map_or(String::new(), |s| format!(", shard {}/{}", s.index, s.count)),
        out.display()
    ))
}

/// Open the database at `path` for `config`: build the default one first if it is missing and
/// `path` is the default, rebuild on request, and refuse one built with other parameters.
pub fn open(config: &Config, path: &Path, rebuild: bool) -> Result<DesignTable> {
    let is_default = path == Path::new(DEFAULT_DB);
    if rebuild || (!path.exists() && is_default) {
        // one build for all the processes that need it at once: the others wait, then read it
        let _lock = FileLock::acquire(path, "building")?;
        if !rebuild && path.exists() {
            let table = store::load_columns(path, &aerostat::design::Column::QUERY)?;
            store::check_matches(&table, config, path)?;
            return Ok(table);
        }
        let defaults = GridArgs {
            d_min_m: None,
            d_max_m: 10.0,
            d_step_m: 0.01,
            length_samples: 101,
        };
        eprintln!(
            "aerostat: building the design database {} (once; a few seconds)…",
            path.display()
        );
        let summary = build(config, &defaults, None, None, None, path)?;
        eprintln!("{summary}");
    }
    let table = store::load_columns(path, &aerostat::design::Column::QUERY)?;
    store::check_matches(&table, config, path)?;
    Ok(table)
}

/// Open the database at `path` for `config`, at reference wind speed `wind_speed_m_per_s`
/// when it has a wind axis (then the config's wind is taken at that speed, the one the
/// engine must refine in; the speed must be one of the axis's). Without a wind axis this is
/// [`open`].
pub fn open_in_wind(
    config: &Config,
    path: &Path,
    rebuild: bool,
    wind_speed_m_per_s: Option<f64>,
) -> Result<(Config, DesignTable)> {
    let axis = match store::database_files(path)
        .ok()
        .and_then(|f| f.first().cloned())
        .filter(|_| !rebuild)
    {
        Some(first) => store::read_metadata(&first)?.wind_axis_m_per_s,
        None => None,
    };
    let Some(axis) = axis else {
        return Ok((config.clone(), open(config, path, rebuild)?));
    };
    let Some(v) = wind_speed_m_per_s else {
        anyhow::bail!(
            "{} has a wind axis ({} m/s): choose one with --wind-speed-m-per-s",
            path.display(),
            store::wind_axis_list(&axis)
        );
    };
    let config = config.at_wind_speed(v)?;
    let table = store::load_at_wind(path, &aerostat::design::Column::QUERY, v)?;
    store::check_matches(&table, &config, path)?;
    Ok((config, table))
}

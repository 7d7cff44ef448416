//! Building and opening the design database from the command line: grid defaults, thread
//! pool, the progress bar (only on a terminal), and the build-on-demand used by the queries.

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;

use aerostat::config::Config;
use aerostat::request::{self, GridSpec, Names};
use aerostat::store::{self, DesignTable};

use super::flags::GridArgs;
use super::lock::FileLock;

impl From<&GridArgs> for GridSpec {
    fn from(g: &GridArgs) -> Self {
        Self {
            d_min_m: g.d_min_m,
            d_max_m: g.d_max_m,
            d_step_m: g.d_step_m,
            length_samples: g.length_samples,
        }
    }
}

/// Where `build` writes and the queries read by default.
pub const DEFAULT_DB: &str = "data/design.parquet";

/// Build `request`'s database at `out` with a progress bar on a terminal; the summary line.
pub fn build(request: &request::Build, out: &Path) -> Result<String> {
    let diameters = request.diameters();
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
    let built = request.answer(out, &|| bar.inc(1))?;
    bar.finish_and_clear();
    let (grid, winds, shard) = (&request.grid, &request.wind_axis_m_per_s, request.shard);
    let (seconds, failed) = (built.meta.build_seconds, built.failed);
    Ok(format!(
        "aerostat build: {} rows ({diameters} diameters {}–{} m × {} lengths{}{}), {failed} failed, {seconds:.1} s → {}",
        built.rows,
        grid.d_min_m,
        grid.d_max_m,
        grid.length_samples,
        winds.as_ref().map_or(String::new(), |w| format!(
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
            store::check_matches(&table.meta, config, path)?;
            return Ok(table);
        }
        eprintln!(
            "aerostat: building the design database {} (once; a few seconds)…",
            path.display()
        );
        let request = request::Build::of(config.clone(), &GridSpec::DEFAULT, None, None, None)?;
        let summary = build(&request, path)?;
        eprintln!("{summary}");
    }
    let table = store::load_columns(path, &aerostat::design::Column::QUERY)?;
    store::check_matches(&table.meta, config, path)?;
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
    let config = store::config_at_wind(path, &axis, config, wind_speed_m_per_s, Names::Flags)?;
    let v = config.wind.reference_speed_m_per_s;
    let table = store::load_at_wind(path, &aerostat::design::Column::QUERY, v)?;
    store::check_matches(&table.meta, &config, path)?;
    Ok((config, table))
}

//! `aerostat design` and `aerostat design-batch`: robust inverse design over a wind range,
//! seeded by a wind-axis database (built once per range and cached in `data/`).

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};

use aerostat::config::{Config, WindSpec};
use aerostat::request::{self, DesignBatchRow, DesignBatchStatus, GridSpec, Names};
use aerostat::robust::{self, DesignDoc, Objective, Requirements, Seeds};

use super::flags::{DesignArgs, DesignConstraintArgs, ProfileSetArgs};
use super::{database, output, report};

/// What to minimise.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ObjectiveArg {
    /// The smallest balloon, then the shortest tether.
    Diameter,
    /// The shortest tether, then the smallest balloon.
    Length,
}

/// The requirements of a robust design and what it minimises.
#[derive(Debug, Args, Clone)]
pub struct RequirementArgs {
    /// The requirements.
    #[command(flatten)]
    pub constraints: DesignConstraintArgs,
    /// What to minimise.
    #[arg(long, value_enum, default_value = "diameter")]
    pub objective: ObjectiveArg,
}

/// `aerostat design`.
#[derive(Debug, Args)]
pub struct DesignCommandArgs {
    /// The reference wind range [m/s], A:B: every requirement must hold at every speed in it.
    #[arg(
        long,
        value_name = "A:B",
        allow_hyphen_values = true,
        required_unless_present = "profiles",
        conflicts_with = "profiles"
    )]
    pub wind_m_per_s: Option<String>,
    /// A site's profiles (with --availability): the smallest design meeting every
    /// requirement in at least that share of them.
    #[command(flatten)]
    pub profiles: ProfileSetArgs,
    /// The share of the profiles (by weight) the design must fly in, within (0, 1].
    #[arg(
        long,
        value_name = "A",
        allow_hyphen_values = true,
        requires = "profiles"
    )]
    pub availability: Option<f64>,
    /// The step of the availability design's scan in diameter [m] (then bisected).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.25,
        allow_hyphen_values = true,
        requires = "profiles"
    )]
    pub d_step_m: f64,
    /// The requirements.
    #[command(flatten)]
    pub requirements: RequirementArgs,
    /// Seed database with a wind axis over exactly A:B (default: data/design-wind-A-B.parquet,
    /// or …-body-CHECKSUM.parquet for a lifting body; built once if missing).
    #[arg(long, value_name = "PATH")]
    pub db: Option<PathBuf>,
    /// Print JSON instead of the report.
    #[arg(long)]
    pub json: bool,
    /// The design parameters (all but the diameter, which is the answer).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// `aerostat design-batch`.
#[derive(Debug, Args)]
pub struct DesignBatchArgs {
    /// CSV of requirement sets: wind_min_m_per_s, wind_max_m_per_s, any of the requirement
    /// flags' names (min_altitude_m, …, allow_grounded, objective), optional id; a row with
    /// an availability (and no wind range) is an availability design over --profiles.
    pub requirements: PathBuf,
    /// Output (.csv, .parquet or .json by extension).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: PathBuf,
    /// A site's profiles, for the rows that give an availability.
    #[command(flatten)]
    pub profiles: ProfileSetArgs,
    /// The design parameters (all but the diameter).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// Speeds of a seed database's wind axis.
pub const SEED_WINDS: usize = 9;

/// The seed database of wind range [a, b] in folder `dir` (a lifting body's its own, named by
/// the table's checksum, so that the sphere's and the body's do not rebuild each other).
fn seed_path(dir: &Path, a: f64, b: f64, config: &Config) -> PathBuf {
    let body = config.body.record().map_or(String::new(), |r| {
        format!("-body-{}", r.checksum_fnv1a64.as_deref().unwrap_or("table"))
    });
    dir.join(format!("design-wind-{a}-{b}{body}.parquet"))
}

/// Where the seed databases a robust design needs are kept between runs.
#[derive(Debug, Clone, Copy)]
pub enum SeedStore<'a> {
    /// The CLI's: `data/`, one file per wind range.
    Data,
    /// A server's folder (`aerostat serve --seed-cache DIR`): at most `entries` databases, the
    /// least recently built removed beyond, one build at a time.
    Bounded {
        /// The folder.
        dir: &'a Path,
        /// Databases kept at most.
        entries: usize,
    },
    /// None may be written (a server started without `--seed-cache`).
    Refused,
}

/// One seed build at a time in this process (a server's requests for one range wait for the
/// first and then read its file; two ranges are built one after the other).
static SEED_BUILD: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The seeds for range [a, b]: the given database, or the cached default one (built when
/// missing or made with other parameters, said on stderr).
pub fn seeds(config: &Config, db: Option<&Path>, a: f64, b: f64) -> Result<Seeds> {
    seeds_in(config, db, a, b, SeedStore::Data)
}

/// [`seeds`], cached in `store`.
pub fn seeds_in(
    config: &Config,
    db: Option<&Path>,
    a: f64,
    b: f64,
    store: SeedStore<'_>,
) -> Result<Seeds> {
    let matches = |p: &Path| -> Result<Seeds> { Ok(Seeds::load(p, config, a, b)?) };
    if let Some(p) = db {
        return matches(p);
    }
    let (dir, entries) = match store {
        SeedStore::Data => (Path::new("data"), None),
        SeedStore::Bounded { dir, entries } => (dir, Some(entries)),
        SeedStore::Refused => bail!(
            "a robust design over {a}:{b} m/s needs a seed database of that wind range, and \
             this server keeps none: start it with --seed-cache DIR (a folder it may write; \
             --seed-cache-entries bounds how many it keeps)"
        ),
    };
    let path = seed_path(dir, a, b, config);
    let _one_build = SEED_BUILD.lock().unwrap_or_else(|e| e.into_inner());
    if path.exists() {
        match matches(&path) {
            Ok(s) => return Ok(s),
            Err(e) => eprintln!("aerostat: {e}; rebuilding it"),
        }
    }
    eprintln!(
        "aerostat: building the seed database {} ({SEED_WINDS} wind speeds {a}–{b} m/s; once)…",
        path.display()
    );
    let grid = GridSpec {
        d_min_m: None,
        d_max_m: 15.0,
        d_step_m: 0.05,
        length_samples: 41,
    };
    let winds = WindSpec::between("--wind-m-per-s", a, b)?;
    let request = request::Build::of(
        config.clone(),
        &grid,
        Some((&winds, SEED_WINDS)),
        None,
        None,
    )?;
    let summary = database::build(&request, &path)?;
    eprintln!("{summary}");
    if let Some(entries) = entries {
        evict(dir, entries, &path);
    }
    matches(&path)
}

/// Remove the oldest seed databases in `dir` beyond `entries` (never `keep`).
fn evict(dir: &Path, entries: usize, keep: &Path) {
    let Ok(read) = std::fs::read_dir(dir) else {
        return;
    };
    let mut seeds: Vec<(std::time::SystemTime, PathBuf)> = read
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("design-wind-") && n.ends_with(".parquet"))
        })
        .filter_map(|p| Some((p.metadata().ok()?.modified().ok()?, p)))
        .collect();
    seeds.sort();
    let excess = seeds.len().saturating_sub(entries);
    for (_, p) in seeds.into_iter().filter(|(_, p)| p != keep).take(excess) {
        std::fs::remove_file(&p).ok();
    }
}

impl RequirementArgs {
    /// The library's requirements over [a, b].
    pub fn resolve(&self, a: f64, b: f64) -> Requirements {
        self.constraints.resolve(
            a,
            b,
            match self.objective {
                ObjectiveArg::Diameter => Objective::Diameter,
                ObjectiveArg::Length => Objective::Length,
            },
        )
    }
}

impl TryFrom<&DesignCommandArgs> for request::Design {
    type Error = aerostat::Error;

    fn try_from(a: &DesignCommandArgs) -> aerostat::Result<Self> {
        let winds =
            WindSpec::parse_range("--wind-m-per-s", a.wind_m_per_s.as_deref().unwrap_or(""))?;
        let (lo, hi) = winds.bounds();
        let requirements = a.requirements.resolve(lo, hi);
        Self::new(&a.design.overrides(), winds, requirements, Names::Flags)
    }
}

/// The robust design of `a`.
fn compute(a: &DesignCommandArgs, store: SeedStore<'_>) -> Result<DesignDoc> {
    let request = request::Design::try_from(a)?;
    let (lo, hi) = request.range();
    let seeds = seeds_in(&request.config, a.db.as_deref(), lo, hi, store)?;
    Ok(request.answer(&seeds)?.1)
}

fn exit_code(doc: &DesignDoc) -> u8 {
    status_code(doc.status)
}

/// 0 for a feasible answer, 1 for the least-violating one (README, exit codes).
fn status_code(status: robust::search::Feasibility) -> u8 {
    match status {
        robust::search::Feasibility::Feasible => 0,
        robust::search::Feasibility::Infeasible => 1,
    }
}

/// The `--json` document and the exit code.
pub fn json(a: &DesignCommandArgs, store: SeedStore<'_>) -> Result<(Vec<u8>, u8)> {
    if a.profiles.profiles.is_some() {
        let doc = availability_doc(a)?;
        return Ok((serde_json::to_vec(&doc)?, status_code(doc.status)));
    }
    let doc = compute(a, store)?;
    Ok((serde_json::to_vec(&doc)?, exit_code(&doc)))
}

/// `design --profiles … --availability A`: the answer's document.
fn availability_doc(a: &DesignCommandArgs) -> Result<request::AvailabilityDoc> {
    let Some(set) = a.profiles.set()? else {
        bail!("--availability needs --profiles SOURCE");
    };
    let Some(target) = a.availability else {
        bail!("--profiles needs --availability A (the share of the profiles to fly in)");
    };
    let requirements = a.requirements.resolve(0.0, 0.0);
    let request = request::Availability::new(
        &a.design.overrides(),
        set,
        requirements,
        target,
        a.d_step_m,
        Names::Flags,
    )?;
    Ok(request.answer()?.1)
}

/// `design --profiles … --availability A`.
fn availability(a: &DesignCommandArgs) -> Result<u8> {
    let doc = availability_doc(a)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer(&mut out, &doc)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", report::AvailabilityReport(&doc))?;
    }
    Ok(status_code(doc.status))
}

pub fn run(a: DesignCommandArgs) -> Result<u8> {
    if a.profiles.profiles.is_some() {
        return availability(&a);
    }
    let doc = compute(&a, SeedStore::Data)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer(&mut out, &doc)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", report::DesignReport(&doc))?;
    }
    Ok(exit_code(&doc))
}

pub fn batch(a: DesignBatchArgs) -> Result<u8> {
    let request = request::DesignBatch::new(
        &a.design.overrides(),
        &a.requirements,
        a.profiles.set()?,
        Names::Flags,
    )?;
    let mut seeds_by_range = Vec::new();
    for (lo, hi) in request.ranges() {
        seeds_by_range.push(((lo, hi), seeds(&request.config, None, lo, hi)));
    }
    let rows = request.answer(&|lo, hi| {
        seeds_by_range
            .iter()
            .find(|(r, _)| *r == (lo, hi))
            .and_then(|(_, s)| s.as_ref().ok())
    });
    let config = &request.config;
    match a.out.extension().and_then(|e| e.to_str()) {
        Some("json") => aerostat::output::write_atomically(&a.out, |f| {
            serde_json::to_writer(f, &rows).map_err(|e| e.to_string())
        })?,
        Some("csv") => output::write_csv(&a.out, &rows, config)?,
        Some("parquet") => write_parquet(&a.out, &rows)
            .with_context(|| format!("cannot write {}", a.out.display()))?,
        _ => bail!(
            "-o {}: the extension must be .csv, .parquet or .json",
            a.out.display()
        ),
    }
    let count = |f: fn(&DesignBatchStatus) -> bool| rows.iter().filter(|r| f(&r.status)).count();
    let (bad, infeasible) = (
        count(|s| matches!(s, DesignBatchStatus::Error(_))),
        count(|s| *s == DesignBatchStatus::Infeasible),
    );
    eprintln!(
        "aerostat design-batch: {} rows, {} feasible, {infeasible} infeasible, {bad} errors → {}",
        rows.len(),
        rows.len() - bad - infeasible,
        a.out.display()
    );
    Ok(if bad > 0 {
        2
    } else if infeasible > 0 {
        1
    } else {
        0
    })
}

/// The batch rows as Parquet (text and nullable Float64 columns, named as in the CSV).
fn write_parquet(path: &Path, rows: &[DesignBatchRow]) -> Result<()> {
    use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
    use std::sync::Arc;
    let text = |f: fn(&DesignBatchRow) -> &str| -> ArrayRef {
        Arc::new(rows.iter().map(|r| Some(f(r))).collect::<StringArray>())
    };
    let number = |f: fn(&DesignBatchRow) -> Option<f64>| -> ArrayRef {
        Arc::new(rows.iter().map(f).collect::<Float64Array>())
    };
    let batch = RecordBatch::try_from_iter([
        ("id", text(|r| &r.id)),
        ("wind_min_m_per_s", number(|r| r.wind_min_m_per_s)),
        ("wind_max_m_per_s", number(|r| r.wind_max_m_per_s)),
        (
            "status",
            Arc::new(
                rows.iter()
                    .map(|r| Some(r.status.text()))
                    .collect::<StringArray>(),
            ) as ArrayRef,
        ),
        ("diameter_m", number(|r| r.diameter_m)),
        ("tether_length_m", number(|r| r.tether_length_m)),
        ("binding", text(|r| &r.binding)),
        ("worst_margin", number(|r| r.worst_margin)),
        ("availability", number(|r| r.availability)),
    ])?;
    aerostat::output::write_atomically(path, |file| {
        let mut w = parquet::arrow::ArrowWriter::try_new(file, batch.schema(), None)
            .map_err(|e| e.to_string())?;
        w.write(&batch).map_err(|e| e.to_string())?;
        w.close().map(|_| ()).map_err(|e| e.to_string())
    })?;
    Ok(())
}

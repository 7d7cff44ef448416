//! `aerostat._native`: the aerostat library bound for Python with PyO3. The Python package
//! `aerostat` (python/aerostat/__init__.py) wraps these functions with keyword signatures,
//! docstrings and result objects; nothing here is a second implementation of the model — each
//! function resolves the design as the CLI does (`aerostat::config::Overrides`), calls the same
//! library function and hands back the same document the CLI's `--json` prints, split into plain
//! values and column tables ([`document::Document`]).
//!
//! Long calls (`build`, `Database.batch`) run on a worker thread while the calling thread waits
//! without the GIL and checks for signals every 50 ms: Ctrl-C stops them within a chunk of work
//! and nothing is written. Every call releases the GIL while it computes. A panic becomes
//! `aerostat.AerostatError`, never a crash of the interpreter.

#[macro_use]
mod columns;
mod convert;
mod document;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use aerostat::config::{Config, WindSpec};
use aerostat::design::Column;
use aerostat::measured::profiles::{Filters, ProfileSet};
use aerostat::query::batch::{self as qbatch, Targets};
use aerostat::query::{Engine, Limits, Metric, Target};
use aerostat::request::{self, Names};
use aerostat::robust::{Objective, Place, Requirements, Seeds};
use aerostat::store::{self, DbMetadata, DesignTable};
use aerostat::Method;

use convert::{document, json_to_py, overrides};
use document::Document;

pyo3::create_exception!(
    _native,
    AerostatError,
    PyException,
    "A failure of aerostat that is not bad input: a solver that did not converge, a corrupt or mismatched database, a file that cannot be read or written."
);
pyo3::create_exception!(
    _native,
    SolverError,
    AerostatError,
    "A numerical method did not converge."
);
pyo3::create_exception!(
    _native,
    DatabaseError,
    AerostatError,
    "A design database that is missing, corrupt, or does not match the question."
);
pyo3::create_exception!(
    _native,
    InfeasibleError,
    AerostatError,
    "A valid question that no design answers within the constraints."
);

/// The Python exception of a library error, with the message the CLI prints after `error: `.
fn py_err(e: aerostat::Error) -> PyErr {
    use aerostat::Error as E;
    let text = e.to_string().trim_end().to_owned();
    match e {
        E::InvalidParameter { .. }
        | E::AltitudeOutOfRange { .. }
        | E::BalloonTooSmall { .. }
        | E::TetherTooHeavy { .. }
        | E::LengthBeyondMax { .. }
        | E::Config(..)
        | E::InvalidQuestion(_) => PyValueError::new_err(text),
        E::NoConvergence { .. } => SolverError::new_err(text),
        E::NoFeasibleDesign { .. } => InfeasibleError::new_err(text),
        E::Database(..) | E::DatabaseMismatch(_) => DatabaseError::new_err(text),
        E::Cancelled(_) => pyo3::exceptions::PyKeyboardInterrupt::new_err(text),
        _ => AerostatError::new_err(text),
    }
}

/// Run `f` (without the GIL), turning a panic into `AerostatError`; Ctrl-C stops it at the
/// library's next cancellation check ([`interruptible`]).
fn guarded<T: Send>(py: Python<'_>, f: impl FnOnce() -> aerostat::Result<T> + Send) -> PyResult<T> {
    interruptible(py, None, 0, |_| f())
}

fn panic_err(panic: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = panic
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| panic.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    AerostatError::new_err(format!(
        "internal error (a bug in aerostat, please report it): {what}"
    ))
}

/// Run `work` on a worker thread while this thread waits without the GIL, checks for signals
/// and reports progress every 50 ms. On a signal (KeyboardInterrupt) the worker's
/// [`aerostat::cancel`] token is cancelled, the worker stops at its next check and the
/// signal's exception is raised.
fn interruptible<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    total: usize,
    work: impl FnOnce(&AtomicUsize) -> aerostat::Result<T> + Send,
) -> PyResult<T> {
    let token = aerostat::cancel::Token::new();
    let done = AtomicUsize::new(0);
    // the worker's answer and its "finished", which the waiting thread sleeps on
    let answer = Mutex::new(None);
    let finished = (Mutex::new(false), Condvar::new());
    let quick = AtomicBool::new(false);
    // the work runs as a task of rayon's pool, whose threads live on: a thread of its own per
    // call cost ~100 µs on a 300 µs profile (BENCHMARKS.md, "Python API")
    let stop: Option<PyErr> = rayon::in_place_scope(|s| {
        s.spawn(|_| {
            let r = catch_unwind(AssertUnwindSafe(|| {
                aerostat::cancel::scope(&token, || work(&done))
            }));
            *answer.lock().unwrap_or_else(|p| p.into_inner()) = Some(r);
            *finished.0.lock().unwrap_or_else(|p| p.into_inner()) = true;
            quick.store(true, Ordering::Release);
            finished.1.notify_all();
        });
        let mut reported = usize::MAX;
        // most calls take well under a millisecond: look for the answer for 300 µs before
        // sleeping (waking a sleeping thread costs tens of microseconds here)
        py.detach(|| {
            let start = std::time::Instant::now();
            while !quick.load(Ordering::Acquire) && start.elapsed() < Duration::from_micros(300) {
                std::thread::yield_now();
            }
        });
        let stop = loop {
            let over = py.detach(|| {
                let guard = finished.0.lock().unwrap_or_else(|p| p.into_inner());
                let (guard, _) = finished
                    .1
                    .wait_timeout_while(guard, Duration::from_millis(50), |f| !*f)
                    .unwrap_or_else(|p| p.into_inner());
                *guard
            });
            if let Some(cb) = progress {
                let n = done.load(Ordering::Relaxed);
                if n != reported {
                    reported = n;
                    if let Err(e) = cb.call1((n, total)) {
                        break Some(e);
                    }
                }
            }
            if over {
                break None;
            }
            if let Err(e) = py.check_signals() {
                break Some(e);
            }
        };
        if stop.is_some() {
            // the task stops at its next check; the scope waits for it (without the GIL)
            token.cancel();
            py.detach(|| {
                let guard = finished.0.lock().unwrap_or_else(|p| p.into_inner());
                drop(finished.1.wait_while(guard, |f| !*f));
            });
        }
        stop
    });
    if let Some(e) = stop {
        return Err(e);
    }
    match answer.into_inner().unwrap_or_else(|p| p.into_inner()) {
        Some(Ok(r)) => r.map_err(py_err),
        Some(Err(panic)) => Err(panic_err(panic)),
        None => Err(AerostatError::new_err(
            "internal error: the work ended without an answer",
        )),
    }
}

fn method(name: &str) -> PyResult<Method> {
    match name {
        "continuous" => Ok(Method::Continuous),
        "segments" => Ok(Method::Segments),
        _ => Err(PyValueError::new_err(format!(
            "method = {name:?} is invalid: must be \"continuous\" or \"segments\""
        ))),
    }
}

fn metric(name: &str) -> PyResult<Metric> {
    match name {
        "euclidean" => Ok(Metric::Euclidean),
        "relative" => Ok(Metric::Relative),
        _ => Err(PyValueError::new_err(format!(
            "metric = {name:?} is invalid: must be \"euclidean\" or \"relative\""
        ))),
    }
}

/// The ascent (`aerostat ascent --json`): `(values, tables)` with `summary` and `path`.
#[pyfunction]
fn ascent_doc<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDict>,
    method_name: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let request = request::Ascent {
        design: overrides(design)?,
        method: method(method_name)?,
    };
    let doc = guarded(py, || Ok(Document::of(&request.answer()?.answer)))?;
    document(py, &doc)
}

/// The equilibrium at one length (`aerostat profile --json`): `summary` and `nodes`.
#[pyfunction]
fn profile_doc<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDict>,
    length_m: f64,
    method_name: &str,
    nearest_step: bool,
    node_spacing_m: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let request = request::Profile::new(
        overrides(design)?,
        length_m,
        method(method_name)?,
        nearest_step,
        node_spacing_m,
        Names::Keywords,
    )
    .map_err(py_err)?;
    let doc = guarded(py, || Ok(Document::of(&request.answer()?.answer)))?;
    document(py, &doc)
}

/// The three tether models at one length (`aerostat verify --json`).
#[pyfunction]
fn verify_doc<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDict>,
    length_m: f64,
    elements: usize,
    vertical_start: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let request = request::Verify {
        design: overrides(design)?,
        length_m,
        elements,
        vertical_start,
    };
    let doc = guarded(py, || {
        Ok(Document::of(&request.answer()?.answer.verification))
    })?;
    document(py, &doc)
}

/// One design across wind speeds (`aerostat envelope --json`): `design`, `rows`, `worst`.
#[pyfunction]
fn envelope_doc<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDict>,
    tether_length_m: f64,
    winds: &str,
    samples: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let design = overrides(design)?;
    let winds = WindSpec::parse("wind_m_per_s", winds).map_err(py_err)?;
    let request = request::Envelope::new(
        design,
        None,
        tether_length_m,
        winds,
        samples,
        Names::Keywords,
    )
    .map_err(py_err)?;
    let doc = guarded(py, || Ok(Document::of(&request.answer()?.doc)))?;
    document(py, &doc)
}

/// Build a design database (`aerostat build`); its summary.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn build<'py>(
    py: Python<'py>,
    path: PathBuf,
    design: &Bound<'py, PyDict>,
    d_min_m: Option<f64>,
    d_max_m: f64,
    d_step_m: f64,
    length_samples: usize,
    winds: Option<&str>,
    wind_samples: usize,
    threads: Option<usize>,
    progress: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let o = overrides(design)?;
    o.check_swept("build", Names::Keywords).map_err(py_err)?;
    let grid = request::GridSpec {
        d_min_m,
        d_max_m,
        d_step_m,
        length_samples,
    };
    let request = guarded(py, || {
        let winds = winds
            .map(|w| WindSpec::parse("wind_m_per_s", w))
            .transpose()?;
        request::Build::new(
            &o,
            &grid,
            winds.as_ref().map(|w| (w, wind_samples)),
            None,
            threads,
            Names::Keywords,
        )
    })?;
    let total = request.grid.diameter_count();
    let built = interruptible(py, progress, total, |done| {
        let tick = || {
            done.fetch_add(1, Ordering::Relaxed);
        };
        request.answer(&path, &tick)
    })?;
    let (grid, speeds) = (&request.grid, &request.wind_axis_m_per_s);
    #[derive(serde::Serialize)]
    struct Summary<'a> {
        path: String,
        rows: usize,
        failed: usize,
        grounded: usize,
        diameters: usize,
        length_samples: usize,
        d_min_m: f64,
        d_max_m: f64,
        d_step_m: f64,
        wind_axis_m_per_s: Option<&'a [f64]>,
        build_seconds: f64,
    }
    let summary = Summary {
        path: path.display().to_string(),
        rows: built.rows,
        failed: built.failed,
        grounded: built.grounded,
        diameters: total,
        length_samples: grid.length_samples,
        d_min_m: grid.d_min_m,
        d_max_m: grid.d_max_m,
        d_step_m: grid.d_step_m,
        wind_axis_m_per_s: speeds.as_deref(),
        build_seconds: built.meta.build_seconds,
    };
    json_to_py(py, &serde_json::to_value(&summary).unwrap_or_default())
}

/// The design keywords (the CLI's design flags without their dashes).
#[pyfunction]
fn design_keywords() -> Vec<&'static str> {
    convert::design_keywords()
}

/// The resolved parameters of a design (`aerostat config`, as a dict).
#[pyfunction]
fn parameters<'py>(py: Python<'py>, design: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyAny>> {
    let o = overrides(design)?;
    let config = guarded(py, || o.resolve())?;
    json_to_py(py, &serde_json::to_value(&config).unwrap_or_default())
}

/// The target columns of a batch and the per-row limits, the names a target list may use.
#[pyfunction]
fn batch_columns() -> Vec<&'static str> {
    ["id"]
        .into_iter()
        .chain(qbatch::TARGET_COLUMNS)
        .chain(qbatch::CONSTRAINT_COLUMNS)
        .collect()
}

/// A CSV file's header and rows of cells, read as `aerostat batch` reads a target list
/// (cells trimmed, ragged rows kept); every column is kept.
#[pyfunction]
fn read_csv_cells(py: Python<'_>, path: PathBuf) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    guarded(py, || {
        let cannot = |e: csv::Error| {
            aerostat::Error::io_from(format!("cannot read {}: {e}", path.display()), e)
        };
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .trim(csv::Trim::All)
            .from_path(&path)
            .map_err(cannot)?;
        let header = reader
            .headers()
            .map_err(cannot)?
            .iter()
            .map(str::to_owned)
            .collect();
        let mut rows = Vec::new();
        for record in reader.records() {
            rows.push(record.map_err(cannot)?.iter().map(str::to_owned).collect());
        }
        Ok((header, rows))
    })
}

/// An open design database.
#[pyclass(module = "aerostat._native", frozen)]
struct Database {
    path: PathBuf,
    meta: DbMetadata,
    /// A single-wind database's table; for a wind axis, the last wind asked for.
    table: Mutex<Option<(Option<f64>, std::sync::Arc<DesignTable>)>>,
}

impl Database {
    /// The configuration and table to answer in at `wind` (required for a wind axis).
    fn at_wind(
        &self,
        wind: Option<f64>,
    ) -> aerostat::Result<(Config, std::sync::Arc<DesignTable>)> {
        let axis = self.meta.wind_axis_m_per_s.as_deref();
        let config = match (axis, wind) {
            (Some(a), w) => {
                store::config_at_wind(&self.path, a, &self.meta.parameters, w, Names::Keywords)?
            }
            (None, Some(v)) if v != self.meta.parameters.wind.reference_speed_m_per_s => {
                return Err(aerostat::Error::InvalidQuestion(format!(
                    "wind_speed_m_per_s = {} : {} was built at {} m/s only (no wind axis)",
                    aerostat::error::number(v),
                    self.path.display(),
                    aerostat::error::number(self.meta.parameters.wind.reference_speed_m_per_s)
                )))
            }
            (None, _) => self.meta.parameters.clone(),
        };
        let key = axis.and(wind);
        let mut cached = self.table.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((k, t)) = cached.as_ref() {
            if *k == key {
                return Ok((config, t.clone()));
            }
        }
        let table = match key {
            Some(v) => store::load_at_wind(&self.path, &Column::QUERY, v)?,
            None => store::load_columns(&self.path, &Column::QUERY)?,
        };
        store::check_matches(&table.meta, &config, &self.path)?;
        let table = std::sync::Arc::new(table);
        *cached = Some((key, table.clone()));
        Ok((config, table))
    }
}

fn limits_of(limits: [Option<f64>; 4]) -> Limits {
    Limits {
        max_stress_pa: limits[0],
        min_safety_factor: limits[1],
        max_diameter_m: limits[2],
        max_length_m: limits[3],
    }
}

/// Rows of a batch answered at a time between checks for an interrupt.
const BATCH_CHUNK: usize = 512;

#[pymethods]
impl Database {
    #[new]
    fn open(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let p = path.clone();
        let meta = guarded(py, move || {
            let files = store::database_files(&p)?;
            let first = files.first().ok_or_else(|| {
                aerostat::Error::database(format!("{}: no database files in it", p.display()))
            })?;
            store::read_metadata(first)
        })?;
        Ok(Self {
            path,
            meta,
            table: Mutex::new(None),
        })
    }

    /// The database's metadata: parameters, grid, wind axis, build time.
    fn metadata<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &serde_json::to_value(&self.meta).unwrap_or_default())
    }

    /// One inverse-design question (`aerostat query --json`).
    #[allow(clippy::too_many_arguments)]
    fn query_doc<'py>(
        &self,
        py: Python<'py>,
        target: [Option<f64>; 4],
        limits: [Option<f64>; 4],
        metric_name: &str,
        wind_speed_m_per_s: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let target = Target {
            drift_m: target[0],
            altitude_m: target[1],
            diameter_m: target[2],
            tether_length_m: target[3],
        };
        let metric = metric(metric_name)?;
        let doc = guarded(py, || {
            let config = self.meta.parameters.clone();
            let request =
                request::Query::of(config, target, limits_of(limits), metric, Names::Keywords)?;
            let (config, table) = self.at_wind(wind_speed_m_per_s)?;
            Ok(Document::of(&request.answer(&config, &table)?))
        })?;
        document(py, &doc)
    }

    /// A batch of questions (`aerostat batch --json`): one row per target row, in order.
    #[allow(clippy::too_many_arguments)]
    fn batch_doc<'py>(
        &self,
        py: Python<'py>,
        header: Vec<String>,
        rows: Vec<Vec<String>>,
        limits: [Option<f64>; 4],
        metric_name: &str,
        wind_speed_m_per_s: Option<f64>,
        progress: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let metric = metric(metric_name)?;
        let (request, config, table) = guarded(py, || {
            let config = self.meta.parameters.clone();
            let request = request::Batch::of(config, limits_of(limits), metric)?;
            let (config, table) = self.at_wind(wind_speed_m_per_s)?;
            Ok((request, config, table))
        })?;
        let targets = Targets::from_records(header, rows);
        let n = targets.len();
        let answered = interruptible(py, progress, n, |done| {
            let engine = Engine::new(&table, &config)?;
            let mut out = Vec::with_capacity(n);
            let mut start = 0;
            while start < n {
                if aerostat::cancel::requested() {
                    return Err(aerostat::Error::Cancelled(
                        "the batch was interrupted".into(),
                    ));
                }
                let chunk = targets.slice(start, start + BATCH_CHUNK);
                out.extend(request.answer(&engine, &chunk));
                start += BATCH_CHUNK;
                done.store(out.len(), Ordering::Relaxed);
            }
            Ok(out)
        })?;
        #[derive(serde::Serialize)]
        struct Doc {
            rows: Vec<qbatch::BatchRow>,
        }
        document(py, &Document::of(&Doc { rows: answered }))
    }

    /// A robust design over a wind range (`aerostat design --json`), seeded by this
    /// wind-axis database.
    #[allow(clippy::too_many_arguments)]
    fn design_doc<'py>(
        &self,
        py: Python<'py>,
        wind_min_m_per_s: f64,
        wind_max_m_per_s: f64,
        limits: [Option<f64>; 12],
        allow_grounded: bool,
        objective: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let objective = objective_of(objective)?;
        let req = Requirements {
            wind_min_m_per_s,
            wind_max_m_per_s,
            ..requirements_of(limits, allow_grounded, objective)
        };
        let doc = guarded(py, || {
            req.validate()?;
            let winds = WindSpec::between("wind_m_per_s", wind_min_m_per_s, wind_max_m_per_s)?;
            let request = request::Design::of(self.meta.parameters.clone(), winds, req)?;
            let seeds = Seeds::load(
                &self.path,
                &request.config,
                wind_min_m_per_s,
                wind_max_m_per_s,
            )?;
            Ok(Document::of(&request.answer(&seeds)?.1))
        })?;
        document(py, &doc)
    }
}

/// The `objective` keyword: "diameter" or "length".
fn objective_of(name: &str) -> PyResult<Objective> {
    match name {
        "diameter" => Ok(Objective::Diameter),
        "length" => Ok(Objective::Length),
        other => Err(PyValueError::new_err(format!(
            "objective = {other:?} is invalid: must be \"diameter\" or \"length\""
        ))),
    }
}

/// The requirements from the Python keywords: the 12 limits in the order of
/// `Database.design`'s (no wind range: a robust design sets one, a climate needs none).
fn requirements_of(
    limits: [Option<f64>; 12],
    allow_grounded: bool,
    objective: Objective,
) -> Requirements {
    Requirements {
        wind_min_m_per_s: 0.0,
        wind_max_m_per_s: 0.0,
        min_altitude_m: limits[0],
        max_altitude_m: limits[1],
        min_drift_m: limits[2],
        max_drift_m: limits[3],
        limits: Limits {
            max_stress_pa: limits[4],
            min_safety_factor: limits[5],
            max_diameter_m: limits[6],
            max_length_m: limits[7],
        },
        place: Place {
            min_east_m: limits[8],
            max_east_m: limits[9],
            min_north_m: limits[10],
            max_north_m: limits[11],
        },
        allow_grounded,
        objective,
    }
}

/// A set of profiles and its filters (`from`, `to`, `hours`, `months` as the CLI's text),
/// then the station list's path.
fn profile_set(path: PathBuf, filters: [Option<String>; 5]) -> aerostat::Result<ProfileSet> {
    let f = Filters::parse(
        filters[0].as_deref(),
        filters[1].as_deref(),
        filters[2].as_deref(),
        filters[3].as_deref(),
        ["from_date", "to_date", "hours", "months"],
    )?;
    ProfileSet::open(&path, f)?.with_stations(filters[4].as_deref().map(std::path::Path::new))
}

/// A design's climate over a set of profiles (`aerostat climate --json`): `design`,
/// `summary`, table `rows`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn climate_doc<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDict>,
    diameter_m: f64,
    tether_length_m: f64,
    profiles: PathBuf,
    filters: [Option<String>; 5],
    limits: [Option<f64>; 12],
    allow_grounded: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let o = overrides(design)?;
    let doc = interruptible(py, None, 0, |_| {
        let request = request::Climate::new(
            &o,
            diameter_m,
            tether_length_m,
            profile_set(profiles, filters)?,
            requirements_of(limits, allow_grounded, Objective::Diameter),
            None,
            Names::Keywords,
        )?;
        Ok(Document::of(&request.document()?))
    })?;
    document(py, &doc)
}

/// The smallest design flying in a share of a set's profiles (`aerostat design --profiles
/// … --availability A --json`).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn availability_doc<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyDict>,
    profiles: PathBuf,
    filters: [Option<String>; 5],
    availability: f64,
    limits: [Option<f64>; 12],
    allow_grounded: bool,
    objective: &str,
    d_step_m: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let objective = objective_of(objective)?;
    let o = overrides(design)?;
    let doc = interruptible(py, None, 0, |_| {
        let request = request::Availability::new(
            &o,
            profile_set(profiles, filters)?,
            requirements_of(limits, allow_grounded, objective),
            availability,
            d_step_m,
            Names::Keywords,
        )?;
        Ok(Document::of(&request.answer()?.1))
    })?;
    document(py, &doc)
}

/// The compiled part of the `aerostat` package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AerostatError", py.get_type::<AerostatError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add("DatabaseError", py.get_type::<DatabaseError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(ascent_doc, m)?)?;
    m.add_function(wrap_pyfunction!(profile_doc, m)?)?;
    m.add_function(wrap_pyfunction!(verify_doc, m)?)?;
    m.add_function(wrap_pyfunction!(envelope_doc, m)?)?;
    m.add_function(wrap_pyfunction!(climate_doc, m)?)?;
    m.add_function(wrap_pyfunction!(availability_doc, m)?)?;
    m.add_function(wrap_pyfunction!(build, m)?)?;
    m.add_function(wrap_pyfunction!(batch_columns, m)?)?;
    m.add_function(wrap_pyfunction!(design_keywords, m)?)?;
    m.add_function(wrap_pyfunction!(parameters, m)?)?;
    m.add_function(wrap_pyfunction!(read_csv_cells, m)?)?;
    m.add_class::<Database>()?;
    Ok(())
}

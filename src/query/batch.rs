//! A batch of questions: a CSV target list read into rows (each cell parsed on its own, so one
//! bad row is reported in place and the rest still run), every row answered on rayon's pool in
//! input order, one [`BatchRow`] per input row. Writing the rows (CSV, Parquet, JSON) is the
//! caller's: [`crate::output::write_batch_parquet`] for Parquet.
//!
//! Target-list columns: `id` (optional), the targets `drift_m, altitude_m, diameter_m,
//! tether_length_m` (two per row) and the optional per-row limits `max_stress_pa,
//! min_safety_factor, max_diameter_m, max_length_m` (a row's limit overrides the batch's).

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};

use super::{Answer, Constraints, Engine, Metric, Query, Target};

/// The target columns of a target list, in [`Target`] order.
pub const TARGET_COLUMNS: [&str; 4] = ["drift_m", "altitude_m", "diameter_m", "tether_length_m"];

/// The per-row limit columns of a target list, in [`Constraints`] order.
pub const CONSTRAINT_COLUMNS: [&str; 4] = [
    "max_stress_pa",
    "min_safety_factor",
    "max_diameter_m",
    "max_length_m",
];

/// One output row of a batch (the CSV, Parquet and JSON columns, in order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchRow {
    /// The row's `id` cell (empty without one).
    pub id: String,
    /// Target drift X\* [m].
    pub target_drift_m: Option<f64>,
    /// Target altitude H\* [m].
    pub target_altitude_m: Option<f64>,
    /// Given diameter D [m].
    pub target_diameter_m: Option<f64>,
    /// Given released length L [m].
    pub target_tether_length_m: Option<f64>,
    /// `exact`, `nearest`, `infeasible` (a valid question no design answers) or `error`.
    pub status: String,
    /// Answer: diameter [m].
    pub diameter_m: Option<f64>,
    /// Answer: released length [m].
    pub tether_length_m: Option<f64>,
    /// Answer: drift [m].
    pub drift_m: Option<f64>,
    /// Answer: altitude [m].
    pub altitude_m: Option<f64>,
    /// Distance of the answer from the targets [m].
    pub distance_m: Option<f64>,
    /// Tension at the balloon [N].
    pub tension_top_n: Option<f64>,
    /// Largest tether stress [Pa].
    pub stress_max_pa: Option<f64>,
    /// Safety factor [-].
    pub safety_factor: Option<f64>,
    /// Model evaluations of the refinement.
    pub refine_iterations: Option<u64>,
    /// Number of designs found.
    pub n_solutions: usize,
    /// The row's error (empty when answered).
    pub error: String,
}

impl BatchRow {
    /// The row of `result` for the targets `t`.
    fn new(id: String, t: [Option<f64>; 4], result: std::result::Result<Answer, RowError>) -> Self {
        let mut row = BatchRow {
            id,
            target_drift_m: t[0],
            target_altitude_m: t[1],
            target_diameter_m: t[2],
            target_tether_length_m: t[3],
            status: "error".into(),
            diameter_m: None,
            tether_length_m: None,
            drift_m: None,
            altitude_m: None,
            distance_m: None,
            tension_top_n: None,
            stress_max_pa: None,
            safety_factor: None,
            refine_iterations: None,
            n_solutions: 0,
            error: String::new(),
        };
        match result {
            Ok(a) => {
                row.status = a.status.name().into();
                row.n_solutions = a.solutions.len();
                if let Some(s) = a.solutions.first() {
                    row.diameter_m = Some(s.diameter_m);
                    row.tether_length_m = Some(s.tether_length_m);
                    row.drift_m = Some(s.drift_m);
                    row.altitude_m = Some(s.altitude_m);
                    row.distance_m = Some(s.distance_m);
                    row.tension_top_n = Some(s.tension_top_n);
                    row.stress_max_pa = Some(s.stress_max_pa);
                    row.safety_factor = Some(s.safety_factor);
                    row.refine_iterations = Some(s.refine_iterations);
                }
            }
            Err(e) => {
                if e.infeasible {
                    row.status = "infeasible".into();
                }
                row.error = e.message;
            }
        }
        row
    }
}

/// Why a row has no answer.
struct RowError {
    message: String,
    /// A valid question that no design answers.
    infeasible: bool,
}

impl RowError {
    fn of(row: usize, e: &Error) -> Self {
        Self {
            message: format!("row {row}: {e}"),
            infeasible: matches!(e, Error::NoFeasibleDesign { .. }),
        }
    }

    fn bad(row: usize, why: &str) -> Self {
        Self {
            message: format!("row {row}: {why}"),
            infeasible: false,
        }
    }
}

/// A target list: its header and its records, each read or with the reader's complaint.
#[derive(Debug, Clone)]
pub struct Targets {
    header: Vec<String>,
    records: Vec<std::result::Result<csv::StringRecord, String>>,
}

impl Targets {
    /// Read the target list at `path` (CSV with a header; cells trimmed; ragged rows kept,
    /// and reported as the rows' own errors).
    ///
    /// # Errors
    /// [`Error::Io`] for a file that cannot be read or has no header,
    /// [`Error::InvalidParameter`] for a column the batch does not know.
    pub fn read(path: &Path) -> Result<Self> {
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| Error::Io(format!("cannot read {}: {e}", path.display())))?;
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| Error::Io(format!("{}: no header: {e}", path.display())))?
            .iter()
            .map(str::to_owned)
            .collect();
        let known: Vec<&str> = ["id"]
            .iter()
            .chain(TARGET_COLUMNS.iter())
            .chain(CONSTRAINT_COLUMNS.iter())
            .copied()
            .collect();
        if let Some(h) = header.iter().find(|h| !known.contains(&h.as_str())) {
            return Err(Error::Io(format!(
                "{}: unknown column \"{h}\" (known: {})",
                path.display(),
                known.join(", ")
            )));
        }
        let records = reader
            .records()
            .map(|r| r.map_err(|e| e.to_string()))
            .collect();
        Ok(Self { header, records })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether the list has no rows.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// Parse record `k` (0-based) into a query, with the row's id and target cells (echoed in
    /// the output, parsed or not); the message names the row's bad cells.
    fn parse(
        &self,
        k: usize,
        defaults: Constraints,
        metric: Metric,
    ) -> (
        String,
        [Option<f64>; 4],
        std::result::Result<Query, RowError>,
    ) {
        let record = match &self.records[k] {
            Ok(r) => r,
            Err(e) => {
                let why = format!("unreadable CSV ({e})");
                return (String::new(), [None; 4], Err(RowError::bad(k + 1, &why)));
            }
        };
        let header = &self.header;
        let cell = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .and_then(|c| record.get(c))
                .map(str::trim)
        };
        let id = cell("id").unwrap_or("").to_owned();
        let mut problems = Vec::new();
        if record.len() != header.len() {
            problems.push(format!(
                "has {} fields, the header {}",
                record.len(),
                header.len()
            ));
        }
        let mut number = |name: &str| -> Option<f64> {
            match cell(name) {
                None | Some("") => None,
                Some(text) => match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Some(v),
                    _ => {
                        problems.push(format!("{name} = \"{text}\" is not a finite number"));
                        None
                    }
                },
            }
        };
        let targets = TARGET_COLUMNS.map(&mut number);
        let c = CONSTRAINT_COLUMNS.map(&mut number);
        if !problems.is_empty() {
            return (id, targets, Err(RowError::bad(k + 1, &problems.join("; "))));
        }
        let q = Query {
            target: Target {
                drift_m: targets[0],
                altitude_m: targets[1],
                diameter_m: targets[2],
                tether_length_m: targets[3],
            },
            constraints: Constraints {
                max_stress_pa: c[0].or(defaults.max_stress_pa),
                min_safety_factor: c[1].or(defaults.min_safety_factor),
                max_diameter_m: c[2].or(defaults.max_diameter_m),
                max_length_m: c[3].or(defaults.max_length_m),
            },
            metric,
        };
        let checked = q.validate().map(|_| q).map_err(|e| RowError::of(k + 1, &e));
        (id, targets, checked)
    }
}

/// Answer every row of `targets` on the current rayon pool, in input order; `defaults` are the
/// limits of rows that set none, `metric` the distance of nearest answers.
pub fn run(
    engine: &Engine<'_>,
    targets: &Targets,
    defaults: Constraints,
    metric: Metric,
) -> Vec<BatchRow> {
    (0..targets.len())
        .into_par_iter()
        .map(|k| {
            let (id, cells, query) = targets.parse(k, defaults, metric);
            let answer = query.and_then(|q| engine.answer(&q).map_err(|e| RowError::of(k + 1, &e)));
            BatchRow::new(id, cells, answer)
        })
        .collect()
}

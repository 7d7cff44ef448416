//! A batch of questions: a CSV target list read into rows (each cell parsed on its own, so one
//! bad row is reported in place and the rest still run), every row answered on rayon's pool in
//! input order, one [`BatchRow`] per input row. Writing the rows (CSV, Parquet, JSON) is the
//! caller's (the CLI's `batch` writes CSV, JSON and Parquet from [`BatchColumn`]).
//!
//! Target-list columns: `id` (optional), the targets `drift_m, altitude_m, diameter_m,
//! tether_length_m` (two per row) and the optional per-row limits `max_stress_pa,
//! min_safety_factor, max_diameter_m, max_length_m` (a row's limit overrides the batch's).

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, Result};

use super::{Answer, Engine, Limits, Metric, Query, Status, Target};

/// The target columns of a target list, in [`Target`] order.
pub const TARGET_COLUMNS: [&str; 4] = ["drift_m", "altitude_m", "diameter_m", "tether_length_m"];

/// The per-row limit columns of a target list, in [`Limits`] order.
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
    pub status: RowStatus,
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
    /// A row with no targets and no answer: status `error`, no message, every number
    /// missing (the kind of each column's cell).
    pub fn empty() -> Self {
        BatchRow {
            id: String::new(),
            target_drift_m: None,
            target_altitude_m: None,
            target_diameter_m: None,
            target_tether_length_m: None,
            status: RowStatus::Error,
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
        }
    }

    /// The row of `result` for the targets `t`.
    fn new(id: String, t: [Option<f64>; 4], result: std::result::Result<Answer, RowError>) -> Self {
        let mut row = BatchRow {
            id,
            target_drift_m: t[0],
            target_altitude_m: t[1],
            target_diameter_m: t[2],
            target_tether_length_m: t[3],
            ..Self::empty()
        };
        match result {
            Ok(a) => {
                row.status = match a.status {
                    Status::Exact => RowStatus::Exact,
                    Status::Nearest => RowStatus::Nearest,
                };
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
                    row.status = RowStatus::Infeasible;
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

/// How a row of a batch was answered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RowStatus {
    /// Every target met ([`Status::Exact`]).
    Exact,
    /// Only the nearest feasible design ([`Status::Nearest`]).
    Nearest,
    /// A valid question that no design answers within the limits.
    Infeasible,
    /// The row could not be read or answered (its `error` says why).
    Error,
}

impl RowStatus {
    /// The name in the `status` column.
    pub fn name(self) -> &'static str {
        match self {
            RowStatus::Exact => "exact",
            RowStatus::Nearest => "nearest",
            RowStatus::Infeasible => "infeasible",
            RowStatus::Error => "error",
        }
    }

    /// The status named `name` in a written `status` column (anything else is an error row).
    pub fn of_name(name: &str) -> Self {
        match name {
            "exact" => RowStatus::Exact,
            "nearest" => RowStatus::Nearest,
            "infeasible" => RowStatus::Infeasible,
            _ => RowStatus::Error,
        }
    }
}

/// One output column of a batch, in [`BatchRow`] order (the CSV header, the Parquet schema).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BatchColumn {
    /// `id`.
    Id,
    /// `target_drift_m`.
    TargetDriftM,
    /// `target_altitude_m`.
    TargetAltitudeM,
    /// `target_diameter_m`.
    TargetDiameterM,
    /// `target_tether_length_m`.
    TargetTetherLengthM,
    /// `status`.
    Status,
    /// `diameter_m`.
    DiameterM,
    /// `tether_length_m`.
    TetherLengthM,
    /// `drift_m`.
    DriftM,
    /// `altitude_m`.
    AltitudeM,
    /// `distance_m`.
    DistanceM,
    /// `tension_top_n`.
    TensionTopN,
    /// `stress_max_pa`.
    StressMaxPa,
    /// `safety_factor`.
    SafetyFactor,
    /// `refine_iterations`.
    RefineIterations,
    /// `n_solutions`.
    NSolutions,
    /// `error`.
    Error,
}

/// One cell of a batch row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BatchCell<'a> {
    /// Text (never missing).
    Text(&'a str),
    /// A number, missing where the row has none.
    Number(Option<f64>),
    /// A count, missing where the row has none.
    Count(Option<u64>),
}

impl BatchColumn {
    /// Every column, in file order.
    pub const ALL: [BatchColumn; 17] = [
        BatchColumn::Id,
        BatchColumn::TargetDriftM,
        BatchColumn::TargetAltitudeM,
        BatchColumn::TargetDiameterM,
        BatchColumn::TargetTetherLengthM,
        BatchColumn::Status,
        BatchColumn::DiameterM,
        BatchColumn::TetherLengthM,
        BatchColumn::DriftM,
        BatchColumn::AltitudeM,
        BatchColumn::DistanceM,
        BatchColumn::TensionTopN,
        BatchColumn::StressMaxPa,
        BatchColumn::SafetyFactor,
        BatchColumn::RefineIterations,
        BatchColumn::NSolutions,
        BatchColumn::Error,
    ];

    /// The column's name.
    pub fn name(self) -> &'static str {
        use BatchColumn as C;
        match self {
            C::Id => "id",
            C::TargetDriftM => "target_drift_m",
            C::TargetAltitudeM => "target_altitude_m",
            C::TargetDiameterM => "target_diameter_m",
            C::TargetTetherLengthM => "target_tether_length_m",
            C::Status => "status",
            C::DiameterM => "diameter_m",
            C::TetherLengthM => "tether_length_m",
            C::DriftM => "drift_m",
            C::AltitudeM => "altitude_m",
            C::DistanceM => "distance_m",
            C::TensionTopN => "tension_top_n",
            C::StressMaxPa => "stress_max_pa",
            C::SafetyFactor => "safety_factor",
            C::RefineIterations => "refine_iterations",
            C::NSolutions => "n_solutions",
            C::Error => "error",
        }
    }

    /// Row `r`'s cell in this column.
    pub fn cell(self, r: &BatchRow) -> BatchCell<'_> {
        use BatchCell::{Count, Number, Text};
        use BatchColumn as C;
        match self {
            C::Id => Text(&r.id),
            C::TargetDriftM => Number(r.target_drift_m),
            C::TargetAltitudeM => Number(r.target_altitude_m),
            C::TargetDiameterM => Number(r.target_diameter_m),
            C::TargetTetherLengthM => Number(r.target_tether_length_m),
            C::Status => Text(r.status.name()),
            C::DiameterM => Number(r.diameter_m),
            C::TetherLengthM => Number(r.tether_length_m),
            C::DriftM => Number(r.drift_m),
            C::AltitudeM => Number(r.altitude_m),
            C::DistanceM => Number(r.distance_m),
            C::TensionTopN => Number(r.tension_top_n),
            C::StressMaxPa => Number(r.stress_max_pa),
            C::SafetyFactor => Number(r.safety_factor),
            C::RefineIterations => Count(r.refine_iterations),
            C::NSolutions => Count(Some(r.n_solutions as u64)),
            C::Error => Text(&r.error),
        }
    }
}

/// A target list, or a chunk of one: its header and its records, each read or with the
/// reader's complaint, numbered from `first_row`.
#[derive(Debug, Clone)]
pub struct Targets {
    header: Vec<String>,
    records: Vec<std::result::Result<csv::StringRecord, String>>,
    /// Rows before this chunk (0 for a whole list).
    first_row: usize,
}

/// A target list read a chunk at a time, so that a batch of any length runs in bounded memory
/// ([`TargetStream::next_chunk`]).
pub struct TargetStream {
    header: Vec<String>,
    reader: csv::Reader<std::fs::File>,
    rows_read: usize,
}

impl TargetStream {
    /// Open the target list at `path` and read its header (CSV; cells trimmed; ragged rows
    /// kept, and reported as the rows' own errors).
    ///
    /// # Errors
    /// [`Error::Io`] for a file that cannot be read, has no header or has a column the batch
    /// does not know (listing the known ones).
    pub fn open(path: &Path) -> Result<Self> {
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| Error::io_from(format!("cannot read {}: {e}", path.display()), e))?;
        let header: Vec<String> = reader
            .headers()
            .map_err(|e| Error::io_from(format!("{}: no header: {e}", path.display()), e))?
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
            return Err(Error::io(format!(
                "{}: unknown column \"{h}\" (known: {})",
                path.display(),
                known.join(", ")
            )));
        }
        Ok(Self {
            header,
            reader,
            rows_read: 0,
        })
    }

    /// The next at most `n` rows (`None` once the list is exhausted). A record the CSV reader
    /// rejects is kept as that row's error.
    pub fn next_chunk(&mut self, n: usize) -> Option<Targets> {
        let mut records = Vec::with_capacity(n.min(1 << 16));
        let mut record = csv::StringRecord::new();
        while records.len() < n {
            match self.reader.read_record(&mut record) {
                Ok(true) => records.push(Ok(record.clone())),
                Ok(false) => break,
                Err(e) => {
                    // an I/O error repeats at the same place: stop there, reported once
                    let io = matches!(e.kind(), csv::ErrorKind::Io(_));
                    records.push(Err(e.to_string()));
                    if io {
                        break;
                    }
                }
            }
        }
        if records.is_empty() {
            return None;
        }
        let chunk = Targets {
            header: self.header.clone(),
            records,
            first_row: self.rows_read,
        };
        self.rows_read += chunk.len();
        Some(chunk)
    }

    /// Rows read so far.
    pub fn rows_read(&self) -> usize {
        self.rows_read
    }
}

impl Targets {
    /// A target list from its header and its rows of cells, as a CSV file would give them
    /// (the Python API's DataFrames). Columns the batch does not know are carried and ignored;
    /// a row with another number of cells than the header is that row's error.
    pub fn from_records(header: Vec<String>, rows: Vec<Vec<String>>) -> Self {
        Self {
            header,
            records: rows
                .into_iter()
                .map(|r| Ok(csv::StringRecord::from(r)))
                .collect(),
            first_row: 0,
        }
    }

    /// The rows `start..end` of this list as a list of their own (numbered as here), for work
    /// taken a chunk at a time.
    pub fn slice(&self, start: usize, end: usize) -> Self {
        let end = end.min(self.records.len());
        let start = start.min(end);
        Self {
            header: self.header.clone(),
            records: self.records[start..end].to_vec(),
            first_row: self.first_row + start,
        }
    }

    /// Read the whole target list at `path` ([`TargetStream`] reads it a chunk at a time).
    ///
    /// # Errors
    /// As [`TargetStream::open`].
    pub fn read(path: &Path) -> Result<Self> {
        let mut stream = TargetStream::open(path)?;
        let header = stream.header.clone();
        Ok(stream.next_chunk(usize::MAX).unwrap_or(Targets {
            header,
            records: Vec::new(),
            first_row: 0,
        }))
    }

    /// The number of the first row of this chunk, counted from 1 after the header.
    pub fn first_row(&self) -> usize {
        self.first_row + 1
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// Whether the list has no rows.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// Record `k`'s (0-based) `id` and target cells as a batch echoes them in its output
    /// (a cell that is not a finite number echoed empty).
    pub fn echo(&self, k: usize) -> (String, [Option<f64>; 4]) {
        let (id, cells, _) = self.parse(k, Limits::default(), Metric::Euclidean);
        (id, cells)
    }

    /// Parse record `k` (0-based) into a query, with the row's id and target cells (echoed in
    /// the output, parsed or not); the message names the row's bad cells.
    fn parse(
        &self,
        k: usize,
        defaults: Limits,
        metric: Metric,
    ) -> (
        String,
        [Option<f64>; 4],
        std::result::Result<Query, RowError>,
    ) {
        let row = self.first_row + k + 1;
        let record = match &self.records[k] {
            Ok(r) => r,
            Err(e) => {
                let why = format!("unreadable CSV ({e})");
                return (String::new(), [None; 4], Err(RowError::bad(row, &why)));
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
            return (id, targets, Err(RowError::bad(row, &problems.join("; "))));
        }
        let q = Query {
            target: Target {
                drift_m: targets[0],
                altitude_m: targets[1],
                diameter_m: targets[2],
                tether_length_m: targets[3],
            },
            constraints: Limits {
                max_stress_pa: c[0].or(defaults.max_stress_pa),
                min_safety_factor: c[1].or(defaults.min_safety_factor),
                max_diameter_m: c[2].or(defaults.max_diameter_m),
                max_length_m: c[3].or(defaults.max_length_m),
            },
            metric,
        };
        let checked = q.validate().map(|_| q).map_err(|e| RowError::of(row, &e));
        (id, targets, checked)
    }
}

/// Answer every row of `targets` on the current rayon pool, in input order; `defaults` are the
/// limits of rows that set none, `metric` the distance of nearest answers. Under a cancelled
/// [`crate::cancel`] token the rows not yet answered fail at once; the caller checks the token
/// after the chunk and drops them.
pub fn run(
    engine: &Engine<'_>,
    targets: &Targets,
    defaults: Limits,
    metric: Metric,
) -> Vec<BatchRow> {
    let token = crate::cancel::current();
    (0..targets.len())
        .into_par_iter()
        .map(|k| {
            let (id, cells, query) = targets.parse(k, defaults, metric);
            let row = targets.first_row + k + 1;
            // a cancelled batch answers its remaining rows at once (the caller drops them)
            let answer = query.and_then(|q| {
                crate::cancel::within(token.as_ref(), || {
                    crate::cancel::check().and_then(|()| engine.answer(&q))
                })
                .map_err(|e| RowError::of(row, &e))
            });
            BatchRow::new(id, cells, answer)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_columns_are_the_serialised_header() {
        let row = BatchRow::new(String::new(), [None; 4], Err(RowError::bad(1, "x")));
        let mut w = csv::Writer::from_writer(Vec::new());
        w.serialize(&row).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        let names: Vec<&str> = BatchColumn::ALL.iter().map(|c| c.name()).collect();
        assert_eq!(text.lines().next().unwrap(), names.join(","));
        // and each column's cell is the row's field of that name
        let row = BatchRow {
            refine_iterations: Some(7),
            diameter_m: Some(8.5),
            ..row
        };
        let json = serde_json::to_value(&row).unwrap();
        for c in BatchColumn::ALL {
            let want = &json[c.name()];
            match c.cell(&row) {
                BatchCell::Text(s) => assert_eq!(want.as_str(), Some(s), "{c:?}"),
                BatchCell::Number(v) => assert_eq!(want.as_f64(), v, "{c:?}"),
                BatchCell::Count(v) => assert_eq!(want.as_u64(), v, "{c:?}"),
            }
        }
    }

    #[test]
    fn records_given_as_cells_parse_as_a_file_would_and_slices_keep_their_numbers() {
        let header = ["site", "drift_m", "altitude_m"].map(String::from).to_vec();
        let rows = vec![
            vec!["a".into(), "478".into(), "864".into()],
            vec!["b".into(), "x".into(), "864".into()],
            vec!["c".into(), "478".into()],
        ];
        let t = Targets::from_records(header, rows);
        assert_eq!(t.len(), 3);
        // an extra column is carried and ignored
        let (_, cells, q) = t.parse(0, Limits::default(), Metric::Euclidean);
        assert_eq!(cells, [Some(478.0), Some(864.0), None, None]);
        assert!(q.is_ok());
        let second = t.slice(1, 3);
        assert_eq!((second.len(), second.first_row()), (2, t.first_row() + 1));
        let (_, _, q) = second.parse(0, Limits::default(), Metric::Euclidean);
        let message = q.unwrap_err().message;
        assert!(
            message.contains("row 2") && message.contains("drift_m = \"x\""),
            "{message}"
        );
        let (_, _, q) = second.parse(1, Limits::default(), Metric::Euclidean);
        assert!(q
            .unwrap_err()
            .message
            .contains("has 2 fields, the header 3"));
    }

    #[test]
    fn a_stream_reads_chunks_numbered_on_from_the_header() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let mut text = String::from("id,drift_m,altitude_m\n");
        for k in 0..10 {
            text.push_str(&format!("r{k},{},1000\n", 100 * k));
        }
        text.push_str("bad,x,1000\n");
        std::fs::write(&path, text).unwrap();
        let mut stream = TargetStream::open(&path).unwrap();
        let mut seen = Vec::new();
        while let Some(chunk) = stream.next_chunk(4) {
            assert_eq!(chunk.first_row(), seen.len() + 1);
            for k in 0..chunk.len() {
                seen.push(chunk.echo(k));
            }
        }
        assert_eq!(stream.rows_read(), 11);
        assert_eq!(seen.len(), 11);
        assert_eq!(
            seen[7],
            ("r7".to_owned(), [Some(700.0), Some(1000.0), None, None])
        );
        // the bad row is numbered where it stands in the file, not in its chunk
        let last = stream_chunk_of(&path, 4, 2);
        let (_, _, parsed) = last.parse(2, Limits::default(), Metric::Euclidean);
        let Err(e) = parsed else {
            panic!("row 11 parsed")
        };
        assert!(
            e.message.starts_with("row 11: drift_m = \"x\""),
            "{}",
            e.message
        );
        assert_eq!(Targets::read(&path).unwrap().len(), 11);
    }

    /// Chunk `index` (0-based) of `path` read `n` rows at a time.
    fn stream_chunk_of(path: &Path, n: usize, index: usize) -> Targets {
        let mut stream = TargetStream::open(path).unwrap();
        (0..index).for_each(|_| {
            stream.next_chunk(n);
        });
        stream.next_chunk(n).unwrap()
    }
}

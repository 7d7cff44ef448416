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

use crate::error::{Error, Result};

mod row;

use row::RowError;
pub use row::{BatchCell, BatchColumn, BatchRow, RowStatus};

use super::{Engine, Limits, Metric, Query, Target};

/// The target columns of a target list, in [`Target`] order.
pub const TARGET_COLUMNS: [&str; 4] = ["drift_m", "altitude_m", "diameter_m", "tether_length_m"];

/// The per-row limit columns of a target list, in [`Limits`] order.
pub const CONSTRAINT_COLUMNS: [&str; 4] = [
    "max_stress_pa",
    "min_safety_factor",
    "max_diameter_m",
    "max_length_m",
];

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

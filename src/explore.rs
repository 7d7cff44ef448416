//! SQL over the design database and the files around it, with polars' lazy engine (feature
//! `polars`, off by default: it triples a cold build).
//!
//! A [`Session`] holds named tables: a design database ([`Session::register_database`], one
//! Parquet file or a directory of shards, scanned lazily — a filter reads only the row groups it
//! needs) and any CSV or Parquet file ([`Session::register_file`]): batch results, target lists,
//! `design-batch` results. [`Session::query`] runs one SQL statement over them and collects the
//! answer; [`write`] and [`write_ndjson`] are its outputs. Nothing here prints.
//!
//! ```no_run
//! # fn main() -> aerostat::Result<()> {
//! use std::path::Path;
//! let mut session = aerostat::explore::Session::new();
//! session.register_database("design", Path::new("data/design.parquet"))?;
//! let df = session.query(
//!     "SELECT diameter_m, tether_length_m, altitude_m FROM design \
//!      WHERE stress_max_pa < 60e6 AND altitude_m > 3000 ORDER BY diameter_m LIMIT 5",
//! )?;
//! assert!(df.height() <= 5);
//! # Ok(())
//! # }
//! ```

use polars::prelude::*;
use polars::sql::SQLContext;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::store;

/// A result of [`Session::query`]: polars' own frame (`height()`, `get_columns()`, `Display`).
pub use polars::prelude::DataFrame;

/// Named tables and the SQL context that reads them.
pub struct Session {
    context: SQLContext,
    /// (name, file it reads), in the order registered.
    tables: Vec<(String, PathBuf)>,
}

impl Default for Session {
    fn default() -> Self {
        Self::new()
    }
}

impl Session {
    /// A session with no tables.
    pub fn new() -> Self {
        Self {
            context: SQLContext::new(),
            tables: Vec::new(),
        }
    }

    /// The registered tables, (name, path), in the order they were registered.
    pub fn tables(&self) -> &[(String, PathBuf)] {
        &self.tables
    }

    /// Register the design database at `path` (a file, or a directory of shards: every
    /// `*.parquet` in it) as table `name`. Its footer is read and checked first, so a file that
    /// is not an aerostat database is refused here, not half-way through a query.
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] for a bad name; [`Error::Database`] for a missing, corrupt or
    /// foreign database.
    pub fn register_database(&mut self, name: &str, path: &Path) -> Result<()> {
        check_name(name)?;
        let files = store::database_files(path)?;
        for f in &files {
            store::read_metadata(f)?;
        }
        let frame = scan_parquet(&files, path)?;
        self.add(name, path, frame)
    }

    /// Register the CSV or Parquet file (or directory of Parquet files) at `path` as table
    /// `name`, by its extension. A CSV's column types are inferred from all its rows, so a
    /// column whose first rows are empty or whole numbers is still read right.
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] for a bad name or an extension that is neither `.csv` nor
    /// `.parquet`; [`Error::Io`] for a missing file.
    pub fn register_file(&mut self, name: &str, path: &Path) -> Result<()> {
        check_name(name)?;
        let shown = path.display();
        let kind = extension(path);
        if !path.is_dir() && !matches!(kind.as_deref(), Some("csv" | "parquet")) {
            return Err(Error::InvalidQuestion(format!(
                "table {name}: {shown}: the extension must be .csv or .parquet (or a directory of .parquet files)"
            )));
        }
        if !path.exists() {
            return Err(Error::io(format!("table {name}: {shown}: no such file")));
        }
        let frame = if path.is_dir() {
            let files = store::database_files(path)
                .map_err(|e| Error::io_from(format!("table {name}: {e}"), e))?;
            scan_parquet(&files, path)?
        } else {
            match kind.as_deref() {
                Some("csv") => LazyCsvReader::new(pl_path(path)?)
                    .with_has_header(true)
                    .with_infer_schema_length(None)
                    .with_glob(false)
                    .finish()
                    .map_err(|e| sql_error(&format!("{shown}"), e))?,
                _ => scan_parquet(&[path.to_path_buf()], path)?,
            }
        };
        self.add(name, path, frame)
    }

    fn add(&mut self, name: &str, path: &Path, frame: LazyFrame) -> Result<()> {
        if self
            .tables
            .iter()
            .any(|(n, _)| n.eq_ignore_ascii_case(name))
        {
            return Err(Error::InvalidQuestion(format!(
                "table {name} is registered twice: give each table one name"
            )));
        }
        self.context.register(name, frame);
        self.tables.push((name.to_owned(), path.to_path_buf()));
        Ok(())
    }

    /// Run one SQL statement and collect its answer.
    ///
    /// # Errors
    /// [`Error::Sql`] with polars' message (a parse error quoting where it stopped, an unknown
    /// column with the valid ones, an unknown table with the registered ones).
    pub fn query(&mut self, sql: &str) -> Result<DataFrame> {
        let names = || {
            let names: Vec<&str> = self.tables.iter().map(|(n, _)| n.as_str()).collect();
            if names.is_empty() {
                "none".to_owned()
            } else {
                names.join(", ")
            }
        };
        let frame = self.context.execute(sql).map_err(|e| {
            let mut message = one_line(&e);
            if message.contains("was not found") {
                message.push_str(&format!(
                    " (tables: {}; register a file with --table NAME=PATH)",
                    names()
                ));
            }
            let exponent = message
                .split_once("cannot parse literal: ")
                .is_some_and(|(_, literal)| literal.contains(['e', 'E']));
            if exponent {
                // polars 0.55 reads `60e6` as an integer literal
                message.push_str(
                    " (polars' SQL reads an exponent only after a decimal point: write 60.0e6 or 60000000, not 60e6)",
                );
            }
            Error::Sql(message)
        })?;
        frame.collect().map_err(|e| Error::Sql(one_line(&e)))
    }
}

/// polars' message on one line, without the query plan it appends for its own debugging
/// ("Resolved plan until failure: …").
fn one_line(e: &PolarsError) -> String {
    let text = e.to_string();
    let text = text
        .split("Resolved plan until failure")
        .next()
        .unwrap_or_default();
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The table names `sql` reads (its FROM and JOIN relations; CTE names included), so that a
/// caller can open only the tables a query needs.
///
/// # Errors
/// [`Error::Sql`] when the statement does not parse.
pub fn referenced_tables(sql: &str) -> Result<Vec<String>> {
    polars::sql::extract_table_identifiers(sql, false, true).map_err(|e| Error::Sql(e.to_string()))
}

/// Output formats of [`write`], by a path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.csv`: a header row, then one row per record.
    Csv,
    /// `.parquet`: ZSTD-compressed.
    Parquet,
    /// `.json`: one array of row objects (as `batch -o x.json`).
    Json,
    /// `.ndjson` or `.jsonl`: one row object per line.
    Ndjson,
}

impl Format {
    /// The format `path`'s extension names.
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] for any other extension, naming the valid ones.
    pub fn of(path: &Path) -> Result<Self> {
        match extension(path).as_deref() {
            Some("csv") => Ok(Self::Csv),
            Some("parquet") => Ok(Self::Parquet),
            Some("json") => Ok(Self::Json),
            Some("ndjson" | "jsonl") => Ok(Self::Ndjson),
            _ => Err(Error::InvalidQuestion(format!(
                "--out {}: the extension must be .csv, .parquet, .json, .ndjson or .jsonl",
                path.display()
            ))),
        }
    }
}

/// Write `frame` to `path` in the format of its extension, atomically (a temporary file renamed
/// into place: an interrupted write leaves nothing behind). An empty frame gives a header-only
/// CSV, an empty Parquet file with its schema, or `[]`.
///
/// # Errors
/// [`Error::InvalidQuestion`] for an unknown extension; [`Error::Io`] when writing fails.
pub fn write(frame: &mut DataFrame, path: &Path) -> Result<()> {
    let format = Format::of(path)?;
    crate::output::write_atomically(path, |file| {
        let result = match format {
            Format::Csv => CsvWriter::new(&mut *file)
                .include_header(true)
                .finish(frame)
                .map(|_| ()),
            Format::Parquet => ParquetWriter::new(&mut *file)
                .with_compression(ParquetCompression::Zstd(None))
                .finish(frame)
                .map(|_| ()),
            Format::Json => return write_json_array(frame, file).map_err(|e| e.to_string()),
            Format::Ndjson => return write_ndjson(frame, file).map_err(|e| e.to_string()),
        };
        result.map_err(|e| e.to_string())
    })
}

/// `frame` as one JSON object per line (NDJSON), keys the column names. Floats print as the
/// shortest text that reads back to the same value; a NaN or infinite value (SQL can make one:
/// `0.0 / 0`) and a SQL NULL are `null`, so the output is always valid JSON.
///
/// # Errors
/// The writer's I/O error.
pub fn write_ndjson(frame: &DataFrame, mut out: impl Write) -> std::io::Result<()> {
    for_each_row(frame, |row| {
        serde_json::to_writer(&mut out, row)?;
        out.write_all(b"\n")
    })?;
    out.flush()
}

fn write_json_array(frame: &DataFrame, mut out: impl Write) -> std::io::Result<()> {
    out.write_all(b"[")?;
    let mut first = true;
    for_each_row(frame, |row| {
        if !std::mem::take(&mut first) {
            out.write_all(b",")?;
        }
        serde_json::to_writer(&mut out, row).map_err(std::io::Error::from)
    })?;
    out.write_all(b"]\n")?;
    out.flush()
}

/// Call `each` with every row of `frame` as a JSON object.
fn for_each_row(
    frame: &DataFrame,
    mut each: impl FnMut(&serde_json::Map<String, serde_json::Value>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let columns = frame.columns();
    let names: Vec<String> = columns.iter().map(|c| c.name().to_string()).collect();
    let mut row = serde_json::Map::with_capacity(columns.len());
    for i in 0..frame.height() {
        row.clear();
        for (name, column) in names.iter().zip(columns) {
            let value = column
                .get(i)
                .map_err(|e| std::io::Error::other(e.to_string()))?;
            row.insert(name.clone(), json_value(&value));
        }
        each(&row)?;
    }
    Ok(())
}

/// One cell as JSON: numbers as numbers (non-finite ones as `null`), strings as strings, a list
/// (`array_agg`) as an array, any other type (dates, structs) as polars prints it.
fn json_value(value: &AnyValue) -> serde_json::Value {
    use serde_json::Value;
    match value {
        AnyValue::Null => Value::Null,
        AnyValue::Boolean(b) => Value::Bool(*b),
        AnyValue::String(s) => Value::from(*s),
        AnyValue::StringOwned(s) => Value::from(s.as_str()),
        AnyValue::Float64(v) => serde_json::Number::from_f64(*v).map_or(Value::Null, Value::Number),
        AnyValue::Float32(v) => {
            serde_json::Number::from_f64(f64::from(*v)).map_or(Value::Null, Value::Number)
        }
        AnyValue::Int8(v) => Value::from(*v),
        AnyValue::Int16(v) => Value::from(*v),
        AnyValue::Int32(v) => Value::from(*v),
        AnyValue::Int64(v) => Value::from(*v),
        AnyValue::UInt8(v) => Value::from(*v),
        AnyValue::UInt16(v) => Value::from(*v),
        AnyValue::UInt32(v) => Value::from(*v),
        AnyValue::UInt64(v) => Value::from(*v),
        AnyValue::List(list) => Value::Array(
            (0..list.len())
                .map(|i| list.get(i).map_or(Value::Null, |v| json_value(&v)))
                .collect(),
        ),
        other => Value::from(other.to_string()),
    }
}

/// Scan `files` (the shards of one table) lazily as one table; `shown` names it in errors.
fn scan_parquet(files: &[PathBuf], shown: &Path) -> Result<LazyFrame> {
    let paths = files
        .iter()
        .map(|f| pl_path(f))
        .collect::<Result<Vec<_>>>()?;
    let args = ScanArgsParquet {
        glob: false,
        ..Default::default()
    };
    LazyFrame::scan_parquet_files(paths.into_iter().collect(), args)
        .map_err(|e| sql_error(&shown.display().to_string(), e))
}

fn pl_path(path: &Path) -> Result<PlRefPath> {
    PlRefPath::try_from_path(path).map_err(|e| sql_error(&path.display().to_string(), e))
}

fn sql_error(what: &str, e: PolarsError) -> Error {
    Error::Sql(format!("{what}: {}", one_line(&e)))
}

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
}

/// A table name SQL can use unquoted: a letter or `_`, then letters, digits or `_`.
fn check_name(name: &str) -> Result<()> {
    let mut chars = name.chars();
    let valid = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if valid {
        Ok(())
    } else {
        Err(Error::InvalidQuestion(format!(
            "table name {name:?} is invalid: must be a letter or _ followed by letters, digits or _"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_must_be_sql_identifiers() {
        for good in ["design", "results_2", "_t", "T"] {
            assert!(check_name(good).is_ok(), "{good}");
        }
        for bad in ["", "2x", "a-b", "a b", "a.b", "é"] {
            let e = check_name(bad).unwrap_err().to_string();
            assert!(e.contains("is invalid"), "{bad}: {e}");
        }
    }

    #[test]
    fn formats_follow_the_extension() {
        assert_eq!(Format::of(Path::new("a.CSV")).unwrap(), Format::Csv);
        assert_eq!(Format::of(Path::new("a.parquet")).unwrap(), Format::Parquet);
        assert_eq!(Format::of(Path::new("a.json")).unwrap(), Format::Json);
        assert_eq!(Format::of(Path::new("a.jsonl")).unwrap(), Format::Ndjson);
        let e = Format::of(Path::new("a.xlsx")).unwrap_err().to_string();
        assert!(e.contains("a.xlsx") && e.contains(".csv, .parquet"), "{e}");
    }

    #[test]
    fn non_finite_numbers_and_nulls_become_json_null() {
        use serde_json::Value;
        assert_eq!(json_value(&AnyValue::Float64(f64::NAN)), Value::Null);
        assert_eq!(json_value(&AnyValue::Float64(f64::INFINITY)), Value::Null);
        assert_eq!(json_value(&AnyValue::Null), Value::Null);
        assert_eq!(json_value(&AnyValue::Float64(0.1)).to_string(), "0.1");
        assert_eq!(json_value(&AnyValue::Int64(-3)).to_string(), "-3");
        assert_eq!(
            json_value(&AnyValue::String("grounded")),
            Value::from("grounded")
        );
    }

    #[test]
    fn referenced_tables_reads_from_and_join() {
        let t = referenced_tables(
            "SELECT * FROM r JOIN t USING (id) WHERE x IN (SELECT x FROM design)",
        )
        .unwrap();
        for name in ["r", "t", "design"] {
            assert!(t.iter().any(|n| n == name), "{name} in {t:?}");
        }
        assert!(matches!(referenced_tables("SELEC 1"), Err(Error::Sql(_))));
    }
}

//! The design database on disk: Parquet files written with arrow-rs (ZSTD), one or many shard
//! files read back into a [`DesignTable`] grid.
//!
//! File layout: one row per (D, L) cell with the columns of [`Column`]
//! (SI units, unit in each name; value columns nullable, null for a failed cell), sorted by
//! `diameter_m` then `tether_length_m`. Key-value metadata (`aerostat.*`): the full parameter
//! set as JSON (`parameters`), the grid (`grid`), the solver method, the crate version, the
//! schema version, the shard and the build duration. Any Parquet reader sees the table and the
//! metadata (pandas, polars, DuckDB, pyarrow).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::{Compression, ZstdLevel};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use serde::{Deserialize, Serialize};

use crate::config::Config;
use crate::design::{Column, DesignRow};
use crate::error::{Error, Result};
use crate::sweep::{Shard, SweepGrid};

mod build;
mod table;
mod wind;

pub use build::{build, build_in_winds, Built};
pub use table::{load, load_columns, DesignTable};
pub use wind::{config_at_wind, load_at_wind, load_axis, wind_index, AxisTable};

/// Version of the file layout; bumped on any column or metadata change.
pub const SCHEMA_VERSION: u32 = 1;

/// What a database file says about itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DbMetadata {
    /// Parameters of every design in it.
    pub parameters: Config,
    /// The sweep grid.
    pub grid: SweepGrid,
    /// Tether solver.
    pub method: String,
    /// Crate version that wrote it.
    pub crate_version: String,
    /// [`SCHEMA_VERSION`] at writing.
    pub schema_version: u32,
    /// The shard this file holds (None: the whole grid).
    pub shard: Option<Shard>,
    /// Wall time of the build [s].
    pub build_seconds: f64,
    /// The reference wind speeds of a database with a wind axis, ascending [m/s] (None: a
    /// single-wind database, in the wind of `parameters`). Metadata `aerostat.wind_axis`.
    pub wind_axis_m_per_s: Option<Vec<f64>>,
}

impl DbMetadata {
    /// The columns of this database's files: [`Column::ALL`], then [`Column::WIND_AXIS`] for
    /// a database with a wind axis, then [`Column::PLACE`] for one built in a wind that turns.
    pub fn columns(&self) -> Vec<Column> {
        let mut c = Column::ALL.to_vec();
        if self.wind_axis_m_per_s.is_some() {
            c.extend(Column::WIND_AXIS);
        }
        if self.parameters.wind.turns() {
            c.extend(Column::PLACE);
        }
        c
    }
}

/// The file's schema, from [`Column`]: key columns non-null, value columns nullable, the
/// status as text.
fn schema(columns: &[Column]) -> Schema {
    Schema::new(
        columns
            .iter()
            .map(|&c| {
                let kind = if c.is_numeric() {
                    DataType::Float64
                } else {
                    DataType::Utf8
                };
                Field::new(c.name(), kind, c.is_nullable())
            })
            .collect::<Vec<_>>(),
    )
}

/// Write `rows` (sorted by D then L) and `meta` to `path` as Parquet (ZSTD), atomically.
///
/// # Errors
/// [`Error::Io`] when the file cannot be written.
pub fn write(path: &Path, rows: &[DesignRow], meta: &DbMetadata) -> Result<()> {
    let names = meta.columns();
    let schema = Arc::new(schema(&names));
    let columns: Vec<ArrayRef> = names
        .iter()
        .map(|&c| -> ArrayRef {
            if !c.is_numeric() {
                Arc::new(
                    rows.iter()
                        .map(|r| Some(r.status()))
                        .collect::<StringArray>(),
                )
            } else if c.is_nullable() {
                Arc::new(
                    rows.iter()
                        .map(|r| r.value(c).filter(|x| x.is_finite()))
                        .collect::<Float64Array>(),
                )
            } else {
                Arc::new(Float64Array::from_iter_values(
                    rows.iter().map(|r| r.value(c).unwrap_or(f64::NAN)),
                ))
            }
        })
        .collect();
    let batch = RecordBatch::try_new(schema.clone(), columns)
        .map_err(|e| Error::io_from(e.to_string(), e))?;
    let mut kv = vec![
        KeyValue::new("aerostat.parameters".to_owned(), to_json(&meta.parameters)),
        KeyValue::new("aerostat.grid".to_owned(), to_json(&meta.grid)),
        KeyValue::new("aerostat.method".to_owned(), meta.method.clone()),
        KeyValue::new(
            "aerostat.crate_version".to_owned(),
            meta.crate_version.clone(),
        ),
        KeyValue::new(
            "aerostat.schema_version".to_owned(),
            meta.schema_version.to_string(),
        ),
        KeyValue::new("aerostat.shard".to_owned(), to_json(&meta.shard)),
        KeyValue::new(
            "aerostat.build_seconds".to_owned(),
            format!("{:.3}", meta.build_seconds),
        ),
        KeyValue::new(
            "aerostat.units".to_owned(),
            "SI; heights above the ground anchor; see column names".to_owned(),
        ),
    ];
    // a mix of profiles is named with its differing switches (the parameters hold them too)
    let options = meta.parameters.model.resolve();
    if !options.is_bare_profile() {
        kv.push(KeyValue::new("aerostat.model".to_owned(), options.label()));
    }
    if let Some(axis) = &meta.wind_axis_m_per_s {
        kv.push(KeyValue::new(
            "aerostat.wind_axis".to_owned(),
            to_json(axis),
        ));
    }
    // Numbers plain and uncompressed: 74,538 distinct doubles per column neither dictionary-
    // encode nor compress (ZSTD saved 10 % of the file), and decoding them was most of a
    // query's start-up; the status text is dictionary-encoded and ZSTD-compressed.
    let mut props = WriterProperties::builder()
        .set_compression(Compression::UNCOMPRESSED)
        .set_dictionary_enabled(false)
        .set_key_value_metadata(Some(kv));
    let status = parquet::schema::types::ColumnPath::from(Column::Status.name());
    props = props
        .set_column_compression(status.clone(), Compression::ZSTD(ZstdLevel::default()))
        .set_column_dictionary_enabled(status, true);
    let props = props.build();
    crate::output::write_atomically(path, |file| {
        let mut w = ArrowWriter::try_new(file, schema, Some(props)).map_err(|e| e.to_string())?;
        w.write(&batch).map_err(|e| e.to_string())?;
        w.close().map_err(|e| e.to_string())?;
        Ok(())
    })
}

/// JSON text of a metadata value (configs, grids and shards always serialise).
fn to_json<T: Serialize>(value: &T) -> String {
    serde_json::to_string(value).unwrap_or_else(|e| format!("\"unserialisable: {e}\""))
}

/// Read one file's aerostat metadata.
///
/// # Errors
/// [`Error::Database`] for a file that is not Parquet, is truncated, or lacks the metadata.
pub fn read_metadata(path: &Path) -> Result<DbMetadata> {
    let bad = |why: String| Error::database(format!("{}: {why}", path.display()));
    let checked = crate::input::columnar::open(path).map_err(bad)?;
    let kv: BTreeMap<String, String> = checked
        .metadata
        .file_metadata()
        .key_value_metadata()
        .map(|v| {
            v.iter()
                .filter_map(|k| Some((k.key.clone(), k.value.clone()?)))
                .collect()
        })
        .unwrap_or_default();
    let get = |k: &str| {
        kv.get(k)
            .ok_or_else(|| bad(format!("not an aerostat database (no {k} metadata)")))
    };
    let schema_version: u32 = get("aerostat.schema_version")?
        .parse()
        .map_err(|e| bad(format!("schema version: {e}")))?;
    if schema_version != SCHEMA_VERSION {
        return Err(bad(format!(
            "schema version {schema_version}, this aerostat reads {SCHEMA_VERSION}: rebuild it"
        )));
    }
    let parse = |k: &str| -> Result<serde_json::Value> {
        serde_json::from_str(get(k)?).map_err(|e| bad(format!("{k}: {e}")))
    };
    let meta = DbMetadata {
        parameters: serde_json::from_value(parse("aerostat.parameters")?)
            .map_err(|e| bad(format!("parameters: {e}")))?,
        grid: serde_json::from_value(parse("aerostat.grid")?)
            .map_err(|e| bad(format!("grid: {e}")))?,
        method: get("aerostat.method")?.clone(),
        crate_version: get("aerostat.crate_version")?.clone(),
        schema_version,
        shard: serde_json::from_value(parse("aerostat.shard")?)
            .map_err(|e| bad(format!("shard: {e}")))?,
        build_seconds: get("aerostat.build_seconds")?.parse().unwrap_or(f64::NAN),
        wind_axis_m_per_s: match kv.get("aerostat.wind_axis") {
            None => None,
            Some(_) => serde_json::from_value(parse("aerostat.wind_axis")?)
                .map_err(|e| bad(format!("wind axis: {e}")))?,
        },
    };
    // an edited or damaged footer that still parses: its values must be ones a build writes
    meta.grid
        .validate()
        .map_err(|e| bad(format!("metadata grid: {e}")))?;
    meta.parameters
        .validate()
        .map_err(|e| bad(format!("metadata parameters: {e}")))?;
    // a database of a turning wind built before the tether was solved in three dimensions
    // holds the planar model's rows (and no east_m / north_m columns)
    let fields = checked
        .metadata
        .file_metadata()
        .schema_descr()
        .columns()
        .to_vec();
    if meta.parameters.wind.turns() && !fields.iter().any(|c| c.name() == Column::EastM.name()) {
        return Err(bad(
            "built in a wind that turns with height by the planar model (no east_m column): \
             rebuild it, this aerostat solves the tether in three dimensions"
                .into(),
        ));
    }
    if let Some(axis) = &meta.wind_axis_m_per_s {
        let ascending = axis.windows(2).all(|w| w[0] < w[1]);
        let in_range = axis
            .iter()
            .all(|v| (0.0..=crate::config::MAX_WIND_SPEED_M_PER_S).contains(v));
        if axis.is_empty() || !ascending || !in_range {
            return Err(bad(format!(
                "metadata wind axis {} m/s: must be ascending speeds within [0, {}]",
                wind_axis_list(axis),
                crate::config::MAX_WIND_SPEED_M_PER_S
            )));
        }
    }
    Ok(meta)
}

/// The Parquet files of a database: `path` itself, or every `*.parquet` in it if a directory
/// (hidden files, such as the temporary file of a shard being written, excluded).
///
/// # Errors
/// [`Error::Database`] when the path is missing or the directory holds none.
pub fn database_files(path: &Path) -> Result<Vec<PathBuf>> {
    if path.is_dir() {
        let mut files: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(|e| Error::database_from(format!("{}: {e}", path.display()), e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "parquet"))
            // not the temporary files of a write in progress (or killed): `.name.tmp-…`
            .filter(|p| {
                !p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with('.'))
            })
            .collect();
        files.sort();
        if files.is_empty() {
            return Err(Error::database(format!(
                "{}: no .parquet files in this directory",
                path.display()
            )));
        }
        Ok(files)
    } else if path.exists() {
        Ok(vec![path.to_path_buf()])
    } else {
        Err(Error::database(format!(
            "{}: no such database (build it with `aerostat build`)",
            path.display()
        )))
    }
}

/// Differences between two parameter sets, as "field = a (database) vs b (query)" lines.
pub fn parameter_differences(database: &Config, query: &Config) -> Vec<String> {
    fn flatten(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    flatten(
                        &if prefix.is_empty() {
                            k.clone()
                        } else {
                            format!("{prefix}.{k}")
                        },
                        x,
                        out,
                    );
                }
            }
            other => {
                out.insert(prefix.to_owned(), other.to_string());
            }
        }
    }
    let (mut a, mut b) = (BTreeMap::new(), BTreeMap::new());
    flatten(
        "",
        &serde_json::to_value(database).unwrap_or_default(),
        &mut a,
    );
    flatten("", &serde_json::to_value(query).unwrap_or_default(), &mut b);
    let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    keys.into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| {
            format!(
                "{k} = {} (database) vs {} (query)",
                a.get(k).map_or("–", |s| s),
                b.get(k).map_or("–", |s| s)
            )
        })
        .collect()
}

/// Check that a database of metadata `meta` answers questions about `config` (whose own balloon diameter is
/// ignored: the database sweeps it).
///
/// # Errors
/// [`Error::Database`] naming every differing field.
pub fn check_matches(meta: &DbMetadata, config: &Config, path: &Path) -> Result<()> {
    // the diameter is swept: the configuration's own is not a parameter of the database
    let diffs: Vec<String> = parameter_differences(&meta.parameters, config)
        .into_iter()
        .filter(|d| !d.starts_with("balloon.diameter_m "))
        // a measured wind is its points: the file they came from may be named another way,
        // be in another format, or have another checksum (a Wyoming page and the CSV of its
        // levels are the same wind)
        .filter(|d| {
            !(d.starts_with("wind.profile_file ")
                || d.starts_with("wind.profile_format ")
                || d.starts_with("wind.source.")
                // a body is its table: its file's name and checksum may differ
                || d.starts_with("body.coefficients_file ")
                || d.starts_with("body.checksum_fnv1a64 "))
        })
        .collect();
    if diffs.is_empty() {
        Ok(())
    } else {
        Err(Error::DatabaseMismatch(format!(
            "{} was built with other parameters than this query's: {} (rebuild with --rebuild or `aerostat build`)",
            path.display(),
            diffs.join("; ")
        )))
    }
}

/// The speeds of a wind axis as text (`1, 2, 3`).
pub fn wind_axis_list(axis: &[f64]) -> String {
    axis.iter()
        .map(|v| crate::error::number(*v))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep;

    fn tiny() -> (Vec<DesignRow>, DbMetadata) {
        let grid = SweepGrid {
            d_min_m: 4.0,
            d_max_m: 4.2,
            d_step_m: 0.1,
            length_samples: 4,
        };
        let config = Config::default();
        let rows = sweep::run(&config, &grid, None, &|| {}).unwrap();
        let meta = DbMetadata {
            parameters: config,
            grid,
            method: "continuous".into(),
            crate_version: env!("CARGO_PKG_VERSION").into(),
            schema_version: SCHEMA_VERSION,
            shard: None,
            build_seconds: 0.1,
            wind_axis_m_per_s: None,
        };
        (rows, meta)
    }

    #[test]
    fn write_then_load_round_trips_every_value() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("db.parquet");
        let (mut rows, meta) = tiny();
        // a failed cell among the solved ones: its values are null in the file
        rows[5].outcome = Err("solver did not converge (test)".into());
        write(&path, &rows, &meta).unwrap();
        // the file itself: every column of every row, nulls where the cell failed
        {
            use arrow_array::cast::AsArray;
            use arrow_array::types::Float64Type;
            use arrow_array::Array;
            use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
            let file = std::fs::File::open(&path).unwrap();
            let batches: Vec<_> = ParquetRecordBatchReaderBuilder::try_new(file)
                .unwrap()
                .build()
                .unwrap()
                .map(|b| b.unwrap())
                .collect();
            assert_eq!(batches.len(), 1, "a dozen rows read as one batch");
            let batch = &batches[0];
            assert_eq!(batch.num_rows(), rows.len());
            let f64s = |name: &str| {
                batch
                    .column_by_name(name)
                    .unwrap()
                    .as_primitive::<Float64Type>()
                    .clone()
            };
            let status = batch
                .column_by_name("status")
                .unwrap()
                .as_string::<i32>()
                .clone();
            for (k, r) in rows.iter().enumerate() {
                assert_eq!(f64s("diameter_m").value(k), r.diameter_m);
                assert_eq!(f64s("tether_length_m").value(k), r.tether_length_m);
                assert_eq!(f64s("length_fraction").value(k), r.length_fraction);
                assert_eq!(status.value(k), r.status(), "row {k}");
                for c in Column::VALUES {
                    let col = f64s(c.name());
                    match r.value(c) {
                        Some(v) => assert_eq!(col.value(k), v, "row {k} {c}"),
                        None => assert!(col.is_null(k), "row {k} {c}: a failed cell is null"),
                    }
                }
            }
        }
        let t = load(&path).unwrap();
        assert!(!t.ok[5] && t.ok[4]);
        assert_eq!(t.diameters, vec![4.0, 4.1, 4.2]);
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(t.fractions[k % t.n_u()], r.length_fraction, "row {k}");
        }
        assert_eq!(t.meta, meta);
        assert_eq!(t.tether_length_m.len(), rows.len());
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(t.tether_length_m[k], r.tether_length_m);
            assert_eq!(t.ok[k], r.is_ok());
            for c in Column::VALUES {
                let loaded = t.column(c).unwrap()[k];
                match r.value(c) {
                    Some(v) => assert_eq!(loaded, v, "row {k} column {c}"),
                    // in memory a failed cell is NaN behind ok = false, never read
                    None => assert!(!t.ok[k] && loaded.is_nan(), "row {k} column {c}"),
                }
            }
        }
        assert_eq!(t.max_length_m(1), rows[7].tether_length_m);
    }

    /// Found by `make fuzz` (footer metadata edited in place): a grid whose d_max_m is below
    /// its d_min_m made the reader allocate usize::MAX cells and abort ("capacity overflow").
    #[test]
    fn regression_an_edited_grid_in_the_footer_is_refused_not_a_crash() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("db.parquet");
        let (rows, mut meta) = tiny();
        meta.grid.d_max_m = 3.0;
        write(&path, &rows, &meta).unwrap();
        let e = load(&path).unwrap_err().to_string();
        assert!(
            e.contains("metadata grid: d_max_m = 3 is invalid: must be finite and ≥ d_min_m = 4"),
            "{e}"
        );
        let (rows, mut meta) = tiny();
        meta.parameters.tether.diameter_m = -0.006;
        write(&path, &rows, &meta).unwrap();
        let e = load(&path).unwrap_err().to_string();
        assert!(
            e.contains("metadata parameters: tether.diameter_m = -0.006"),
            "{e}"
        );
    }

    #[test]
    fn garbage_and_truncated_files_are_clear_errors() {
        let dir = tempfile::tempdir().unwrap();
        let junk = dir.path().join("junk.parquet");
        std::fs::write(&junk, b"this is not parquet").unwrap();
        let e = load(&junk).unwrap_err().to_string();
        assert!(e.contains("not a Parquet file or truncated"), "{e}");
        let (rows, meta) = tiny();
        let good = dir.path().join("good.parquet");
        write(&good, &rows, &meta).unwrap();
        let bytes = std::fs::read(&good).unwrap();
        let cut = dir.path().join("cut.parquet");
        std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
        assert!(load(&cut)
            .unwrap_err()
            .to_string()
            .contains("not a Parquet file or truncated"));
        assert!(load(&dir.path().join("none.parquet"))
            .unwrap_err()
            .to_string()
            .contains("no such database"));
    }

    #[test]
    fn mismatched_parameters_name_the_fields() {
        let mut other = Config::default();
        other.balloon.payload_mass_kg = 6.0;
        let d = parameter_differences(&Config::default(), &other);
        assert_eq!(
            d,
            vec!["balloon.payload_mass_kg = 5.0 (database) vs 6.0 (query)".to_owned()]
        );
    }
}

//! A climate's rows as Parquet, written a chunk at a time (memory bounded in the number of
//! profiles), with what the run was (design, requirements, set, shard) in the file's
//! key-value metadata `aerostat.climate` (JSON); and read back, for `climate --merge`.
//!
//! Columns are [`ClimateRow`]'s fields, in order: `index` UInt64, text columns Utf8, numbers
//! nullable Float64, `above_profile` and `meets` nullable Boolean.

use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, RecordBatch, StringArray, UInt64Array,
};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::file::metadata::KeyValue;

use aerostat::climate::ClimateRow;
use aerostat::{Error, Result};

/// The metadata key of a climate part.
pub const META_KEY: &str = "aerostat.climate";

type Number = fn(&ClimateRow) -> Option<f64>;

/// The numeric columns, in [`ClimateRow`]'s order after `reason`.
const NUMBERS: [(&str, Number); 13] = [
    ("altitude_m", |r| r.altitude_m),
    ("drift_m", |r| r.drift_m),
    ("east_m", |r| r.east_m),
    ("north_m", |r| r.north_m),
    ("tension_top_n", |r| r.tension_top_n),
    ("tension_ground_n", |r| r.tension_ground_n),
    ("stress_max_pa", |r| r.stress_max_pa),
    ("safety_factor", |r| r.safety_factor),
    ("max_length_m", |r| r.max_length_m),
    ("max_altitude_m", |r| r.max_altitude_m),
    ("ground_altitude_m", |r| r.ground_altitude_m),
    ("profile_top_m", |r| r.profile_top_m),
    ("weight", |r| Some(r.weight)),
];

fn schema() -> Arc<Schema> {
    let mut fields = vec![
        Field::new("index", DataType::UInt64, false),
        Field::new("profile_id", DataType::Utf8, false),
        Field::new("time", DataType::Utf8, true),
        Field::new("weight", DataType::Float64, false),
        Field::new("status", DataType::Utf8, false),
        Field::new("reason", DataType::Utf8, false),
    ];
    for (name, _) in &NUMBERS[..12] {
        fields.push(Field::new(*name, DataType::Float64, true));
    }
    fields.push(Field::new("above_profile", DataType::Boolean, true));
    fields.push(Field::new("meets", DataType::Boolean, true));
    fields.push(Field::new("misses", DataType::Utf8, false));
    Arc::new(Schema::new(fields))
}

/// The rows as one record batch.
fn record(rows: &[ClimateRow]) -> Result<RecordBatch> {
    let text = |f: fn(&ClimateRow) -> &str| -> ArrayRef {
        Arc::new(rows.iter().map(|r| Some(f(r))).collect::<StringArray>())
    };
    let mut columns: Vec<ArrayRef> = vec![
        Arc::new(UInt64Array::from_iter_values(rows.iter().map(|r| r.index))),
        text(|r| &r.profile_id),
        Arc::new(
            rows.iter()
                .map(|r| r.time.as_deref())
                .collect::<StringArray>(),
        ),
        Arc::new(Float64Array::from_iter_values(
            rows.iter().map(|r| r.weight),
        )),
        text(|r| r.status.name()),
        text(|r| &r.reason),
    ];
    for (_, f) in &NUMBERS[..12] {
        columns.push(Arc::new(rows.iter().map(f).collect::<Float64Array>()));
    }
    columns.push(Arc::new(
        rows.iter()
            .map(|r| r.above_profile)
            .collect::<BooleanArray>(),
    ));
    columns.push(Arc::new(
        rows.iter().map(|r| r.meets).collect::<BooleanArray>(),
    ));
    columns.push(text(|r| &r.misses));
    RecordBatch::try_new(schema(), columns).map_err(|e| Error::io_from(e.to_string(), e))
}

/// A climate part being written.
pub struct ClimateParquet<W: Write + Send> {
    writer: ArrowWriter<W>,
}

impl<W: Write + Send> ClimateParquet<W> {
    /// A writer to `sink`, recording `meta` (JSON) under [`META_KEY`].
    ///
    /// # Errors
    /// [`Error::Io`] when the header cannot be written.
    pub fn new(sink: W, meta: &str) -> Result<Self> {
        let props = parquet::file::properties::WriterProperties::builder()
            .set_key_value_metadata(Some(vec![
                KeyValue::new(META_KEY.to_owned(), meta.to_owned()),
                KeyValue::new(
                    "aerostat.crate_version".to_owned(),
                    env!("CARGO_PKG_VERSION").to_owned(),
                ),
            ]))
            .build();
        let writer = ArrowWriter::try_new(sink, schema(), Some(props))
            .map_err(|e| Error::io_from(e.to_string(), e))?;
        Ok(Self { writer })
    }

    /// Append `rows`.
    ///
    /// # Errors
    /// [`Error::Io`] when they cannot be written.
    pub fn write(&mut self, rows: &[ClimateRow]) -> Result<()> {
        self.writer
            .write(&record(rows)?)
            .map_err(|e| Error::io_from(e.to_string(), e))
    }

    /// Write the footer.
    ///
    /// # Errors
    /// [`Error::Io`] when it cannot be written.
    pub fn finish(self) -> Result<()> {
        self.writer
            .close()
            .map(|_| ())
            .map_err(|e| Error::io_from(e.to_string(), e))
    }
}

/// The rows of a climate part and its metadata (JSON).
///
/// # Errors
/// [`Error::Database`] naming the file: not Parquet, not a climate part, a column missing or
/// of another type.
pub fn read(path: &Path) -> Result<(String, Vec<ClimateRow>)> {
    use aerostat::input::columnar::{self, Strings};
    let bad = |why: String| Error::database(format!("{}: {why}", path.display()));
    let checked = columnar::open(path).map_err(bad)?;
    let meta = checked
        .key_value(META_KEY)
        .map(str::to_owned)
        .ok_or_else(|| {
            bad(format!(
                "not an aerostat climate part (no {META_KEY} metadata)"
            ))
        })?;
    let reader = checked
        .reader(None, 8192, Strings::AsStored)
        .map_err(|e| bad(format!("cannot read ({e})")))?;
    let mut rows = Vec::new();
    for batch in reader {
        let batch = batch.map_err(|e| bad(format!("cannot read ({e})")))?;
        let column = |name: &str| {
            batch
                .column_by_name(name)
                .ok_or_else(|| bad(format!("no column {name}")))
        };
        let kind = |name: &str| bad(format!("column {name} is not of the climate's type"));
        let float = |name: &str| -> Result<Float64Array> {
            column(name)?
                .as_any()
                .downcast_ref::<Float64Array>()
                .cloned()
                .ok_or_else(|| kind(name))
        };
        let string = |name: &str| -> Result<StringArray> {
            column(name)?
                .as_any()
                .downcast_ref::<StringArray>()
                .cloned()
                .ok_or_else(|| kind(name))
        };
        let boolean = |name: &str| -> Result<BooleanArray> {
            column(name)?
                .as_any()
                .downcast_ref::<BooleanArray>()
                .cloned()
                .ok_or_else(|| kind(name))
        };
        let index = column("index")?
            .as_any()
            .downcast_ref::<UInt64Array>()
            .cloned()
            .ok_or_else(|| kind("index"))?;
        let (id, time, status, reason, misses) = (
            string("profile_id")?,
            string("time")?,
            string("status")?,
            string("reason")?,
            string("misses")?,
        );
        let weight = float("weight")?;
        let numbers: Vec<Float64Array> = NUMBERS[..12]
            .iter()
            .map(|(n, _)| float(n))
            .collect::<Result<_>>()?;
        let (above, meets) = (boolean("above_profile")?, boolean("meets")?);
        let opt = |a: &Float64Array, k: usize| (!a.is_null(k)).then(|| a.value(k));
        let flag = |a: &BooleanArray, k: usize| (!a.is_null(k)).then(|| a.value(k));
        for k in 0..batch.num_rows() {
            let n = |j: usize| opt(&numbers[j], k);
            rows.push(ClimateRow {
                index: index.value(k),
                profile_id: id.value(k).to_owned(),
                time: (!time.is_null(k)).then(|| time.value(k).to_owned()),
                weight: weight.value(k),
                status: status.value(k).parse()?,
                reason: reason.value(k).to_owned(),
                altitude_m: n(0),
                drift_m: n(1),
                east_m: n(2),
                north_m: n(3),
                tension_top_n: n(4),
                tension_ground_n: n(5),
                stress_max_pa: n(6),
                safety_factor: n(7),
                max_length_m: n(8),
                max_altitude_m: n(9),
                ground_altitude_m: n(10),
                profile_top_m: n(11),
                above_profile: flag(&above, k),
                meets: flag(&meets, k),
                misses: misses.value(k).to_owned(),
            });
        }
    }
    Ok((meta, rows))
}

#[cfg(test)]
mod tests {
    use super::*;
    use aerostat::climate::ProfileStatus;

    #[test]
    fn rows_written_read_back_equal() {
        let row = |k: u64, solved: bool| ClimateRow {
            index: k,
            profile_id: format!("p{k}"),
            time: solved.then(|| "2018-12-22T12:00Z".to_owned()),
            weight: 1.5,
            status: if solved {
                ProfileStatus::Free
            } else {
                ProfileStatus::Skipped
            },
            reason: if solved { "" } else { "2 levels" }.into(),
            altitude_m: solved.then_some(1234.5),
            drift_m: solved.then_some(98.25),
            east_m: solved.then_some(-3.0),
            north_m: solved.then_some(98.2),
            tension_top_n: solved.then_some(300.0),
            tension_ground_n: solved.then_some(250.0),
            stress_max_pa: solved.then_some(1e8),
            safety_factor: solved.then_some(12.0),
            max_length_m: solved.then_some(1700.0),
            max_altitude_m: solved.then_some(1500.0),
            ground_altitude_m: Some(357.0),
            profile_top_m: Some(10_000.0),
            above_profile: solved.then_some(false),
            meets: solved.then_some(true),
            misses: String::new(),
        };
        let rows = vec![row(0, true), row(1, false), row(7, true)];
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("part.parquet");
        let file = std::fs::File::create(&path).unwrap();
        let mut w = ClimateParquet::new(file, "{\"x\":1}").unwrap();
        w.write(&rows[..2]).unwrap();
        w.write(&rows[2..]).unwrap();
        w.finish().unwrap();
        let (meta, back) = read(&path).unwrap();
        assert_eq!(meta, "{\"x\":1}");
        assert_eq!(back, rows);
        std::fs::write(&path, b"PAR1 not really").unwrap();
        assert!(read(&path)
            .unwrap_err()
            .to_string()
            .contains("not a Parquet file"));
    }
}

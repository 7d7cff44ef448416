//! A long table of profiles, CSV or Parquet: `profile_id, height_m, speed_m_per_s[,
//! direction_deg][, weight][, time]`, one row per level, a profile's rows together; rows
//! grouped into profiles as they stream by.

use std::collections::HashSet;
use std::path::Path;

use crate::error::{Error, Result};
use crate::measured::profiles::item::{
    open_text, parse_stamp, usable, Filters, Item, CHECK_EVERY_ROWS, MAX_LEVELS_PER_PROFILE,
    MAX_TEXT_CELL_BYTES,
};
use crate::measured::sounding::{ProfileSource, Sounding, WindFormat};

const TABLE_COLUMNS: &str =
    "profile_id, height_m, speed_m_per_s, and optionally direction_deg, weight, time";

/// One row of a long table, as read.
struct TableRow {
    id: String,
    /// What is wrong with the row as a whole (fields missing or extra, a cell too long).
    bad: Option<String>,
    height_m: std::result::Result<f64, String>,
    speed_m_per_s: std::result::Result<f64, String>,
    direction_deg: Option<std::result::Result<f64, String>>,
    weight: std::result::Result<f64, String>,
    time: Option<String>,
    row: usize,
}

/// Rows grouped into profiles: consecutive rows of one id; an id seen before and apart is
/// reported.
struct Grouper<'a, I: Iterator<Item = Result<TableRow>>> {
    rows: std::iter::Peekable<I>,
    seen: HashSet<String>,
    filters: &'a Filters,
    name: String,
}

impl<I: Iterator<Item = Result<TableRow>>> Iterator for Grouper<'_, I> {
    type Item = Result<Item>;

    fn next(&mut self) -> Option<Result<Item>> {
        loop {
            let first = match self.rows.next()? {
                Ok(r) => r,
                Err(e) => return Some(Err(e)),
            };
            let mut rows = vec![first];
            // rows past the bound are counted, not held
            let mut beyond = 0usize;
            while let Some(Ok(r)) = self.rows.peek() {
                if r.id != rows[0].id {
                    break;
                }
                if (rows.len() + beyond).is_multiple_of(CHECK_EVERY_ROWS) {
                    if let Err(e) = crate::cancel::check() {
                        return Some(Err(e));
                    }
                }
                if let Some(Ok(r)) = self.rows.next() {
                    if rows.len() < MAX_LEVELS_PER_PROFILE {
                        rows.push(r);
                    } else {
                        beyond += 1;
                    }
                }
            }
            let id = rows[0].id.clone();
            let stamp = rows[0].time.as_deref().and_then(parse_stamp);
            let time = stamp
                .map(|t| t.to_string())
                .or_else(|| rows[0].time.clone());
            let again = !self.seen.insert(id.clone());
            if !self.filters.keeps(stamp.as_ref()) {
                if stamp.is_none() {
                    return Some(Ok(Item::Skipped {
                        id,
                        time,
                        reason: "no time the filters can read (a time column in ISO 8601)".into(),
                    }));
                }
                continue;
            }
            if again {
                return Some(Ok(Item::Skipped {
                    id,
                    time,
                    reason: format!(
                        "{}: rows of this profile_id again at row {} (a profile's rows must be \
                         together)",
                        self.name, rows[0].row
                    ),
                }));
            }
            if beyond > 0 {
                return Some(Ok(Item::Skipped {
                    id,
                    time,
                    reason: format!(
                        "{} levels: a profile may have at most {MAX_LEVELS_PER_PROFILE}",
                        rows.len() + beyond
                    ),
                }));
            }
            return Some(Ok(profile_of_rows(&rows, id, time)));
        }
    }
}

fn profile_of_rows(rows: &[TableRow], id: String, time: Option<String>) -> Item {
    let skip = |reason: String| Item::Skipped {
        id: id.clone(),
        time: time.clone(),
        reason,
    };
    let mut levels: Vec<(f64, f64, Option<f64>)> = Vec::with_capacity(rows.len());
    let weight = match &rows[0].weight {
        Ok(w) => *w,
        Err(e) => return skip(format!("row {}: {e}", rows[0].row)),
    };
    for r in rows {
        if let Some(why) = &r.bad {
            return skip(format!("row {}: {why}", r.row));
        }
        let cell = |c: &std::result::Result<f64, String>| c.clone();
        let (h, v) = match (cell(&r.height_m), cell(&r.speed_m_per_s)) {
            (Ok(h), Ok(v)) => (h, v),
            (Err(e), _) | (_, Err(e)) => return skip(format!("row {}: {e}", r.row)),
        };
        let d = match &r.direction_deg {
            None => None,
            Some(Ok(d)) => Some(*d),
            Some(Err(e)) => return skip(format!("row {}: {e}", r.row)),
        };
        if r.weight.as_ref().ok() != Some(&weight) {
            return skip(format!(
                "row {}: weight differs from the profile's first row ({weight})",
                r.row
            ));
        }
        if !h.is_finite() {
            return skip(format!(
                "row {}: height_m = {h} is invalid: must be finite (m above ground)",
                r.row
            ));
        }
        if !(v.is_finite()
            && (0.0..=crate::measured::sounding::MAX_PROFILE_SPEED_M_PER_S).contains(&v))
        {
            return skip(format!(
                "row {}: speed_m_per_s = {} is invalid: must be within [0, {}]",
                r.row,
                crate::error::number(v),
                crate::measured::sounding::MAX_PROFILE_SPEED_M_PER_S
            ));
        }
        if let Some(d) = d {
            if !(0.0..=360.0).contains(&d) {
                return skip(format!(
                    "row {}: direction_deg = {} is invalid: must be within [0, 360]",
                    r.row,
                    crate::error::number(d)
                ));
            }
        }
        levels.push((h, v, d));
    }
    levels.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut s = Sounding::empty();
    let mut skipped = 0;
    for (h, v, d) in levels {
        // a level below the ground (a reanalysis's pressure level under a high site) or at a
        // height already given is skipped, as a sounding's are
        if h < 0.0 || s.heights_m.last().is_some_and(|&p| h <= p) {
            skipped += 1;
            continue;
        }
        s.heights_m.push(h);
        s.speeds_m_per_s.push(v);
        if let Some(d) = d {
            s.directions_deg.push(d);
        }
    }
    if !s.directions_deg.is_empty() && s.directions_deg.len() != s.heights_m.len() {
        return skip("direction_deg is given on some rows and not others".into());
    }
    if s.heights_m.len() < 2 {
        return skip(format!(
            "{} usable levels: a profile needs at least 2",
            s.heights_m.len()
        ));
    }
    s.source = ProfileSource {
        format: WindFormat::Csv,
        checksum_fnv1a64: format!(
            "{:016x}",
            crate::input::fnv1a64(
                s.heights_m
                    .iter()
                    .chain(&s.speeds_m_per_s)
                    .chain(&s.directions_deg)
                    .flat_map(|v| v.to_bits().to_le_bytes())
            )
        ),
        station: None,
        time: time.clone(),
        station_elevation_m: None,
        surface_offset_m: None,
        heights_from_pressure: 0,
        levels_used: s.heights_m.len(),
        levels_skipped: skipped,
        cut_above_m: None,
    };
    usable(s, id, time, weight)
}

fn number_cell(text: Option<&str>, name: &str) -> std::result::Result<f64, String> {
    let t = text.unwrap_or("").trim();
    t.parse::<f64>()
        .map_err(|_| format!("{name} = \"{t}\" is not a number"))
}

pub(crate) fn table_csv<'a>(
    path: &Path,
    filters: &'a Filters,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    let name = path.display().to_string();
    let bad = |why: String| Error::config(format!("`profiles` {name}: {why}"));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        // a row of another length is that row's (and its profile's) fault, not the set's
        .flexible(true)
        .from_reader(open_text(path)?);
    let header = reader
        .byte_headers()
        .map_err(|e| bad(format!("no header ({e})")))?
        .clone();
    let column = |c: &str| header.iter().position(|h| h == c.as_bytes());
    let need = |c: &str| {
        column(c).ok_or_else(|| {
            bad(format!(
                "no column {c} (a long table has {TABLE_COLUMNS}; or give a folder of \
                 soundings or an IGRA 2 file)"
            ))
        })
    };
    let (ic, hc, vc) = (
        need("profile_id")?,
        need("height_m")?,
        need("speed_m_per_s")?,
    );
    let (dc, wc, tc) = (column("direction_deg"), column("weight"), column("time"));
    let fields = header.len();
    let file = name.clone();
    let rows = reader
        .into_byte_records()
        .enumerate()
        .map(move |(k, r)| -> Result<TableRow> {
            let row = k + 1;
            if row.is_multiple_of(CHECK_EVERY_ROWS) {
                crate::cancel::check()?;
            }
            let r = r.map_err(|e| Error::config(format!("`profiles` {file}: row {row}: {e}")))?;
            let mut bad = (r.len() != fields)
                .then(|| format!("{} fields where the header has {fields}", r.len()));
            let mut text = |c: usize, name: &str| -> Option<String> {
                let cell = r.get(c)?;
                match text_cell(cell, name) {
                    Ok(t) => Some(t.to_owned()),
                    Err(e) => {
                        bad.get_or_insert(e);
                        None
                    }
                }
            };
            let id = text(ic, "profile_id").unwrap_or_default();
            let time = tc.and_then(|c| text(c, "time"));
            let number = |c: usize, name: &str| {
                number_cell(r.get(c).and_then(|b| std::str::from_utf8(b).ok()), name)
            };
            Ok(TableRow {
                id,
                bad,
                height_m: number(hc, "height_m"),
                speed_m_per_s: number(vc, "speed_m_per_s"),
                direction_deg: dc.map(|c| number(c, "direction_deg")),
                weight: wc.map_or(Ok(1.0), |c| number(c, "weight")),
                time,
                row,
            })
        });
    Ok(Grouper {
        rows: rows.peekable(),
        seen: HashSet::new(),
        filters,
        name,
    })
}

/// A text cell (an id, a time) of at most [`MAX_TEXT_CELL_BYTES`], in UTF-8.
fn text_cell<'b>(cell: &'b [u8], name: &str) -> std::result::Result<&'b str, String> {
    if cell.len() > MAX_TEXT_CELL_BYTES {
        return Err(format!(
            "{name} is {} bytes long (at most {MAX_TEXT_CELL_BYTES})",
            cell.len()
        ));
    }
    std::str::from_utf8(cell).map_err(|_| format!("{name} is not UTF-8 text"))
}

pub(crate) fn table_parquet<'a>(
    path: &Path,
    filters: &'a Filters,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    use crate::input::columnar::{self, Strings};
    use arrow_array::{Array, RecordBatch};
    let name = path.display().to_string();
    let bad = |why: String| Error::config(format!("`profiles` {name}: {why}"));
    let checked = columnar::open(path).map_err(bad)?;
    let columns = [
        "profile_id",
        "height_m",
        "speed_m_per_s",
        "direction_deg",
        "weight",
        "time",
    ];
    let reader = checked
        .reader(Some(&columns), 8192, Strings::Dictionary)
        .map_err(|e| bad(format!("cannot read ({e})")))?;
    let schema = reader.schema();
    for c in &columns[..3] {
        if schema.index_of(c).is_err() {
            return Err(bad(format!(
                "no column {c} (a long table has {TABLE_COLUMNS})"
            )));
        }
    }
    let file = name.clone();
    let mut offset = 0usize;
    let rows = reader.flat_map(move |batch| -> Vec<Result<TableRow>> {
        if let Err(e) = crate::cancel::check() {
            return vec![Err(e)];
        }
        let batch: RecordBatch = match batch {
            Ok(b) => b,
            Err(e) => {
                return vec![Err(Error::config(format!(
                    "`profiles` {file}: cannot read ({e})"
                )))]
            }
        };
        // each column found once per batch, not once per cell
        let found: Vec<Option<&arrow_array::ArrayRef>> =
            columns.iter().map(|c| batch.column_by_name(c)).collect();
        let col = |c: &str| columns.iter().position(|x| *x == c).and_then(|i| found[i]);
        let n = batch.num_rows();
        let out = (0..n)
            .map(|k| {
                let row = offset + k + 1;
                let mut bad = None;
                let mut text = |c: &str| {
                    let cell = col(c).and_then(|a| cell_text(a.as_ref(), k))?;
                    match text_cell(cell.as_bytes(), c) {
                        Ok(t) => Some(t.to_owned()),
                        Err(e) => {
                            bad.get_or_insert(e);
                            None
                        }
                    }
                };
                let id = text("profile_id").unwrap_or_default();
                let time = text("time");
                let number = |c: &str| -> std::result::Result<f64, String> {
                    let a = col(c).ok_or_else(|| format!("no column {c}"))?;
                    if a.is_null(k) {
                        return Err(format!("{c} is empty"));
                    }
                    cell_number(a.as_ref(), k)
                        .ok_or_else(|| format!("{c} is not a number ({})", a.data_type()))
                };
                Ok(TableRow {
                    id,
                    bad,
                    height_m: number("height_m"),
                    speed_m_per_s: number("speed_m_per_s"),
                    direction_deg: col("direction_deg").map(|_| number("direction_deg")),
                    weight: col("weight").map_or(Ok(1.0), |_| number("weight")),
                    time,
                    row,
                })
            })
            .collect();
        offset += n;
        out
    });
    Ok(Grouper {
        rows: rows.peekable(),
        seen: HashSet::new(),
        filters,
        name,
    })
}

/// A cell as a number: any integer or float column.
fn cell_number(a: &dyn arrow_array::Array, k: usize) -> Option<f64> {
    use arrow_array::cast::AsArray;
    use arrow_array::types::{Float32Type, Float64Type, Int32Type, Int64Type};
    use arrow_schema::DataType;
    Some(match a.data_type() {
        DataType::Float64 => a.as_primitive::<Float64Type>().value(k),
        DataType::Float32 => f64::from(a.as_primitive::<Float32Type>().value(k)),
        DataType::Int64 => a.as_primitive::<Int64Type>().value(k) as f64,
        DataType::Int32 => f64::from(a.as_primitive::<Int32Type>().value(k)),
        _ => return None,
    })
}

/// A cell as text: strings (a dictionary's too), integers (an id), and timestamps and dates in
/// ISO 8601.
fn cell_text(a: &dyn arrow_array::Array, k: usize) -> Option<std::borrow::Cow<'_, str>> {
    use arrow_array::cast::AsArray;
    use arrow_array::types::{
        Date32Type, Int32Type, Int64Type, TimestampMicrosecondType, TimestampMillisecondType,
        TimestampNanosecondType, TimestampSecondType,
    };
    use arrow_schema::{DataType, TimeUnit};
    use std::borrow::Cow;
    if a.is_null(k) {
        return None;
    }
    // the calendar of arrow's own temporal conversions (chrono, in the tree through arrow)
    let seconds = |s: i64| -> Option<String> {
        Some(
            arrow_array::temporal_conversions::timestamp_s_to_datetime(s)?
                .format("%Y-%m-%dT%H:%M:%SZ")
                .to_string(),
        )
    };
    Some(match a.data_type() {
        DataType::Utf8 => Cow::Borrowed(a.as_string::<i32>().value(k)),
        DataType::LargeUtf8 => Cow::Borrowed(a.as_string::<i64>().value(k)),
        DataType::Utf8View => Cow::Borrowed(a.as_string_view().value(k)),
        DataType::Dictionary(key, _) if **key == DataType::Int32 => {
            // the value borrowed, never copied per row (one long value shared by every row
            // is refused by its length, not copied 10⁷ times)
            let d = a.as_dictionary::<Int32Type>();
            let at = usize::try_from(d.keys().value(k)).ok()?;
            let values = d.values();
            if at >= values.len() {
                return None;
            }
            match values.data_type() {
                DataType::Utf8 => Cow::Borrowed(values.as_string::<i32>().value(at)),
                _ => return cell_text(values.as_ref(), at).map(|c| Cow::Owned(c.into_owned())),
            }
        }
        DataType::Int64 => Cow::Owned(a.as_primitive::<Int64Type>().value(k).to_string()),
        DataType::Int32 => Cow::Owned(a.as_primitive::<Int32Type>().value(k).to_string()),
        DataType::Date32 => Cow::Owned(
            arrow_array::temporal_conversions::date32_to_datetime(
                a.as_primitive::<Date32Type>().value(k),
            )?
            .format("%Y-%m-%d")
            .to_string(),
        ),
        DataType::Timestamp(unit, _) => Cow::Owned(seconds(match unit {
            TimeUnit::Second => a.as_primitive::<TimestampSecondType>().value(k),
            TimeUnit::Millisecond => a
                .as_primitive::<TimestampMillisecondType>()
                .value(k)
                .div_euclid(1000),
            TimeUnit::Microsecond => a
                .as_primitive::<TimestampMicrosecondType>()
                .value(k)
                .div_euclid(1_000_000),
            TimeUnit::Nanosecond => a
                .as_primitive::<TimestampNanosecondType>()
                .value(k)
                .div_euclid(1_000_000_000),
        })?),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_and_timestamps_become_iso_text() {
        use arrow_array::{Date32Array, TimestampSecondArray};
        let days = Date32Array::from(vec![0, 17_887, -1, 11_016]);
        let text: Vec<String> = (0..4)
            .map(|k| cell_text(&days, k).unwrap().into_owned())
            .collect();
        assert_eq!(
            text,
            ["1970-01-01", "2018-12-22", "1969-12-31", "2000-02-29"]
        );
        let times = TimestampSecondArray::from(vec![17_887 * 86_400 + 43_200, -1]);
        assert_eq!(cell_text(&times, 0).unwrap(), "2018-12-22T12:00:00Z");
        assert_eq!(cell_text(&times, 1).unwrap(), "1969-12-31T23:59:59Z");
    }
}

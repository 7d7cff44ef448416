//! A set of measured wind profiles (a site's climate), read one profile at a time:
//!
//! - a **folder** of sounding files, one profile per file in any format `--wind-profile`
//!   reads (CSV, Wyoming, SPC), in the order of their names; an IGRA 2 file in it gives all
//!   its soundings;
//! - an **IGRA 2** station file ([`super::igra`]);
//! - a **long table**, CSV or Parquet: `profile_id, height_m, speed_m_per_s[, direction_deg]
//!   [, weight][, time]`, one row per level, the rows of a profile together (heights above
//!   ground, sorted here, a level below the ground or at a height already given skipped; the
//!   first row's weight and time are the profile's).
//!
//! The filters (`--from`, `--to`, `--hours`, `--months`) keep the profiles whose time passes
//! them; a profile that cannot be used (too few levels, no wind near the ground, a bad cell)
//! is an [`Item::Skipped`] with its reason — reported, never silently dropped. Nothing holds
//! more than one profile (plus, for a long table, the ids seen, to tell a profile whose rows
//! are apart).

use std::collections::HashSet;
use std::io::BufRead;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::igra::{self, IgraReader, Stamp};
use super::sounding::{self, ProfileSource, Sounding, WindFormat};
use crate::error::{Error, Result};

/// The lowest level of a usable profile is at most this high above the ground [m]: below
/// it the tether would fly in a wind nobody measured.
pub const LOWEST_LEVEL_MAX_M: f64 = 500.0;

/// How a set of profiles is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SetFormat {
    /// A folder of sounding files.
    Folder,
    /// An IGRA 2 station file.
    Igra,
    /// A long table in CSV.
    TableCsv,
    /// A long table in Parquet.
    TableParquet,
}

/// Which profiles of a set are kept, by their time (UTC).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Filters {
    /// The first day kept (inclusive).
    pub from: Option<Stamp>,
    /// The last day kept (inclusive).
    pub to: Option<Stamp>,
    /// The hours kept (empty: all).
    pub hours: Vec<u32>,
    /// The months kept, 1–12 (empty: all).
    pub months: Vec<u32>,
}

impl Filters {
    /// Whether any filter is set.
    pub fn any(&self) -> bool {
        self.from.is_some()
            || self.to.is_some()
            || !self.hours.is_empty()
            || !self.months.is_empty()
    }

    /// Whether a profile of time `t` passes (None: the profile has no time, so passes only
    /// when no filter is set — [`Filters::needs_time`] says when to report it).
    pub fn keeps(&self, t: Option<&Stamp>) -> bool {
        let Some(t) = t else {
            return !self.any();
        };
        let day = (t.year, t.month, t.day);
        self.from.is_none_or(|f| day >= (f.year, f.month, f.day))
            && self.to.is_none_or(|f| day <= (f.year, f.month, f.day))
            && (self.months.is_empty() || self.months.contains(&t.month))
            && (self.hours.is_empty() || t.hour.is_some_and(|h| self.hours.contains(&h)))
    }

    /// Parse `--from`/`--to` (`YYYY-MM-DD`), `--hours` (`0,12`) and `--months` (`6-8`,
    /// `12,1,2`), naming the flag in an error.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field for a bad date, hour or month.
    pub fn parse(
        from: Option<&str>,
        to: Option<&str>,
        hours: Option<&str>,
        months: Option<&str>,
        names: [&str; 4],
    ) -> Result<Self> {
        let date = |field: &str, text: &str| {
            parse_stamp(text).ok_or_else(|| Error::InvalidParameter {
                field: field.into(),
                value: f64::NAN,
                expected: format!("a date YYYY-MM-DD (got \"{text}\")"),
            })
        };
        let f = Filters {
            from: from.map(|t| date(names[0], t)).transpose()?,
            to: to.map(|t| date(names[1], t)).transpose()?,
            hours: hours.map_or(Ok(Vec::new()), |t| numbers(names[2], t, 0, 23))?,
            months: months.map_or(Ok(Vec::new()), |t| numbers(names[3], t, 1, 12))?,
        };
        if let (Some(a), Some(b)) = (&f.from, &f.to) {
            if b < a {
                return Err(Error::InvalidParameter {
                    field: names[1].into(),
                    value: f64::NAN,
                    expected: format!("a date on or after {} = {a}", names[0]),
                });
            }
        }
        Ok(f)
    }
}

/// A list of whole numbers within [lo, hi] and ranges `a-b` (a range may wrap: `11-2` is
/// 11, 12, 1, 2 for months).
fn numbers(field: &str, text: &str, lo: u32, hi: u32) -> Result<Vec<u32>> {
    let bad = |part: &str| Error::InvalidParameter {
        field: field.into(),
        value: part.trim().parse().unwrap_or(f64::NAN),
        expected: format!("whole numbers within [{lo}, {hi}], comma-separated, or ranges a-b"),
    };
    let one = |p: &str| -> Result<u32> {
        p.trim()
            .parse::<u32>()
            .ok()
            .filter(|v| (lo..=hi).contains(v))
            .ok_or_else(|| bad(p))
    };
    let mut out = Vec::new();
    for part in text.split(',') {
        if let Some((a, b)) = part.split_once('-') {
            let (a, b) = (one(a)?, one(b)?);
            let mut k = a;
            loop {
                out.push(k);
                if k == b {
                    break;
                }
                k = if k == hi { lo } else { k + 1 };
            }
        } else {
            out.push(one(part)?);
        }
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// A date and hour from text: `YYYY-MM-DD`, optionally `THH…` or ` HH…` (ISO 8601, as
/// pandas and xarray write times), or a sounding's `YYMMDD/HHMM`.
pub fn parse_stamp(text: &str) -> Option<Stamp> {
    let t = text.trim().trim_matches('"');
    let digits = |s: &str| s.chars().all(|c| c.is_ascii_digit()) && !s.is_empty();
    let stamp = if t.len() >= 10 && t.as_bytes()[4] == b'-' && t.as_bytes()[7] == b'-' {
        let (y, m, d) = (&t[0..4], &t[5..7], &t[8..10]);
        if !(digits(y) && digits(m) && digits(d)) {
            return None;
        }
        let hour = t
            .get(11..13)
            .filter(|h| digits(h) && matches!(t.as_bytes()[10], b'T' | b' '))
            .and_then(|h| h.parse().ok());
        Stamp {
            year: y.parse().ok()?,
            month: m.parse().ok()?,
            day: d.parse().ok()?,
            hour,
        }
    } else if t.len() >= 11 && t.as_bytes()[6] == b'/' && digits(&t[0..6]) && digits(&t[7..9]) {
        let yy: i32 = t[0..2].parse().ok()?;
        Stamp {
            year: if yy >= 50 { 1900 + yy } else { 2000 + yy },
            month: t[2..4].parse().ok()?,
            day: t[4..6].parse().ok()?,
            hour: t[7..9].parse().ok(),
        }
    } else {
        return None;
    };
    ((1..=12).contains(&stamp.month)
        && (1..=31).contains(&stamp.day)
        && stamp.hour.is_none_or(|h| h < 24))
    .then_some(stamp)
}

/// One usable profile of a set.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Its id: the file's name in a folder, `STATION:YYYYMMDDHH` in IGRA 2, the table's
    /// `profile_id`.
    pub id: String,
    /// Its time, as the source gives it (normalised to ISO 8601 where it could be read).
    pub time: Option<String>,
    /// Its weight (1 unless the table gives one).
    pub weight: f64,
    /// The levels above ground and where they came from.
    pub sounding: Sounding,
}

/// What a set yields: a profile, or one that cannot be used and why.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A usable profile.
    Profile(Profile),
    /// A profile that cannot be used.
    Skipped {
        /// Its id (as far as it could be read).
        id: String,
        /// Its time, if known.
        time: Option<String>,
        /// Why.
        reason: String,
    },
}

/// A set of profiles on disk and the filters that select from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileSet {
    /// The folder or file.
    pub path: PathBuf,
    /// How it is stored (detected from the path and the content).
    pub format: SetFormat,
    /// The filters.
    pub filters: Filters,
}

impl ProfileSet {
    /// The set at `path`: a folder, an IGRA 2 file (detected from its first line), a Parquet
    /// file (`.parquet`) or a CSV long table.
    ///
    /// # Errors
    /// [`Error::Config`] naming the path when it cannot be read.
    pub fn open(path: &Path, filters: Filters) -> Result<Self> {
        let meta = std::fs::metadata(path).map_err(|e| {
            Error::config_from(
                format!("--profiles {}: cannot read ({e})", path.display()),
                e,
            )
        })?;
        let format = if meta.is_dir() {
            SetFormat::Folder
        } else if path.extension().is_some_and(|e| e == "parquet") {
            SetFormat::TableParquet
        } else if igra::looks_like(&head(path)?) {
            SetFormat::Igra
        } else {
            SetFormat::TableCsv
        };
        Ok(Self {
            path: path.to_path_buf(),
            format,
            filters,
        })
    }

    /// The profiles, one at a time, in the order of the source (filtered).
    ///
    /// # Errors
    /// [`Error::Config`] for a source that cannot be opened; each item an error when the
    /// source cannot be read further (a profile that cannot be used is an
    /// [`Item::Skipped`], not an error).
    pub fn items(&self) -> Result<Box<dyn Iterator<Item = Result<Item>> + Send + '_>> {
        Ok(match self.format {
            SetFormat::Folder => Box::new(folder(&self.path, &self.filters)?),
            SetFormat::Igra => Box::new(igra_items(
                open_text(&self.path)?,
                self.path.display().to_string(),
                &self.filters,
            )),
            SetFormat::TableCsv => Box::new(table_csv(&self.path, &self.filters)?),
            SetFormat::TableParquet => Box::new(table_parquet(&self.path, &self.filters)?),
        })
    }
}

fn head(path: &Path) -> Result<String> {
    use std::io::Read;
    let mut buf = vec![0; 4096];
    let n = std::fs::File::open(path)
        .and_then(|mut f| f.read(&mut buf))
        .map_err(|e| {
            Error::config_from(
                format!("--profiles {}: cannot read ({e})", path.display()),
                e,
            )
        })?;
    Ok(String::from_utf8_lossy(&buf[..n]).into_owned())
}

fn open_text(path: &Path) -> Result<std::io::BufReader<std::fs::File>> {
    std::fs::File::open(path)
        .map(std::io::BufReader::new)
        .map_err(|e| {
            Error::config_from(
                format!("--profiles {}: cannot read ({e})", path.display()),
                e,
            )
        })
}

/// A profile's checks beyond its reader's: its lowest level near the ground.
fn usable(s: Sounding, id: String, time: Option<String>, weight: f64) -> Item {
    let lowest = s.heights_m.first().copied().unwrap_or(f64::INFINITY);
    if lowest > LOWEST_LEVEL_MAX_M {
        return Item::Skipped {
            id,
            time,
            reason: format!(
                "no wind below {lowest} m above the ground (the lowest level must be within \
                 {LOWEST_LEVEL_MAX_M} m)"
            ),
        };
    }
    if !(weight.is_finite() && weight >= 0.0) {
        return Item::Skipped {
            id,
            time,
            reason: format!("weight = {weight} is invalid: must be finite and ≥ 0"),
        };
    }
    Item::Profile(Profile {
        id,
        time,
        weight,
        sounding: s,
    })
}

fn igra_items<'a, R: BufRead + Send + 'a>(
    reader: R,
    name: String,
    filters: &'a Filters,
) -> impl Iterator<Item = Result<Item>> + Send + 'a {
    let mut r = IgraReader::new(reader, &name);
    let mut line = 0usize;
    // a sounding without an hour (99) that the other filters keep is reported under --hours
    let hourless = |h: &igra::Header| {
        h.stamp.hour.is_none()
            && !filters.hours.is_empty()
            && filters.keeps(Some(&Stamp {
                hour: Some(filters.hours[0]),
                ..h.stamp
            }))
    };
    std::iter::from_fn(move || {
        let s = match r.next_kept(&|h| filters.keeps(Some(&h.stamp)) || hourless(h))? {
            Ok(s) => s,
            Err(e) => return Some(Err(e)),
        };
        line += 1;
        let (id, time) = s.header.as_ref().map_or_else(
            || (format!("{name} sounding {line}"), None),
            |h| (h.id(), Some(h.stamp.to_string())),
        );
        if s.header.as_ref().is_some_and(hourless) {
            return Some(Ok(Item::Skipped {
                id,
                time,
                reason: "no hour (HOUR 99, RELTIME 9999), and --hours selects by hour".into(),
            }));
        }
        Some(Ok(match s.profile {
            Ok(p) => usable(p, id, time, 1.0),
            Err(reason) => Item::Skipped { id, time, reason },
        }))
    })
}

fn folder<'a>(
    path: &Path,
    filters: &'a Filters,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| {
            Error::config_from(
                format!("--profiles {}: cannot list ({e})", path.display()),
                e,
            )
        })?
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.is_file()
                && !p
                    .file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with('.'))
        })
        .collect();
    files.sort();
    let mut files = files.into_iter();
    let mut inner: Option<Box<dyn Iterator<Item = Result<Item>> + Send + 'a>> = None;
    Ok(std::iter::from_fn(move || loop {
        if let Some(it) = inner.as_mut() {
            if let Some(x) = it.next() {
                return Some(x);
            }
            inner = None;
        }
        let file = files.next()?;
        let id = file
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        let text = match std::fs::read(&file) {
            Ok(b) => String::from_utf8_lossy(&b).into_owned(),
            Err(e) => {
                return Some(Ok(Item::Skipped {
                    id,
                    time: None,
                    reason: format!("cannot read ({e})"),
                }))
            }
        };
        if igra::looks_like(&text) {
            inner = Some(Box::new(
                igra_items(std::io::Cursor::new(text.into_bytes()), id, filters)
                    .collect::<Vec<_>>()
                    .into_iter(),
            ));
            continue;
        }
        match sounding::parse(&text, None, &file.display().to_string()) {
            Ok(s) => {
                let stamp = s.source.time.as_deref().and_then(parse_stamp);
                let time = stamp
                    .map(|t| t.to_string())
                    .or_else(|| s.source.time.clone());
                if !filters.keeps(stamp.as_ref()) {
                    if stamp.is_none() {
                        return Some(Ok(Item::Skipped {
                            id,
                            time,
                            reason: "no time the filters can read (--from, --to, --hours, \
                                     --months select by time)"
                                .into(),
                        }));
                    }
                    continue;
                }
                return Some(Ok(usable(s, id, time, 1.0)));
            }
            Err(e) => {
                return Some(Ok(Item::Skipped {
                    id,
                    time: None,
                    reason: e.to_string(),
                }))
            }
        }
    }))
}

/// The columns of a long table.
const TABLE_COLUMNS: &str =
    "profile_id, height_m, speed_m_per_s, and optionally direction_deg, weight, time";

/// One row of a long table, as read.
struct TableRow {
    id: String,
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
            while let Some(Ok(r)) = self.rows.peek() {
                if r.id != rows[0].id {
                    break;
                }
                if let Some(Ok(r)) = self.rows.next() {
                    rows.push(r);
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
        if !(v.is_finite() && (0.0..=super::wind::MAX_PROFILE_SPEED_M_PER_S).contains(&v)) {
            return skip(format!(
                "row {}: speed_m_per_s = {v} is invalid: must be within [0, {}]",
                r.row,
                super::wind::MAX_PROFILE_SPEED_M_PER_S
            ));
        }
        if let Some(d) = d {
            if !(0.0..=360.0).contains(&d) {
                return skip(format!(
                    "row {}: direction_deg = {d} is invalid: must be within [0, 360]",
                    r.row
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
            sounding::fnv1a64(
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

fn table_csv<'a>(
    path: &Path,
    filters: &'a Filters,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    let name = path.display().to_string();
    let bad = |why: String| Error::config(format!("--profiles {name}: {why}"));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(open_text(path)?);
    let header = reader
        .headers()
        .map_err(|e| bad(format!("no header ({e})")))?
        .clone();
    let column = |c: &str| header.iter().position(|h| h == c);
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
    let file = name.clone();
    let rows = reader
        .into_records()
        .enumerate()
        .map(move |(k, r)| -> Result<TableRow> {
            let row = k + 1;
            let r = r.map_err(|e| Error::config(format!("--profiles {file}: row {row}: {e}")))?;
            Ok(TableRow {
                id: r.get(ic).unwrap_or("").to_owned(),
                height_m: number_cell(r.get(hc), "height_m"),
                speed_m_per_s: number_cell(r.get(vc), "speed_m_per_s"),
                direction_deg: dc.map(|c| number_cell(r.get(c), "direction_deg")),
                weight: wc.map_or(Ok(1.0), |c| number_cell(r.get(c), "weight")),
                time: tc.and_then(|c| r.get(c)).map(str::to_owned),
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

fn table_parquet<'a>(
    path: &Path,
    filters: &'a Filters,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    use arrow_array::{Array, RecordBatch, RecordBatchReader};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let name = path.display().to_string();
    let bad = |why: String| Error::config(format!("--profiles {name}: {why}"));
    let file = std::fs::File::open(path)
        .map_err(|e| Error::config_from(format!("--profiles {name}: cannot read ({e})"), e))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .map_err(|e| bad(format!("not a Parquet file ({e})")))?
        .with_batch_size(8192)
        .build()
        .map_err(|e| bad(format!("cannot read ({e})")))?;
    let schema = reader.schema();
    for c in ["profile_id", "height_m", "speed_m_per_s"] {
        if schema.index_of(c).is_err() {
            return Err(bad(format!(
                "no column {c} (a long table has {TABLE_COLUMNS})"
            )));
        }
    }
    let file = name.clone();
    let mut offset = 0usize;
    let rows = reader.flat_map(move |batch| -> Vec<Result<TableRow>> {
        let batch: RecordBatch = match batch {
            Ok(b) => b,
            Err(e) => {
                return vec![Err(Error::config(format!(
                    "--profiles {file}: cannot read ({e})"
                )))]
            }
        };
        let col = |c: &str| batch.column_by_name(c);
        let n = batch.num_rows();
        let out = (0..n)
            .map(|k| {
                let row = offset + k + 1;
                let text = |c: &str| col(c).and_then(|a| cell_text(a.as_ref(), k));
                let number = |c: &str| -> std::result::Result<f64, String> {
                    let a = col(c).ok_or_else(|| format!("no column {c}"))?;
                    if a.is_null(k) {
                        return Err(format!("{c} is empty"));
                    }
                    cell_number(a.as_ref(), k)
                        .ok_or_else(|| format!("{c} is not a number ({})", a.data_type()))
                };
                Ok(TableRow {
                    id: text("profile_id").unwrap_or_default(),
                    height_m: number("height_m"),
                    speed_m_per_s: number("speed_m_per_s"),
                    direction_deg: col("direction_deg").map(|_| number("direction_deg")),
                    weight: col("weight").map_or(Ok(1.0), |_| number("weight")),
                    time: text("time"),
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

/// A cell as text: strings, integers (an id), and timestamps and dates in ISO 8601.
fn cell_text(a: &dyn arrow_array::Array, k: usize) -> Option<String> {
    use arrow_array::cast::AsArray;
    use arrow_array::types::{
        Date32Type, Int32Type, Int64Type, TimestampMicrosecondType, TimestampMillisecondType,
        TimestampNanosecondType, TimestampSecondType,
    };
    use arrow_schema::{DataType, TimeUnit};
    if a.is_null(k) {
        return None;
    }
    let seconds = |s: i64| -> String {
        let (days, rest) = (s.div_euclid(86_400), s.rem_euclid(86_400));
        let (y, m, d) = civil_from_days(days);
        format!(
            "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
            rest / 3600,
            rest / 60 % 60,
            rest % 60
        )
    };
    Some(match a.data_type() {
        DataType::Utf8 => a.as_string::<i32>().value(k).to_owned(),
        DataType::LargeUtf8 => a.as_string::<i64>().value(k).to_owned(),
        DataType::Utf8View => a.as_string_view().value(k).to_owned(),
        DataType::Int64 => a.as_primitive::<Int64Type>().value(k).to_string(),
        DataType::Int32 => a.as_primitive::<Int32Type>().value(k).to_string(),
        DataType::Date32 => {
            let (y, m, d) = civil_from_days(i64::from(a.as_primitive::<Date32Type>().value(k)));
            format!("{y:04}-{m:02}-{d:02}")
        }
        DataType::Timestamp(unit, _) => seconds(match unit {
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
        }),
        _ => return None,
    })
}

/// The civil date of a day count from 1970-01-01 (the proleptic Gregorian calendar).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn days_become_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(17_887), (2018, 12, 22));
        assert_eq!(civil_from_days(-1), (1969, 12, 31));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
    }

    #[test]
    fn times_are_read_in_iso_8601_and_as_soundings_write_them() {
        let s = parse_stamp("2018-12-22T12:00:00").unwrap();
        assert_eq!((s.year, s.month, s.day, s.hour), (2018, 12, 22, Some(12)));
        assert_eq!(parse_stamp("2018-12-22 06:00").unwrap().hour, Some(6));
        assert_eq!(parse_stamp("2018-12-22").unwrap().hour, None);
        let w = parse_stamp("181222/1200").unwrap();
        assert_eq!((w.year, w.month, w.hour), (2018, 12, Some(12)));
        assert_eq!(parse_stamp("990101/0000").unwrap().year, 1999);
        for bad in ["", "2018-13-01", "2018-12-22T25", "yesterday", "18122/1200"] {
            assert!(
                parse_stamp(bad).is_none_or(|s| s.hour.is_none() && bad.len() == 10),
                "{bad}"
            );
        }
        assert!(parse_stamp("2018-13-01").is_none());
    }

    #[test]
    fn filters_keep_dates_hours_and_months_and_wrap_a_range_of_months() {
        let f = Filters::parse(
            Some("2018-06-01"),
            Some("2019-02-28"),
            Some("0,12"),
            Some("11-2"),
            ["from", "to", "hours", "months"],
        )
        .unwrap();
        assert_eq!(f.months, vec![1, 2, 11, 12]);
        let at = |y, m, d, h| Stamp {
            year: y,
            month: m,
            day: d,
            hour: h,
        };
        assert!(f.keeps(Some(&at(2018, 12, 22, Some(12)))));
        assert!(f.keeps(Some(&at(2019, 2, 28, Some(0)))));
        assert!(!f.keeps(Some(&at(2019, 3, 1, Some(0)))), "after --to");
        assert!(!f.keeps(Some(&at(2018, 7, 1, Some(0)))), "July");
        assert!(!f.keeps(Some(&at(2018, 12, 22, Some(6)))), "06Z");
        assert!(!f.keeps(Some(&at(2018, 12, 22, None))), "no hour");
        assert!(!f.keeps(None), "no time with filters set");
        assert!(Filters::default().keeps(None));
        for (args, field) in [
            ((Some("2018-6-1"), None, None, None), "from"),
            ((Some("2019-01-01"), Some("2018-01-01"), None, None), "to"),
            ((None, None, Some("24"), None), "hours"),
            ((None, None, None, Some("0-3")), "months"),
        ] {
            let e = Filters::parse(
                args.0,
                args.1,
                args.2,
                args.3,
                ["from", "to", "hours", "months"],
            )
            .unwrap_err()
            .to_string();
            assert!(e.starts_with(field), "{e}");
        }
    }

    fn dir_with(files: &[(&str, &str)]) -> tempfile::TempDir {
        let d = tempfile::tempdir().unwrap();
        for (n, t) in files {
            std::fs::write(d.path().join(n), t).unwrap();
        }
        d
    }

    fn ids(set: &ProfileSet) -> Vec<(String, bool)> {
        set.items()
            .unwrap()
            .map(|i| match i.unwrap() {
                Item::Profile(p) => (p.id, true),
                Item::Skipped { id, .. } => (id, false),
            })
            .collect()
    }

    #[test]
    fn a_long_table_gives_its_profiles_in_order_and_reports_the_bad_ones() {
        let d = dir_with(&[(
            "t.csv",
            "profile_id,height_m,speed_m_per_s,direction_deg,weight,time\n\
             a,1000,8,280,2,2018-12-22T12:00:00\n\
             a,0,3,270,2,2018-12-22T12:00:00\n\
             a,500,5,275,2,2018-12-22T12:00:00\n\
             b,0,3,270,1,2018-12-23T00:00:00\n\
             b,10,x,270,1,2018-12-23T00:00:00\n\
             c,0,3,270,1,2018-12-23T12:00:00\n\
             d,800,3,270,1,2018-12-24T00:00:00\n\
             d,1500,3,270,1,2018-12-24T00:00:00\n\
             e,-120,3,270,1,2018-12-24T12:00:00\n\
             e,0,3,270,1,2018-12-24T12:00:00\n\
             e,900,5,280,1,2018-12-24T12:00:00\n\
             a,0,3,270,1,2018-12-25T00:00:00\n\
             a,10,3,270,1,2018-12-25T00:00:00\n",
        )]);
        let set = ProfileSet::open(&d.path().join("t.csv"), Filters::default()).unwrap();
        assert_eq!(set.format, SetFormat::TableCsv);
        let items: Vec<Item> = set.items().unwrap().map(|i| i.unwrap()).collect();
        let Item::Profile(a) = &items[0] else {
            panic!("{:?}", items[0])
        };
        // sorted by height; the weight and time of the first row
        assert_eq!(a.sounding.heights_m, vec![0.0, 500.0, 1000.0]);
        assert_eq!(a.sounding.directions_deg, vec![270.0, 275.0, 280.0]);
        assert_eq!(a.weight, 2.0);
        assert_eq!(a.time.as_deref(), Some("2018-12-22T12:00Z"));
        let reason = |k: usize| match &items[k] {
            Item::Skipped { reason, .. } => reason.clone(),
            other => panic!("{other:?}"),
        };
        assert!(
            reason(1).contains("row 5: speed_m_per_s = \"x\""),
            "{}",
            reason(1)
        );
        assert!(reason(2).contains("1 usable levels"), "{}", reason(2));
        assert!(reason(3).contains("no wind below 800 m"), "{}", reason(3));
        // a level below the ground is skipped, not the profile
        let Item::Profile(e) = &items[4] else {
            panic!("{:?}", items[4])
        };
        assert_eq!(e.sounding.heights_m, vec![0.0, 900.0]);
        assert_eq!(e.sounding.source.levels_skipped, 1);
        assert!(reason(5).contains("again at row 12"), "{}", reason(5));
        assert_eq!(items.len(), 6);
        // a month filter
        let dec22 =
            Filters::parse(Some("2018-12-22"), Some("2018-12-22"), None, None, ["a"; 4]).unwrap();
        let set = ProfileSet::open(&d.path().join("t.csv"), dec22).unwrap();
        assert_eq!(ids(&set), vec![("a".to_owned(), true)]);
    }

    #[test]
    fn an_igra_sounding_without_an_hour_is_reported_under_an_hour_filter() {
        use crate::config::igra::tests::{header, record};
        let mut text = String::new();
        for (day, hour) in [(1, 0), (2, 99), (3, 12)] {
            text.push_str(&header("X", 2000, 1, day, hour, 2));
            text.push('\n');
            text.push_str(&record((2, 1), 97_000, 100, 90, 10));
            text.push('\n');
            text.push_str(&record((1, 0), 85_000, 1500, 90, 20));
            text.push('\n');
        }
        // RELTIME is written as 1115 by the helper: an unknown HOUR takes its hour (11)
        let text = text.replace("02 99 1115", "02 99 9999");
        let d = dir_with(&[("x.txt", &text)]);
        let midnight = Filters::parse(None, None, Some("0"), None, ["a"; 4]).unwrap();
        let set = ProfileSet::open(&d.path().join("x.txt"), midnight).unwrap();
        assert_eq!(set.format, SetFormat::Igra);
        let items: Vec<Item> = set.items().unwrap().map(|i| i.unwrap()).collect();
        assert_eq!(items.len(), 2, "{items:?}");
        assert!(matches!(&items[0], Item::Profile(p) if p.id == "X:2000010100"));
        assert!(
            matches!(&items[1], Item::Skipped { reason, .. } if reason.contains("no hour")),
            "{:?}",
            items[1]
        );
    }

    #[test]
    fn a_folder_reads_each_file_as_a_profile_and_reports_the_unreadable() {
        let d = dir_with(&[
            ("b.csv", "height_m,speed_m_per_s\n0,3\n1000,8\n"),
            (
                "a.csv",
                "height_m,speed_m_per_s,direction_deg\n0,3,270\n1000,8,300\n",
            ),
            ("c.txt", "not a profile"),
            (".hidden", "x"),
        ]);
        let set = ProfileSet::open(d.path(), Filters::default()).unwrap();
        assert_eq!(set.format, SetFormat::Folder);
        assert_eq!(
            ids(&set),
            vec![
                ("a.csv".to_owned(), true),
                ("b.csv".to_owned(), true),
                ("c.txt".to_owned(), false)
            ]
        );
        // a filter by time: files without a time are reported
        let june = Filters::parse(None, None, None, Some("6"), ["a"; 4]).unwrap();
        let set = ProfileSet::open(d.path(), june).unwrap();
        assert!(ids(&set).iter().all(|(_, ok)| !ok));
    }
}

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

/// The most levels one profile may have: a radiosonde's full ascent at 1 s is ~6,000; a
/// long table's profile of more is refused (its rows are counted, never held).
pub const MAX_LEVELS_PER_PROFILE: usize = 100_000;

/// The longest `profile_id` or `time` cell [bytes].
pub const MAX_TEXT_CELL_BYTES: usize = 256;

/// The largest weight of a profile: weights are relative (a count of hours, a share), and a
/// bound keeps their sum finite over any set (10⁹ · 10⁹ profiles is 10¹⁸).
pub const MAX_WEIGHT: f64 = 1e9;

/// How many rows a reader takes between two checks of the cancel token.
const CHECK_EVERY_ROWS: usize = 4096;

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

impl SetFormat {
    /// Its name, as outputs write it (the serde name: `table_csv`).
    pub fn name(self) -> &'static str {
        match self {
            SetFormat::Folder => "folder",
            SetFormat::Igra => "igra",
            SetFormat::TableCsv => "table_csv",
            SetFormat::TableParquet => "table_parquet",
        }
    }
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
// items are yielded one at a time and never held in bulk (a set holds `Profile`s): boxing
// the large variant would only add an allocation per profile
#[allow(clippy::large_enum_variant)]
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
    /// The soundings' ground: the altitude given (a request sets it from its design), and
    /// NOAA's station list ([`igra::Ground`]).
    #[serde(skip)]
    pub ground: igra::Ground,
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
        } else if !meta.is_file() {
            return Err(Error::config(format!(
                "--profiles {}: not a regular file (a device, FIFO or socket): give a file or \
                 a folder",
                path.display()
            )));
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
            ground: igra::Ground::default(),
        })
    }

    /// The set with NOAA's station list read from `path` (the elevations of IGRA 2
    /// stations, for soundings whose surface has no height).
    ///
    /// # Errors
    /// [`igra::Stations::read`]'s.
    pub fn with_stations(mut self, path: Option<&Path>) -> Result<Self> {
        self.ground.stations = match path {
            Some(p) => Some(std::sync::Arc::new(igra::Stations::read(p)?)),
            None => None,
        };
        Ok(self)
    }

    /// The profiles, one at a time, in the order of the source (filtered).
    ///
    /// # Errors
    /// [`Error::Config`] for a source that cannot be opened; each item an error when the
    /// source cannot be read further (a profile that cannot be used is an
    /// [`Item::Skipped`], not an error).
    pub fn items(&self) -> Result<Box<dyn Iterator<Item = Result<Item>> + Send + '_>> {
        Ok(match self.format {
            SetFormat::Folder => Box::new(folder(&self.path, &self.filters, &self.ground)?),
            SetFormat::Igra => Box::new(igra_items(
                open_text(&self.path)?,
                self.path.display().to_string(),
                &self.filters,
                &self.ground,
            )),
            SetFormat::TableCsv => Box::new(table_csv(&self.path, &self.filters)?),
            SetFormat::TableParquet => Box::new(table_parquet(&self.path, &self.filters)?),
        })
    }
}

fn head(path: &Path) -> Result<String> {
    use std::io::Read;
    let mut buf = Vec::with_capacity(4096);
    crate::input::text::open_regular(path)
        .and_then(|(f, _)| f.take(4096).read_to_end(&mut buf))
        .map_err(|e| {
            Error::config_from(
                format!("--profiles {}: cannot read ({e})", path.display()),
                e,
            )
        })?;
    Ok(String::from_utf8_lossy(&buf).into_owned())
}

/// A text source read a line at a time, each line bounded.
type Lines = std::io::BufReader<crate::input::text::BoundedLines<std::fs::File>>;

fn open_text(path: &Path) -> Result<Lines> {
    use crate::input::text::{open_regular, BoundedLines, MAX_LINE_BYTES};
    open_regular(path)
        .map(|(f, _)| std::io::BufReader::new(BoundedLines::new(f, MAX_LINE_BYTES)))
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
    if !(weight.is_finite() && (0.0..=MAX_WEIGHT).contains(&weight)) {
        return Item::Skipped {
            id,
            time,
            reason: format!(
                "weight = {} is invalid: must be within [0, {}]",
                crate::error::number(weight),
                crate::error::number(MAX_WEIGHT)
            ),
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
    ground: &igra::Ground,
) -> impl Iterator<Item = Result<Item>> + Send + 'a {
    let mut r = IgraReader::new(reader, &name, ground.clone());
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
    ground: &'a igra::Ground,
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
        if let Err(e) = crate::cancel::check() {
            return Some(Err(e));
        }
        let cannot = |reason: String| Item::Skipped {
            id: id.clone(),
            time: None,
            reason,
        };
        // an IGRA 2 station file (often hundreds of MB) is streamed, a sounding read whole
        if head(&file).is_ok_and(|h| igra::looks_like(&h)) {
            match open_text(&file) {
                Ok(lines) => inner = Some(Box::new(igra_items(lines, id, filters, ground))),
                Err(e) => return Some(Ok(cannot(e.reason()))),
            }
            continue;
        }
        let text =
            match crate::input::text::read_whole(&file, crate::input::text::MAX_WHOLE_FILE_BYTES) {
                Ok(b) => String::from_utf8_lossy(&b).into_owned(),
                Err(e) => return Some(Ok(cannot(format!("cannot read ({e})")))),
            };
        match super::wind_file::parse(&text, None, &file.display().to_string(), ground.given_m) {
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
                    reason: e.reason(),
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
        if !(v.is_finite() && (0.0..=super::wind::MAX_PROFILE_SPEED_M_PER_S).contains(&v)) {
            return skip(format!(
                "row {}: speed_m_per_s = {} is invalid: must be within [0, {}]",
                r.row,
                crate::error::number(v),
                super::wind::MAX_PROFILE_SPEED_M_PER_S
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

fn table_csv<'a>(
    path: &Path,
    filters: &'a Filters,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    let name = path.display().to_string();
    let bad = |why: String| Error::config(format!("--profiles {name}: {why}"));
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
            let r = r.map_err(|e| Error::config(format!("--profiles {file}: row {row}: {e}")))?;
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

fn table_parquet<'a>(
    path: &Path,
    filters: &'a Filters,
) -> Result<impl Iterator<Item = Result<Item>> + Send + 'a> {
    use crate::input::columnar::{self, Strings};
    use arrow_array::{Array, RecordBatch};
    let name = path.display().to_string();
    let bad = |why: String| Error::config(format!("--profiles {name}: {why}"));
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
                    "--profiles {file}: cannot read ({e})"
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
        DataType::Date32 => {
            let (y, m, d) = civil_from_days(i64::from(a.as_primitive::<Date32Type>().value(k)));
            Cow::Owned(format!("{y:04}-{m:02}-{d:02}"))
        }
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
        })),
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
    fn a_set_format_is_named_as_its_serde_name() {
        for f in [
            SetFormat::Folder,
            SetFormat::Igra,
            SetFormat::TableCsv,
            SetFormat::TableParquet,
        ] {
            assert_eq!(serde_json::to_value(f).unwrap(), f.name());
        }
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

    /// Every reader stops at the cancel token within a few thousand rows, even where the filters
    /// skip every profile (no item to hand a caller that checks between items).
    #[test]
    fn a_cancelled_read_stops_inside_each_reader() {
        use crate::config::igra::tests::{header, record};
        let mut csv = String::from("profile_id,height_m,speed_m_per_s,time\n");
        let mut igra = String::new();
        for k in 0..20_000 {
            csv.push_str(&format!("p{k},0,3,2000-01-01\np{k},900,6,2000-01-01\n"));
            igra.push_str(&header("X", 2000, 1, 1 + k % 28, 0, 2));
            igra.push('\n');
            igra.push_str(&record((2, 1), 97_000, 100, 90, 10));
            igra.push('\n');
            igra.push_str(&record((1, 0), 85_000, 1500, 90, 20));
            igra.push('\n');
        }
        let parquet = {
            use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
            let n = 40_000;
            let columns: Vec<(&str, ArrayRef)> = vec![
                (
                    "profile_id",
                    std::sync::Arc::new(StringArray::from(
                        (0..n).map(|k| format!("p{}", k / 2)).collect::<Vec<_>>(),
                    )),
                ),
                (
                    "height_m",
                    std::sync::Arc::new(Float64Array::from(
                        (0..n).map(|k| 900.0 * (k % 2) as f64).collect::<Vec<_>>(),
                    )),
                ),
                (
                    "speed_m_per_s",
                    std::sync::Arc::new(Float64Array::from(vec![3.0; n])),
                ),
                (
                    "time",
                    std::sync::Arc::new(StringArray::from(vec!["2000-01-01"; n])),
                ),
            ];
            let batch = RecordBatch::try_from_iter(columns).unwrap();
            let mut out = Vec::new();
            let mut w =
                parquet::arrow::ArrowWriter::try_new(&mut out, batch.schema(), None).unwrap();
            w.write(&batch).unwrap();
            w.close().unwrap();
            out
        };
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("t.csv"), &csv).unwrap();
        std::fs::write(d.path().join("t.parquet"), &parquet).unwrap();
        std::fs::write(d.path().join("x.txt"), &igra).unwrap();
        // no profile passes: June only
        let june = Filters::parse(None, None, None, Some("6"), ["a"; 4]).unwrap();
        for name in ["t.csv", "t.parquet", "x.txt"] {
            let set = ProfileSet::open(&d.path().join(name), june.clone()).unwrap();
            // without a token: read to the end, nothing kept
            assert_eq!(set.items().unwrap().count(), 0, "{name}");
            let token = crate::cancel::Token::new();
            token.cancel();
            let first = crate::cancel::scope(&token, || set.items().unwrap().next());
            assert!(
                matches!(first, Some(Err(Error::Cancelled(_)))),
                "{name}: {first:?}"
            );
        }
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

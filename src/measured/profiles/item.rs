//! What every reader of a profile set yields and shares: a profile or a skipped one and why,
//! the checks every profile passes, the bounds, and the time filters.

use serde::Serialize;
use std::path::Path;

use crate::error::{Error, Result};
use crate::measured::igra::Stamp;
use crate::measured::sounding::Sounding;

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
pub(crate) const CHECK_EVERY_ROWS: usize = 4096;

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

/// A profile's checks beyond its reader's: its lowest level near the ground.
pub(crate) fn usable(s: Sounding, id: String, time: Option<String>, weight: f64) -> Item {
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

/// A text source read a line at a time, each line bounded.
pub(crate) type Lines = std::io::BufReader<crate::input::text::BoundedLines<std::fs::File>>;

pub(crate) fn open_text(path: &Path) -> Result<Lines> {
    use crate::input::text::{open_regular, BoundedLines, MAX_LINE_BYTES};
    open_regular(path)
        .map(|(f, _)| std::io::BufReader::new(BoundedLines::new(f, MAX_LINE_BYTES)))
        .map_err(|e| {
            Error::config_from(
                format!("`profiles` {}: cannot read ({e})", path.display()),
                e,
            )
        })
}

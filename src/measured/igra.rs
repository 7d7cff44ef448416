//! IGRA 2 station files (NOAA's Integrated Global Radiosonde Archive, version 2): decades of
//! soundings of one station in one text file, read one sounding at a time.
//!
//! The columns are NOAA's `igra2-data-format.txt` (1-based, inclusive):
//!
//! | header record | columns | | data record | columns |
//! |---|---|---|---|---|
//! | `#` | 1 | | LVLTYP1 | 1 |
//! | ID | 2–12 | | LVLTYP2 (1 = surface) | 2 |
//! | YEAR | 14–17 | | ETIME | 4–8 |
//! | MONTH | 19–20 | | PRESS [Pa] | 10–15 |
//! | DAY | 22–23 | | GPH [m above sea level] | 17–21 |
//! | HOUR (99 missing) | 25–26 | | TEMP [0.1 °C] | 23–27 |
//! | RELTIME (HHMM, 9999 missing) | 28–31 | | RH [0.1 %] | 29–33 |
//! | NUMLEV | 33–36 | | DPDP [0.1 °C] | 35–39 |
//! | LAT, LON [1e-4 deg] | 56–62, 64–71 | | WDIR [deg], WSPD [0.1 m/s] | 41–45, 47–51 |
//!
//! −9999 is missing, −8888 removed by quality control; either makes the value missing; a flag
//! letter after a pressure or height (columns 16 and 22: `97200B  357B`) is not part of it.
//! Heights are geopotential metres above sea level, speeds tenths of m/s, directions where the
//! wind blows from; the dew point is TEMP − DPDP, else from RH. Most wind levels (LVLTYP1 = 2)
//! have a pressure and no height: theirs is computed ([`super::hypsometry`]).
//!
//! The ground ([`Ground`]): the altitude given, else the station's elevation in NOAA's station
//! list (`igra2-station-list.txt`, [`Stations`]), else the surface record's height; a sounding
//! with none of them is reported, not measured from another level ([`super::sounding`]).
//!
//! The station list's columns (NOAA's `igra2-list-format.txt`, 1-based, inclusive): ID 1–11,
//! LATITUDE 13–20, LONGITUDE 22–30, ELEVATION 32–37 [m; −998.8 missing, −999.9 a floating
//! station], STATE 39–40, NAME 42–71, FSTYEAR 73–76, LSTYEAR 78–81, NOBS 83–88.

use std::collections::HashMap;
use std::io::BufRead;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::sounding::{levels_above_ground, Level, Raw, Sounding, WindFormat};
use crate::error::{Error, Result};

/// Station elevations by IGRA 2 id, from NOAA's station list.
#[derive(Debug, Clone, PartialEq)]
pub struct Stations {
    /// The list's file.
    pub path: PathBuf,
    elevations: HashMap<String, f64>,
}

impl Stations {
    /// Read NOAA's station list at `path` (the module's columns); stations without an
    /// elevation are left out.
    ///
    /// # Errors
    /// [`Error::Config`] naming the file when it cannot be read, a line that is not a station
    /// record (its number), or a list with no station.
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = crate::input::text::read_whole(path, crate::input::text::MAX_WHOLE_FILE_BYTES)
            .map_err(|e| {
                Error::config_from(
                    format!("`stations` {}: cannot read ({e})", path.display()),
                    e,
                )
            })?;
        Self::parse(&String::from_utf8_lossy(&bytes), path)
    }

    /// The list in `text` (named `path` in messages).
    ///
    /// # Errors
    /// As [`Stations::read`].
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let mut elevations = HashMap::new();
        for (k, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let id = line.get(0..11).map(str::trim).unwrap_or("");
            let cell = |a: usize, b: usize| {
                line.get(a - 1..b.min(line.len()))
                    .and_then(|t| t.trim().parse::<f64>().ok())
            };
            let (Some(_), Some(_)) = (cell(13, 20), cell(22, 30)) else {
                return Err(Error::config(format!(
                    "`stations` {} line {}: not a station record (ID in columns 1–11, \
                     LATITUDE 13–20, LONGITUDE 22–30, ELEVATION 32–37)",
                    path.display(),
                    k + 1
                )));
            };
            if id.is_empty() {
                continue;
            }
            if let Some(e) = cell(32, 37).filter(|&e| e > -998.0) {
                elevations.insert(id.to_owned(), e);
            }
        }
        if elevations.is_empty() {
            return Err(Error::config(format!(
                "`stations` {}: no station with an elevation",
                path.display()
            )));
        }
        Ok(Self {
            path: path.to_path_buf(),
            elevations,
        })
    }

    /// The elevation of station `id` [m above sea level], if listed.
    pub fn elevation_m(&self, id: &str) -> Option<f64> {
        self.elevations.get(id).copied()
    }
}

/// Where an IGRA 2 sounding's ground comes from: the altitude given (for every sounding),
/// else the station list's elevation of its station, else its surface record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ground {
    /// The ground given [m above sea level].
    pub given_m: Option<f64>,
    /// NOAA's station list.
    pub stations: Option<Arc<Stations>>,
}

impl Ground {
    /// The ground of a sounding of `station`, when given or listed.
    pub fn of(&self, station: &str) -> Option<f64> {
        self.given_m
            .or_else(|| self.stations.as_ref()?.elevation_m(station))
    }
}

/// The date and hour of one sounding (UTC).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Stamp {
    /// Year.
    pub year: i32,
    /// Month, 1–12.
    pub month: u32,
    /// Day, 1–31.
    pub day: u32,
    /// Hour, 0–23, when known.
    pub hour: Option<u32>,
}

impl serde::Serialize for Stamp {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl std::fmt::Display for Stamp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:04}-{:02}-{:02}", self.year, self.month, self.day)?;
        if let Some(h) = self.hour {
            write!(f, "T{h:02}:00Z")?;
        }
        Ok(())
    }
}

/// Whether `line` is an IGRA 2 header record: `#`, an 11-character station id, and a year,
/// month, day and hour in their columns.
pub fn is_header(line: &str) -> bool {
    line.len() >= 36
        && line.starts_with('#')
        && int(line, 14, 17).is_some()
        && int(line, 19, 20).is_some()
        && int(line, 22, 23).is_some()
        && int(line, 33, 36).is_some()
}

/// The integer in columns `a..=b` (1-based), None when blank or not a number (spaces around
/// it, an optional sign; read byte by byte: the reader's hot path, ~10 fields a record).
fn int(line: &str, a: usize, b: usize) -> Option<i64> {
    let field = line.as_bytes().get(a - 1..b.min(line.len()))?;
    let mut digits = field.iter().skip_while(|c| **c == b' ').peekable();
    let negative = digits.next_if_eq(&&b'-').is_some();
    if !negative {
        digits.next_if_eq(&&b'+');
    }
    let mut value: i64 = 0;
    let mut any = false;
    let mut ended = false;
    for &c in digits {
        match c {
            b'0'..=b'9' if !ended => {
                value = value.checked_mul(10)?.checked_add(i64::from(c - b'0'))?;
                any = true;
            }
            b' ' => ended = true,
            _ => return None,
        }
    }
    any.then_some(if negative { -value } else { value })
}

/// A value of a data record: None for −9999 (missing), −8888 (removed by quality control) or a
/// blank or unreadable field.
fn measured(line: &str, a: usize, b: usize) -> Option<f64> {
    let v = int(line, a, b)?;
    (v != -9999 && v != -8888 && v > -8888).then_some(v as f64)
}

/// One sounding's header.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// The station's IGRA 2 identifier (`USM00072357`).
    pub station: String,
    /// When.
    pub stamp: Stamp,
    /// Data records that follow.
    pub levels: usize,
    /// Latitude [deg], when given.
    pub latitude_deg: Option<f64>,
    /// Longitude [deg], when given.
    pub longitude_deg: Option<f64>,
}

impl Header {
    /// The header in `line`, or why it is not one (naming `line_number`).
    fn parse(line: &str, line_number: usize) -> std::result::Result<Header, String> {
        if !is_header(line) {
            return Err(format!(
                "line {line_number}: not an IGRA 2 header record (# ID YEAR MONTH DAY HOUR \
                 RELTIME NUMLEV in columns 1–36)"
            ));
        }
        let year = int(line, 14, 17).unwrap_or(0) as i32;
        let month = int(line, 19, 20).unwrap_or(0) as u32;
        let day = int(line, 22, 23).unwrap_or(0) as u32;
        if !(1..=12).contains(&month) || !(1..=31).contains(&day) {
            return Err(format!(
                "line {line_number}: date {year}-{month:02}-{day:02} is not a date"
            ));
        }
        let hour = int(line, 25, 26)
            .filter(|&h| (0..24).contains(&h))
            .or_else(|| int(line, 28, 31).filter(|&r| r != 9999).map(|r| r / 100))
            .filter(|&h| (0..24).contains(&h))
            .map(|h| h as u32);
        let levels = int(line, 33, 36).unwrap_or(-1);
        if levels < 0 {
            return Err(format!("line {line_number}: NUMLEV {levels} is negative"));
        }
        let degrees = |a, b| {
            int(line, a, b)
                .filter(|&v| v != -99999 && v != -999999 && v != -9999999)
                .map(|v| v as f64 / 1e4)
        };
        Ok(Header {
            station: line.get(1..12).unwrap_or("").trim().to_owned(),
            stamp: Stamp {
                year,
                month,
                day,
                hour,
            },
            levels: levels as usize,
            latitude_deg: degrees(56, 62),
            longitude_deg: degrees(64, 71),
        })
    }

    /// The profile id: `STATION:YYYYMMDDHH` (`99` for an unknown hour).
    pub fn id(&self) -> String {
        let s = &self.stamp;
        format!(
            "{}:{:04}{:02}{:02}{}",
            self.station,
            s.year,
            s.month,
            s.day,
            s.hour.map_or("99".to_owned(), |h| format!("{h:02}"))
        )
    }
}

/// One sounding of an IGRA 2 file: its header and its profile, or why it cannot be used.
pub struct IgraSounding {
    /// The header (None when the header record itself is broken).
    pub header: Option<Header>,
    /// The profile, or why not (too few usable levels, a record cut short).
    pub profile: std::result::Result<Sounding, String>,
}

/// The soundings of an IGRA 2 file read from `reader`, one at a time (a decade of soundings
/// is never held at once); `name` names the file in messages.
pub struct IgraReader<R: BufRead> {
    lines: std::iter::Enumerate<std::io::Lines<R>>,
    pending: Option<(usize, String)>,
    name: String,
    ground: Ground,
}

impl<R: BufRead> IgraReader<R> {
    /// The reader of `reader`, the file `name`, its soundings' heights above `ground`.
    pub fn new(reader: R, name: &str, ground: Ground) -> Self {
        Self {
            lines: reader.lines().enumerate(),
            pending: None,
            name: name.to_owned(),
            ground,
        }
    }

    fn next_line(&mut self) -> Option<Result<(usize, String)>> {
        if let Some(p) = self.pending.take() {
            return Some(Ok(p));
        }
        let (k, line) = self.lines.next()?;
        // a file of soundings the filters skip is read here to its end: the cancel token is
        // checked on the way
        if (k + 1).is_multiple_of(4096) {
            if let Err(e) = crate::cancel::check() {
                return Some(Err(e));
            }
        }
        Some(
            line.map(|l| (k + 1, l))
                .map_err(|e| Error::config_from(format!("{}: cannot read ({e})", self.name), e)),
        )
    }

    /// The next sounding whose header `keep` accepts (skipping the others' data records);
    /// None at the end of the file.
    ///
    /// # Errors
    /// [`Error::Config`] for a file that cannot be read further.
    pub fn next_kept(&mut self, keep: &dyn Fn(&Header) -> bool) -> Option<Result<IgraSounding>> {
        loop {
            let (n, line) = match self.next_line()? {
                Ok(x) => x,
                Err(e) => return Some(Err(e)),
            };
            if line.trim().is_empty() {
                continue;
            }
            let header = match Header::parse(&line, n) {
                Ok(h) => h,
                Err(why) => {
                    // a stray line: skip to the next header record
                    if let Err(e) = self.skip_to_header() {
                        return Some(Err(e));
                    }
                    return Some(Ok(IgraSounding {
                        header: None,
                        profile: Err(why),
                    }));
                }
            };
            let wanted = keep(&header);
            let mut raw = Raw {
                levels: Vec::with_capacity(if wanted { header.levels } else { 0 }),
                station: Some(header.station.clone()),
                time: Some(header.stamp.to_string()),
                station_elevation_m: None,
                marks_surface: true,
            };
            let mut found = 0;
            let mut surface_seen = false;
            let mut needs_heights = false;
            let mut text = String::new();
            while found < header.levels {
                let (m, data) = match self.next_line() {
                    None => break,
                    Some(Ok(x)) => x,
                    Some(Err(e)) => return Some(Err(e)),
                };
                if data.starts_with('#') {
                    self.pending = Some((m, data));
                    break;
                }
                found += 1;
                if !wanted {
                    continue;
                }
                text.push_str(&data);
                text.push('\n');
                let surface = !surface_seen && int(&data, 2, 2) == Some(1);
                surface_seen |= surface;
                let pressure_pa = measured(&data, 10, 15).filter(|&p| p > 0.0);
                let height_msl_m = measured(&data, 17, 21);
                let speed_m_per_s = measured(&data, 47, 51).map(|v| v / 10.0);
                let direction_deg = measured(&data, 41, 45);
                // a wind level given by pressure alone (not a mandatory level below ground)
                needs_heights |= pressure_pa.is_some()
                    && height_msl_m.is_none()
                    && speed_m_per_s.is_some()
                    && direction_deg.is_some();
                raw.levels.push(Level {
                    pressure_pa,
                    height_msl_m,
                    speed_m_per_s,
                    direction_deg,
                    surface,
                    ..Level::default()
                });
            }
            // the temperatures and dew points only where a height is to be computed
            if wanted && needs_heights {
                for (level, data) in raw.levels.iter_mut().zip(text.lines()) {
                    let t = measured(data, 23, 27).map(|t| t / 10.0);
                    level.temperature_c = t;
                    level.dew_point_c = t.and_then(|t| match measured(data, 35, 39) {
                        Some(dpdp) => Some(t - dpdp / 10.0),
                        None => measured(data, 29, 33)
                            .and_then(|rh| super::hypsometry::dew_point_c(t, rh / 10.0)),
                    });
                }
            }
            if !wanted {
                continue;
            }
            let profile = if found < header.levels {
                Err(format!(
                    "the header says {} levels and {found} follow",
                    header.levels
                ))
            } else {
                let checksum = crate::input::fnv1a64(line.bytes().chain(text.bytes()));
                let ground = self.ground.of(&header.station);
                levels_above_ground(raw, ground, &|why| Error::config(why))
                    .map(|mut s| {
                        s.source.format = WindFormat::Igra;
                        s.source.checksum_fnv1a64 = format!("{checksum:016x}");
                        s
                    })
                    .map_err(|e| e.reason())
            };
            return Some(Ok(IgraSounding {
                header: Some(header),
                profile,
            }));
        }
    }

    fn skip_to_header(&mut self) -> Result<()> {
        loop {
            match self.next_line() {
                None => return Ok(()),
                Some(Err(e)) => return Err(e),
                Some(Ok((n, l))) => {
                    if l.starts_with('#') {
                        self.pending = Some((n, l));
                        return Ok(());
                    }
                }
            }
        }
    }
}

/// Whether the text at the start of a file is IGRA 2: its first non-blank line is a header.
pub fn looks_like(text: &str) -> bool {
    text.lines()
        .find(|l| !l.trim().is_empty())
        .is_some_and(is_header)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A data record written column by column from the format's table (1-based columns).
    pub(crate) fn record(
        lvltyp: (u8, u8),
        pressure_pa: i64,
        gph_m: i64,
        wdir_deg: i64,
        wspd_tenths: i64,
    ) -> String {
        // LVLTYP1 1, LVLTYP2 2, ETIME 4-8, PRESS 10-15, PFLAG 16, GPH 17-21, ZFLAG 22,
        // TEMP 23-27, TFLAG 28, RH 29-33, DPDP 35-39, WDIR 41-45, WSPD 47-51
        format!(
            "{}{} {:>5} {:>6} {:>5} {:>5} {:>5} {:>5} {:>5} {:>5}",
            lvltyp.0,
            lvltyp.1,
            -9999,
            pressure_pa,
            gph_m,
            -9999,
            -9999,
            -9999,
            wdir_deg,
            wspd_tenths
        )
    }

    pub(crate) fn header(id: &str, y: i32, m: u32, d: u32, h: u32, n: usize) -> String {
        // # 1, ID 2-12, YEAR 14-17, MONTH 19-20, DAY 22-23, HOUR 25-26, RELTIME 28-31,
        // NUMLEV 33-36, P_SRC 38-45, NP_SRC 47-54, LAT 56-62, LON 64-71
        format!(
            "#{id:<11} {y:04} {m:02} {d:02} {h:02} {:04} {n:>4} {:<8} {:<8} {:>7} {:>8}",
            1115, "ncdc-gts", "ncdc-gts", 352167, -974408
        )
    }

    #[test]
    fn fields_are_integers_with_spaces_and_a_sign_or_nothing() {
        assert_eq!(int("  -9999 ", 1, 8), Some(-9999));
        assert_eq!(int("97200B", 1, 5), Some(97200));
        assert_eq!(int("  +12", 1, 5), Some(12));
        assert_eq!(int("  1 2", 1, 5), None);
        assert_eq!(int("     ", 1, 5), None);
        assert_eq!(int("  -  ", 1, 5), None);
        assert_eq!(int(" 12B ", 1, 5), None);
        assert_eq!(int("99999999999999999999", 1, 20), None);
        assert_eq!(int("12", 1, 5), Some(12), "a line shorter than the field");
        assert_eq!(int("12", 4, 5), None);
    }

    #[test]
    fn the_record_writer_puts_each_field_in_its_columns() {
        let r = record((2, 1), 97_000, 357, 200, 51);
        assert_eq!(&r[0..1], "2");
        assert_eq!(&r[1..2], "1");
        assert_eq!(r[9..15].trim(), "97000");
        assert_eq!(r[16..21].trim(), "357");
        assert_eq!(r[40..45].trim(), "200");
        assert_eq!(r[46..51].trim(), "51");
        let h = header("USM00072357", 2018, 12, 22, 12, 7);
        assert_eq!(&h[1..12], "USM00072357");
        assert_eq!(&h[13..17], "2018");
        assert_eq!(&h[24..26], "12");
        assert_eq!(h[32..36].trim(), "7");
        assert_eq!(h[55..62].trim(), "352167");
        assert_eq!(h[63..71].trim(), "-974408");
    }

    #[test]
    fn soundings_are_read_one_by_one_in_metres_above_the_surface_level() {
        let text = [
            header("USM00072357", 2018, 12, 22, 12, 6),
            record((1, 0), 100_000, 111, -9999, -9999), // 1000 hPa below ground: no wind
            record((2, 1), 97_000, 357, 200, 51),       // the surface
            record((1, 0), 92_500, 790, 210, -8888),    // speed removed by QC
            record((3, 0), -9999, 1000, 240, 105),      // a height-only wind level
            record((1, 0), 85_000, 1457, 250, 150),
            record((1, 0), 85_000, 1457, 255, 160), // a duplicate height: skipped
            header("USM00072357", 2018, 12, 23, 0, 1),
            record((2, 1), 97_100, 357, 0, 0),
        ]
        .join("\n");
        let mut r = IgraReader::new(text.as_bytes(), "t.txt", Ground::default());
        let first = r.next_kept(&|_| true).unwrap().unwrap();
        let h = first.header.unwrap();
        assert_eq!(h.id(), "USM00072357:2018122212");
        assert_eq!(h.stamp.to_string(), "2018-12-22T12:00Z");
        assert_eq!(h.latitude_deg, Some(35.2167));
        let s = first.profile.unwrap();
        // worked by hand: ground 357 m; 1000 m and 1457 m above sea level
        assert_eq!(s.heights_m, vec![0.0, 643.0, 1100.0]);
        assert_eq!(s.speeds_m_per_s, vec![5.1, 10.5, 15.0]);
        assert_eq!(s.directions_deg, vec![200.0, 240.0, 250.0]);
        assert_eq!(s.source.station_elevation_m, Some(357.0));
        assert_eq!(s.source.format, WindFormat::Igra);
        assert_eq!(s.source.levels_skipped, 3);
        // the second has one level: reported, not dropped
        let second = r.next_kept(&|_| true).unwrap().unwrap();
        assert!(second.profile.unwrap_err().contains("usable levels"));
        assert!(r.next_kept(&|_| true).is_none());
    }

    #[test]
    fn a_cut_record_and_a_stray_line_are_reported_and_the_rest_read() {
        let text = [
            header("X", 2000, 1, 1, 0, 3),
            record((2, 1), 97_000, 100, 90, 10),
            "garbage".to_owned(),
            header("X", 2000, 1, 2, 0, 2),
            record((2, 1), 97_000, 100, 90, 10),
            record((1, 0), 85_000, 1500, 90, 20),
        ]
        .join("\n");
        let mut r = IgraReader::new(text.as_bytes(), "t.txt", Ground::default());
        let a = r.next_kept(&|_| true).unwrap().unwrap();
        // "garbage" counts as a data record (with no values); the next header cuts the third
        assert_eq!(
            a.profile.unwrap_err(),
            "the header says 3 levels and 2 follow"
        );
        let mut ok = 0;
        while let Some(s) = r.next_kept(&|_| true) {
            if s.unwrap().profile.is_ok() {
                ok += 1;
            }
        }
        assert_eq!(ok, 1, "the second sounding is read");
        // a header cut short by the next one
        let text = [
            header("X", 2000, 1, 1, 0, 5),
            record((2, 1), 97_000, 100, 90, 10),
            header("X", 2000, 1, 2, 0, 2),
            record((2, 1), 97_000, 100, 90, 10),
            record((1, 0), 85_000, 1500, 90, 20),
        ]
        .join("\n");
        let mut r = IgraReader::new(text.as_bytes(), "t.txt", Ground::default());
        let a = r.next_kept(&|_| true).unwrap().unwrap();
        assert_eq!(
            a.profile.unwrap_err(),
            "the header says 5 levels and 1 follow"
        );
        assert!(r.next_kept(&|_| true).unwrap().unwrap().profile.is_ok());
    }

    #[test]
    fn a_sounding_left_out_by_the_filter_is_not_decoded() {
        let text = [
            header("X", 2000, 1, 1, 0, 2),
            record((2, 1), 97_000, 100, 90, 10),
            record((1, 0), 85_000, 1500, 90, 20),
            header("X", 2000, 7, 1, 12, 2),
            record((2, 1), 97_000, 100, 90, 10),
            record((1, 0), 85_000, 1500, 90, 20),
        ]
        .join("\n");
        let mut r = IgraReader::new(text.as_bytes(), "t.txt", Ground::default());
        let july = r.next_kept(&|h| h.stamp.month == 7).unwrap().unwrap();
        assert_eq!(july.header.unwrap().stamp.hour, Some(12));
        assert!(r.next_kept(&|h| h.stamp.month == 7).is_none());
    }
}

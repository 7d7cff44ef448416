//! Measured wind profiles as they come: a CSV table, a University of Wyoming TEXT:LIST sounding
//! (with or without the HTML page around it) or an SPC/SHARPpy `%RAW%` sounding, read into
//! heights above ground, speeds and directions, with a record of where they came from.
//!
//! Conventions (README, "Measured winds"):
//! - Wyoming and SPC heights (HGHT) are geopotential metres above sea level; a height above
//!   ground is HGHT minus the surface level's HGHT, the surface level being the first with a
//!   wind. The station elevation (Wyoming's "Station elevation", else the surface HGHT) is
//!   recorded and becomes the site's ground altitude unless the user set one.
//! - Speeds are knots (SKNT, WSPD): 1 kt = 1852/3600 m/s exactly. Directions (DRCT, WDIR) are
//!   where the wind blows *from*, degrees clockwise from north.
//! - A level with a missing height, speed or direction (blank, or −9999 and below) is skipped,
//!   as are mandatory levels below the ground (no wind before the surface level); a level not
//!   above the one before (a duplicate height) is skipped, keeping the first; levels above
//!   11 km above sea level, where the model's atmosphere ends, are cut off and the record says
//!   so.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::{Error, Result};

/// Metres per second in one knot.
pub const M_PER_S_PER_KNOT: f64 = 1852.0 / 3600.0;

/// The top of the model's atmosphere [m above sea level]: sounding levels above it are cut.
pub const SOUNDING_TOP_M: f64 = 11_000.0;

/// The format of a measured profile file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WindFormat {
    /// `height_m,speed_m_per_s[,direction_deg]`, heights above ground.
    Csv,
    /// University of Wyoming TEXT:LIST (PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT …).
    Wyoming,
    /// SPC / SHARPpy `%TITLE%` … `%RAW%` LEVEL, HGHT, TEMP, DWPT, WDIR, WSPD … `%END%`.
    Spc,
    /// NOAA IGRA 2 station file ([`super::igra`]); as one profile, a file of one sounding.
    Igra,
}

impl WindFormat {
    /// Every format, by name, for messages and the command line.
    pub const NAMES: [&'static str; 4] = ["csv", "wyoming", "spc", "igra"];

    /// The format a file's text is in: SPC if it has a `%RAW%` line, Wyoming if it has the
    /// TEXT:LIST header (a line naming PRES, HGHT and SKNT), CSV otherwise.
    pub fn detect(text: &str) -> WindFormat {
        if super::igra::looks_like(text) {
            WindFormat::Igra
        } else if text.lines().any(|l| l.trim() == "%RAW%") {
            WindFormat::Spc
        } else if text.lines().any(is_wyoming_header) {
            WindFormat::Wyoming
        } else {
            WindFormat::Csv
        }
    }
}

impl std::fmt::Display for WindFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            WindFormat::Csv => "csv",
            WindFormat::Wyoming => "wyoming",
            WindFormat::Spc => "spc",
            WindFormat::Igra => "igra",
        })
    }
}

impl std::str::FromStr for WindFormat {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "csv" => Ok(WindFormat::Csv),
            "wyoming" => Ok(WindFormat::Wyoming),
            "spc" => Ok(WindFormat::Spc),
            "igra" => Ok(WindFormat::Igra),
            _ => Err(Error::config(format!(
                "wind_format \"{s}\" is not one of {}",
                WindFormat::NAMES.join(", ")
            ))),
        }
    }
}

/// Where a measured profile came from: what every output records of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileSource {
    /// The file's format.
    pub format: WindFormat,
    /// FNV-1a 64-bit checksum of the file's bytes, in hex.
    pub checksum_fnv1a64: String,
    /// The station (identifier and number as the file gives them), if it says.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station: Option<String>,
    /// The observation time as the file writes it, if it says.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<String>,
    /// The station elevation [m above sea level] (soundings only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station_elevation_m: Option<f64>,
    /// Levels read into the profile.
    pub levels_used: usize,
    /// Levels skipped: missing values, below the ground, duplicate heights (levels cut off
    /// above [`SOUNDING_TOP_M`] are not counted).
    pub levels_skipped: usize,
    /// Set when levels above [`SOUNDING_TOP_M`] were cut off: the height above ground of the
    /// cut [m].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cut_above_m: Option<f64>,
}

/// A profile read from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Sounding {
    /// Heights above ground [m], strictly increasing.
    pub heights_m: Vec<f64>,
    /// Speeds [m/s].
    pub speeds_m_per_s: Vec<f64>,
    /// Directions the wind blows from [deg clockwise from north], one per height, or empty
    /// when the file gives none.
    pub directions_deg: Vec<f64>,
    /// Where it came from.
    pub source: ProfileSource,
}

impl Sounding {
    /// Its levels without spare capacity (a set held in memory, [`crate::climate`]).
    pub fn shrink_to_fit(&mut self) {
        self.heights_m.shrink_to_fit();
        self.speeds_m_per_s.shrink_to_fit();
        self.directions_deg.shrink_to_fit();
    }
}

/// FNV-1a, 64 bits, over `bytes`.
pub(crate) fn fnv1a64(bytes: impl IntoIterator<Item = u8>) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        hash = (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
    }
    hash
}

/// Read the profile in `path`, in `format` or the one detected from its content.
///
/// # Errors
/// [`Error::Config`] naming the file for one that cannot be read, and as [`parse`].
pub fn read(path: &Path, format: Option<WindFormat>) -> Result<Sounding> {
    let bytes = crate::input::text::read_whole(path, crate::input::text::MAX_WHOLE_FILE_BYTES)
        .map_err(|e| {
            Error::config_from(
                format!("wind profile {}: cannot read ({e})", path.display()),
                e,
            )
        })?;
    let text = String::from_utf8_lossy(&bytes);
    parse(&text, format, &path.display().to_string())
}

/// Parse a profile from `text` (named `name` in messages), in `format` or the detected one.
///
/// # Errors
/// [`Error::Config`] naming the file and the row for a CSV that lacks a column or has a cell
/// that is not a number, and for a sounding with no table or fewer than two usable levels.
pub fn parse(text: &str, format: Option<WindFormat>, name: &str) -> Result<Sounding> {
    let format = format.unwrap_or_else(|| WindFormat::detect(text));
    let bad = |why: String| Error::config(format!("wind profile {name}: {why}"));
    let checksum = format!("{:016x}", fnv1a64(text.bytes()));
    let mut sounding = match format {
        WindFormat::Csv => parse_csv(text, &bad)?,
        WindFormat::Wyoming => levels_above_ground(wyoming(text, &bad)?, &bad)?,
        WindFormat::Spc => levels_above_ground(spc(text, &bad)?, &bad)?,
        WindFormat::Igra => return one_igra_sounding(text, &bad),
    };
    sounding.source.format = format;
    sounding.source.checksum_fnv1a64 = checksum;
    Ok(sounding)
}

/// The one sounding of an IGRA 2 file given as a single profile.
fn one_igra_sounding(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Sounding> {
    let mut reader = super::igra::IgraReader::new(text.as_bytes(), "");
    let first = reader
        .next_kept(&|_| true)
        .ok_or_else(|| bad("no IGRA 2 sounding".into()))??;
    let s = first.profile.map_err(bad)?;
    let soundings = text.lines().filter(|l| super::igra::is_header(l)).count();
    if soundings > 1 {
        return Err(bad(format!(
            "an IGRA 2 file of {soundings} soundings: --profiles reads them all; a single \
             wind profile is a file of one"
        )));
    }
    Ok(s)
}

impl Sounding {
    /// No levels yet, and a source that [`parse`] completes.
    pub(super) fn empty() -> Self {
        Sounding {
            heights_m: Vec::new(),
            speeds_m_per_s: Vec::new(),
            directions_deg: Vec::new(),
            source: ProfileSource {
                format: WindFormat::Csv,
                checksum_fnv1a64: String::new(),
                station: None,
                time: None,
                station_elevation_m: None,
                levels_used: 0,
                levels_skipped: 0,
                cut_above_m: None,
            },
        }
    }
}

fn parse_csv(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Sounding> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| bad(format!("no header ({e})")))?
        .clone();
    let column = |name: &str| header.iter().position(|h| h == name);
    let need = |name: &str| {
        column(name).ok_or_else(|| {
            bad(format!(
                "no column {name} (the columns are height_m,speed_m_per_s and optionally \
                 direction_deg; or a Wyoming or SPC sounding, --wind-format wyoming|spc)"
            ))
        })
    };
    let (hc, vc, dc) = (
        need("height_m")?,
        need("speed_m_per_s")?,
        column("direction_deg"),
    );
    let mut s = Sounding::empty();
    for (k, record) in reader.records().enumerate() {
        let row = k + 1;
        let record = record.map_err(|e| bad(format!("row {row}: {e}")))?;
        let cell = |c: usize, name: &str| -> Result<f64> {
            let text = record.get(c).unwrap_or("");
            text.parse::<f64>()
                .map_err(|_| bad(format!("row {row}: {name} = \"{text}\" is not a number")))
        };
        s.heights_m.push(cell(hc, "height_m")?);
        s.speeds_m_per_s.push(cell(vc, "speed_m_per_s")?);
        if let Some(dc) = dc {
            let d = cell(dc, "direction_deg")?;
            if !(0.0..=360.0).contains(&d) {
                return Err(bad(format!(
                    "row {row}: direction_deg = {} is invalid: must be within [0, 360]",
                    crate::error::number(d)
                )));
            }
            s.directions_deg.push(d);
        }
    }
    s.source.levels_used = s.heights_m.len();
    Ok(s)
}

/// One level of a sounding as the file gives it: height above sea level, speed (converted
/// to m/s from the file's unit), direction; None where a value is missing.
pub(super) struct Level {
    pub(super) height_msl_m: Option<f64>,
    pub(super) speed_m_per_s: Option<f64>,
    pub(super) direction_deg: Option<f64>,
}

/// A sounding's levels and what the file says of itself.
pub(super) struct Raw {
    pub(super) levels: Vec<Level>,
    pub(super) station: Option<String>,
    pub(super) time: Option<String>,
    pub(super) station_elevation_m: Option<f64>,
    /// The surface level's height when the file marks one (IGRA 2's LVLTYP2 = 1), else the
    /// first level with a wind is the surface.
    pub(super) surface_msl_m: Option<f64>,
}

/// A number, or None for a blank or missing value (−9999 and below, or not a number).
fn value(text: &str) -> Option<f64> {
    let v = text.trim().parse::<f64>().ok()?;
    (v.is_finite() && v > -9990.0).then_some(v)
}

fn is_wyoming_header(line: &str) -> bool {
    let words: Vec<&str> = line.split_whitespace().collect();
    ["PRES", "HGHT", "SKNT", "DRCT"]
        .iter()
        .all(|w| words.contains(w))
}

fn wyoming(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Raw> {
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .position(|l| is_wyoming_header(l))
        .ok_or_else(|| bad("no Wyoming TEXT:LIST header (PRES HGHT … DRCT SKNT)".into()))?;
    let header = lines[start];
    // Each column is 7 characters wide and right-aligned: a field ends where its name does.
    let field = |name: &str| {
        header.find(name).map(|i| {
            let end = i + name.len();
            (end.saturating_sub(7), end)
        })
    };
    let (Some(hg), Some(dr), Some(sk)) = (field("HGHT"), field("DRCT"), field("SKNT")) else {
        return Err(bad("the Wyoming header lacks HGHT, DRCT or SKNT".into()));
    };
    let cut = |line: &str, (a, b): (usize, usize)| -> Option<f64> {
        line.get(a.min(line.len())..b.min(line.len()))
            .and_then(value)
    };
    // a page (HTML) closes its table with </PRE>: one without it was cut short, and would
    // read as a shorter sounding than it is
    let html = text.contains("<PRE>") || text.contains("<pre>");
    if html
        && !lines[start..]
            .iter()
            .any(|l| l.contains("</PRE>") || l.contains("</pre>"))
    {
        return Err(bad(
            "the page ends inside its table (no </PRE> after the levels): it was cut short; \
             save the whole page"
                .into(),
        ));
    }
    let mut levels = Vec::new();
    for line in lines[start + 1..].iter() {
        let t = line.trim();
        if t.is_empty()
            || t.starts_with('-')
            || t.chars()
                .all(|c| c.is_alphabetic() || c.is_whitespace() || c == '/' || c == '%')
        {
            // the dashes, the units line (hPa m C …), blank lines
            if levels.is_empty() {
                continue;
            }
            break;
        }
        if !t.starts_with(|c: char| c.is_ascii_digit() || c == '.' || c == '-') {
            break; // </PRE>, "Station information …"
        }
        levels.push(Level {
            height_msl_m: cut(line, hg),
            speed_m_per_s: cut(line, sk).map(|v| v * M_PER_S_PER_KNOT),
            direction_deg: cut(line, dr),
        });
    }
    let info = |key: &str| -> Option<String> {
        lines.iter().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == key).then(|| v.trim().to_owned())
        })
    };
    let station = match (info("Station identifier"), info("Station number")) {
        (Some(id), Some(n)) => Some(format!("{id} {n}")),
        (a, b) => a.or(b),
    }
    .or_else(|| title(text));
    Ok(Raw {
        levels,
        station,
        time: info("Observation time"),
        station_elevation_m: info("Station elevation").and_then(|v| value(&v)),
        surface_msl_m: None,
    })
}

/// The `<H2>` title of a Wyoming page ("72357 OUN Norman Observations at 12Z 22 Dec 2018").
fn title(text: &str) -> Option<String> {
    let a = text.find("<H2>")? + 4;
    let b = a + text[a..].find("</H2>")?;
    Some(text[a..b].trim().to_owned())
}

fn spc(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Raw> {
    let lines: Vec<&str> = text.lines().collect();
    let raw = lines
        .iter()
        .position(|l| l.trim() == "%RAW%")
        .ok_or_else(|| bad("no %RAW% section".into()))?;
    // %TITLE% is followed by " STN YYMMDD/HHMM [lat,lon]"
    let (station, time) = lines
        .iter()
        .position(|l| l.trim() == "%TITLE%")
        .and_then(|i| lines.get(i + 1))
        .map(|l| {
            let mut w = l.split_whitespace();
            (w.next().map(str::to_owned), w.next().map(str::to_owned))
        })
        .unwrap_or((None, None));
    if !lines[raw + 1..].iter().any(|l| l.trim() == "%END%") {
        return Err(bad(
            "the %RAW% section has no %END%: the file was cut short".into(),
        ));
    }
    let mut levels = Vec::new();
    for (k, line) in lines[raw + 1..].iter().enumerate() {
        let t = line.trim();
        if t == "%END%" {
            break;
        }
        if t.is_empty() {
            continue;
        }
        let cells: Vec<&str> = t.split(',').collect();
        if cells.len() < 6 {
            return Err(bad(format!(
                "%RAW% line {}: {} values where LEVEL, HGHT, TEMP, DWPT, WDIR, WSPD are 6",
                k + 1,
                cells.len()
            )));
        }
        levels.push(Level {
            height_msl_m: value(cells[1]),
            direction_deg: value(cells[4]),
            speed_m_per_s: value(cells[5]).map(|v| v * M_PER_S_PER_KNOT),
        });
    }
    Ok(Raw {
        levels,
        station,
        time,
        station_elevation_m: None,
        surface_msl_m: None,
    })
}

/// A sounding's levels as a profile above ground (the module's conventions).
pub(super) fn levels_above_ground(raw: Raw, bad: &dyn Fn(String) -> Error) -> Result<Sounding> {
    let mut s = Sounding::empty();
    let mut surface: Option<f64> = raw.surface_msl_m;
    let mut skipped = 0;
    for level in &raw.levels {
        let (Some(h), Some(v), Some(d)) =
            (level.height_msl_m, level.speed_m_per_s, level.direction_deg)
        else {
            skipped += 1;
            continue;
        };
        if h > SOUNDING_TOP_M {
            s.source.cut_above_m = Some(SOUNDING_TOP_M - surface.unwrap_or(h));
            break;
        }
        let ground = *surface.get_or_insert(h);
        let above = h - ground;
        if v < 0.0
            || above < 0.0
            || !(0.0..=360.0).contains(&d)
            || s.heights_m.last().is_some_and(|&p| above <= p)
        {
            skipped += 1;
            continue;
        }
        s.heights_m.push(above);
        s.speeds_m_per_s.push(v);
        s.directions_deg.push(d);
    }
    if s.heights_m.len() < 2 {
        return Err(bad(format!(
            "{} usable levels (a height, a speed and a direction below {} km): a profile \
             needs at least 2",
            s.heights_m.len(),
            SOUNDING_TOP_M / 1000.0
        )));
    }
    s.source.station = raw.station;
    s.source.time = raw.time;
    s.source.station_elevation_m = raw.station_elevation_m.or(surface);
    s.source.levels_used = s.heights_m.len();
    s.source.levels_skipped = skipped;
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const WYOMING: &str = r#"<HTML>
<H2>99999 TST Testville Observations at 00Z 01 Jan 2020</H2>
<PRE>
-----------------------------------------------------------------------------
   PRES   HGHT   TEMP   DWPT   RELH   MIXR   DRCT   SKNT   THTA   THTE   THTV
    hPa     m      C      C      %    g/kg    deg   knot     K      K      K 
-----------------------------------------------------------------------------
 1000.0    100                                                               
  980.0    250   10.0    5.0     71   3.64     90     10  279.5  289.8  280.1
  975.0    290   10.0    5.0     71   3.64                279.5  289.8  280.1
  950.0    450    9.0    4.0     71   3.64    180     20  279.5  289.8  280.1
  945.0    450    9.0    4.0     71   3.64    185     21  279.5  289.8  280.1
  900.0    950    8.0    3.0     71   3.64    270     35  279.5  289.8  280.1
  200.0  11100  -50.0  -60.0     71   3.64    270    100  279.5  289.8  280.1
</PRE><H3>Station information and sounding indices</H3><PRE>
                         Station identifier: TST
                             Station number: 99999
                           Observation time: 200101/0000
                          Station elevation: 250.0
</PRE>
"#;

    #[test]
    fn a_wyoming_page_is_read_in_metres_above_ground_and_metres_per_second() {
        let s = parse(WYOMING, None, "t.html").unwrap();
        assert_eq!(s.source.format, WindFormat::Wyoming);
        // worked by hand: surface 250 m (the first level with a wind); 450 m kept once
        assert_eq!(s.heights_m, vec![0.0, 200.0, 700.0]);
        assert_relative_eq!(
            s.speeds_m_per_s[0],
            10.0 * 0.514_444_444_444_444_4,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            s.speeds_m_per_s[2],
            35.0 * 1852.0 / 3600.0,
            max_relative = 1e-15
        );
        assert_eq!(s.directions_deg, vec![90.0, 180.0, 270.0]);
        assert_eq!(s.source.station.as_deref(), Some("TST 99999"));
        assert_eq!(s.source.time.as_deref(), Some("200101/0000"));
        assert_eq!(s.source.station_elevation_m, Some(250.0));
        // 1000 hPa below ground, 975 hPa without wind, the second 450 m: skipped; 200 hPa cut
        assert_eq!(s.source.cut_above_m, Some(11_000.0 - 250.0));
        assert_eq!((s.source.levels_used, s.source.levels_skipped), (3, 3));
        // the table alone, without the page, reads the same levels
        let bare: String = WYOMING
            .lines()
            .skip(3)
            .take(10)
            .collect::<Vec<_>>()
            .join("\n");
        let b = parse(&bare, None, "t.txt").unwrap();
        assert_eq!(b.heights_m, s.heights_m);
        assert_eq!(
            b.source.station_elevation_m,
            Some(250.0),
            "the surface level's height"
        );
    }

    const SPC: &str = r#"%TITLE%
 TST   200101/1200 35.00,-97.00

   LEVEL       HGHT       TEMP       DWPT       WDIR       WSPD
-------------------------------------------------------------------
%RAW%
1000.00,    34.00,  -9999.00,  -9999.00,  -9999.00,  -9999.00
965.00,   350.00,     27.80,     23.80,    150.00,     20.00
962.00,   377.51,     27.40,     22.80,  -9999.00,  -9999.00
936.87,   610.00,     25.51,     21.72,    145.00,     30.00
925.00,   722.00,     24.60,     21.20,    150.00,     34.00
%END%
"#;

    #[test]
    fn an_spc_file_is_read_with_its_missing_values_skipped() {
        let s = parse(SPC, None, "t.oax").unwrap();
        assert_eq!(s.source.format, WindFormat::Spc);
        assert_eq!(s.heights_m, vec![0.0, 260.0, 372.0]);
        assert_relative_eq!(
            s.speeds_m_per_s[1],
            30.0 * 1852.0 / 3600.0,
            max_relative = 1e-15
        );
        assert_eq!(s.directions_deg, vec![150.0, 145.0, 150.0]);
        assert_eq!(s.source.station.as_deref(), Some("TST"));
        assert_eq!(s.source.time.as_deref(), Some("200101/1200"));
        assert_eq!(s.source.station_elevation_m, Some(350.0));
        assert_eq!((s.source.levels_used, s.source.levels_skipped), (3, 2));
        assert_eq!(s.source.cut_above_m, None);
        // forced as CSV it is refused, naming the missing column
        let e = parse(SPC, Some(WindFormat::Csv), "t.oax")
            .unwrap_err()
            .to_string();
        assert!(e.contains("no column height_m"), "{e}");
    }

    #[test]
    fn a_csv_may_give_directions_and_is_detected_as_csv() {
        let s = parse(
            "height_m,speed_m_per_s,direction_deg\n0,1,270\n100,2,300\n",
            None,
            "w.csv",
        )
        .unwrap();
        assert_eq!(s.source.format, WindFormat::Csv);
        assert_eq!(s.directions_deg, vec![270.0, 300.0]);
        let e = parse(
            "height_m,speed_m_per_s,direction_deg\n0,1,400\n",
            None,
            "w.csv",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("direction_deg = 400") && e.contains("[0, 360]"),
            "{e}"
        );
        let e = parse("%RAW%\n%END%\n", None, "x").unwrap_err().to_string();
        assert!(e.contains("0 usable levels"), "{e}");
        assert_ne!(
            parse(SPC, None, "a").unwrap().source.checksum_fnv1a64,
            parse(&SPC.replace("34.00", "35.00"), None, "a")
                .unwrap()
                .source
                .checksum_fnv1a64
        );
    }
}

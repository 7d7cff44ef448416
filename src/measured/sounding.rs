//! Measured wind profiles as they come: a CSV table, a University of Wyoming sounding (the
//! TEXT:LIST table, with or without the HTML page around it, or the site's TEXT:CSV answer) or
//! an SPC/SHARPpy `%RAW%` sounding, read into heights above ground, speeds and directions, with
//! a record of where they came from.
//!
//! Conventions (README, "Measured winds"):
//! - Sounding heights (HGHT, GPH) are geopotential metres above sea level. A level with a
//!   pressure and a wind but no height gets one from the hypsometric equation
//!   ([`super::hypsometry`]); the record counts them.
//! - The ground: the altitude the user gave (`--ground-altitude-m`, `site.ground_altitude_m`),
//!   else the surface level's height — IGRA 2's surface record (LVLTYP2 = 1), else the first
//!   level with a wind. A height above ground is the height minus the ground; the surface
//!   record's wind is at 0 m. An IGRA 2 sounding with neither a ground given nor a surface
//!   height is refused (with how to give the elevation), never measured from another level.
//!   The ground used is recorded (`station_elevation_m`) and becomes the site's ground
//!   altitude.
//! - Speeds are knots (SKNT, WSPD) or m/s (Wyoming's SPED, by its units line; TEXT:CSV):
//!   1 kt = 1852/3600 m/s exactly. Directions (DRCT, WDIR) are where the wind blows *from*,
//!   degrees clockwise from north.
//! - A level with a missing height (and no pressure to compute one), speed or direction
//!   (blank, or −9999 and below) is skipped, as are levels below the ground; a level not
//!   above the one before (a duplicate height) is skipped, keeping the first; levels above
//!   11 km above sea level, where the model's atmosphere ends, are cut off and the record says
//!   so.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The highest speed accepted at a level of a measured profile [m/s]: above the fastest
/// jet streams measured (~130 m/s near the tropopause).
pub const MAX_PROFILE_SPEED_M_PER_S: f64 = 150.0;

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
    /// University of Wyoming TEXT:LIST (PRES HGHT TEMP DWPT RELH MIXR DRCT SKNT|SPED …).
    Wyoming,
    /// University of Wyoming TEXT:CSV (`pressure_hPa`, `geopotential height_m`, …,
    /// `wind direction_degree`, `wind speed_m/s`).
    #[serde(rename = "wyoming-csv")]
    WyomingCsv,
    /// SPC / SHARPpy `%TITLE%` … `%RAW%` LEVEL, HGHT, TEMP, DWPT, WDIR, WSPD … `%END%`.
    Spc,
    /// NOAA IGRA 2 station file (the `igra` module); as one profile, a file of one sounding.
    Igra,
}

impl WindFormat {
    /// Every format, by name, for messages and the command line.
    pub const NAMES: [&'static str; 5] = ["csv", "wyoming", "wyoming-csv", "spc", "igra"];

    /// The formats as the hint of a message lists them (`csv|wyoming|…`).
    pub fn hint() -> String {
        Self::NAMES.join("|")
    }
}

impl std::fmt::Display for WindFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            WindFormat::Csv => "csv",
            WindFormat::Wyoming => "wyoming",
            WindFormat::WyomingCsv => "wyoming-csv",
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
            "wyoming-csv" => Ok(WindFormat::WyomingCsv),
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
    /// The ground the heights are measured from [m above sea level] (soundings only): the
    /// altitude given, else the sounding's surface level.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station_elevation_m: Option<f64>,
    /// The sounding's own surface height minus the ground used [m], when a ground was given
    /// and the two differ by more than [`SURFACE_TOLERANCE_M`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub surface_offset_m: Option<f64>,
    /// Levels used whose height was computed from pressure ([`super::hypsometry`]).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub heights_from_pressure: usize,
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

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// How far a sounding's own surface height may be from the ground given before the record
/// says so [m]: the station lists round elevations to the metre, and a surface GPH differs
/// from a geometric elevation by under 0.1 % of it.
pub const SURFACE_TOLERANCE_M: f64 = 10.0;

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
                surface_offset_m: None,
                heights_from_pressure: 0,
                levels_used: 0,
                levels_skipped: 0,
                cut_above_m: None,
            },
        }
    }
}

pub(super) fn parse_csv(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Sounding> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let columns = crate::input::text::Columns::of(&mut reader).map_err(bad)?;
    let column = |name: &str| columns.find(name);
    let need = |name: &str| {
        column(name).ok_or_else(|| {
            bad(format!(
                "no column {name} (the columns are height_m,speed_m_per_s and optionally \
                 direction_deg; or a sounding, --wind-format {})",
                WindFormat::hint()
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

/// One level of a sounding as the file gives it, None where a value is missing: height above
/// sea level [gpm], speed (converted to m/s from the file's unit), direction, and what the
/// height can be computed from.
#[derive(Debug, Clone, Default)]
pub(super) struct Level {
    pub(super) pressure_pa: Option<f64>,
    pub(super) height_msl_m: Option<f64>,
    pub(super) temperature_c: Option<f64>,
    pub(super) dew_point_c: Option<f64>,
    pub(super) speed_m_per_s: Option<f64>,
    pub(super) direction_deg: Option<f64>,
    /// The file marks this level the surface (IGRA 2's LVLTYP2 = 1).
    pub(super) surface: bool,
}

/// A sounding's levels and what the file says of itself.
pub(super) struct Raw {
    pub(super) levels: Vec<Level>,
    pub(super) station: Option<String>,
    pub(super) time: Option<String>,
    /// The station elevation the file states (Wyoming's "Station elevation").
    pub(super) station_elevation_m: Option<f64>,
    /// The format marks its surface level (IGRA 2): without one, and without a ground given,
    /// the sounding has no ground. Otherwise the ground is the elevation the file states, else
    /// the first level with a height and a temperature or a wind (the rows before it are
    /// mandatory levels below the ground, extrapolated: a height and nothing else).
    pub(super) marks_surface: bool,
}

/// A number, or None for a blank or missing value (−9999 and below, or not a number).
fn value(text: &str) -> Option<f64> {
    let v = text.trim().parse::<f64>().ok()?;
    (v.is_finite() && v > -9990.0).then_some(v)
}

pub(super) fn is_wyoming_header(line: &str) -> bool {
    let words: Vec<&str> = line.split_whitespace().collect();
    ["PRES", "HGHT", "DRCT"].iter().all(|w| words.contains(w))
        && (words.contains(&"SKNT") || words.contains(&"SPED"))
}

pub(super) fn is_wyoming_csv_header(line: &str) -> bool {
    let cells: Vec<&str> = line.split(',').map(str::trim).collect();
    cells.contains(&"geopotential height_m") && cells.contains(&"wind speed_m/s")
}

/// Metres per second in one of a sounding's speed units, by the name its units line gives.
fn speed_unit(name: &str, bad: &dyn Fn(String) -> Error) -> Result<f64> {
    match name {
        "knot" | "knots" | "kt" | "kts" => Ok(M_PER_S_PER_KNOT),
        "m/s" => Ok(1.0),
        _ => Err(bad(format!(
            "the speed column's unit is \"{name}\": aerostat reads knots (knot) or m/s"
        ))),
    }
}

pub(super) fn wyoming(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Raw> {
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .position(|l| is_wyoming_header(l))
        .ok_or_else(|| bad("no Wyoming TEXT:LIST header (PRES HGHT … DRCT SKNT or SPED)".into()))?;
    let header = lines[start];
    // Each column is 7 characters wide and right-aligned: a field ends where its name does.
    let field = |name: &str| {
        let words: Vec<&str> = header.split_whitespace().collect();
        words.contains(&name).then(|| {
            let end = header.find(name).unwrap_or(0) + name.len();
            (end.saturating_sub(7), end)
        })
    };
    let (Some(pr), Some(hg), Some(dr)) = (field("PRES"), field("HGHT"), field("DRCT")) else {
        return Err(bad("the Wyoming header lacks PRES, HGHT or DRCT".into()));
    };
    let (sp, speed_name) = match (field("SKNT"), field("SPED")) {
        (Some(f), _) => (f, "SKNT"),
        (None, Some(f)) => (f, "SPED"),
        (None, None) => return Err(bad("the Wyoming header lacks SKNT or SPED".into())),
    };
    let cut = |line: &str, (a, b): (usize, usize)| -> Option<f64> {
        line.get(a.min(line.len())..b.min(line.len()))
            .and_then(value)
    };
    // the units line (hPa m C … knot|m/s) says the speed's unit; a file without one is read
    // in the column's own unit (SKNT knots, SPED m/s)
    let units = lines[start + 1..]
        .iter()
        .take(3)
        .find(|l| l.split_whitespace().any(|w| w == "hPa"));
    let unit_name = units
        .and_then(|u| u.get(sp.0.min(u.len())..sp.1.min(u.len())))
        .map(str::trim)
        .filter(|u| !u.is_empty())
        .unwrap_or(if speed_name == "SKNT" { "knot" } else { "m/s" });
    let per_unit = speed_unit(unit_name, bad)?;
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
    let (te, dw, rh) = (field("TEMP"), field("DWPT"), field("RELH"));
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
        let temperature_c = te.and_then(|f| cut(line, f));
        let dew_point_c = dw.and_then(|f| cut(line, f)).or_else(|| {
            super::hypsometry::dew_point_c(temperature_c?, rh.and_then(|f| cut(line, f))?)
        });
        levels.push(Level {
            pressure_pa: cut(line, pr).map(|p| p * 100.0),
            height_msl_m: cut(line, hg),
            temperature_c,
            dew_point_c,
            speed_m_per_s: cut(line, sp).map(|v| v * per_unit),
            direction_deg: cut(line, dr),
            surface: false,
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
        marks_surface: false,
    })
}

/// The `<H2>` title of a Wyoming page ("72357 OUN Norman Observations at 12Z 22 Dec 2018").
fn title(text: &str) -> Option<String> {
    let a = text.find("<H2>")? + 4;
    let b = a + text[a..].find("</H2>")?;
    Some(text[a..b].trim().to_owned())
}

/// The site's TEXT:CSV answer: a header row naming each column with its unit, one row per
/// level from the surface up, heights above sea level; the time from the first row.
pub(super) fn wyoming_csv(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Raw> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let columns = crate::input::text::Columns::of(&mut reader).map_err(bad)?;
    let column = |name: &str| columns.find(name);
    let need = |name: &str| {
        column(name).ok_or_else(|| bad(format!("the Wyoming CSV has no column \"{name}\"")))
    };
    let (hc, sc, dc) = (
        need("geopotential height_m")?,
        need("wind speed_m/s")?,
        need("wind direction_degree")?,
    );
    let (pc, tc, dpc, rc, timec) = (
        column("pressure_hPa"),
        column("temperature_C"),
        column("dew point temperature_C"),
        column("relative humidity_%"),
        column("time"),
    );
    let mut levels = Vec::new();
    let mut time = None;
    for (k, record) in reader.records().enumerate() {
        let record = record.map_err(|e| bad(format!("row {}: {e}", k + 1)))?;
        let cell = |c: Option<usize>| c.and_then(|c| record.get(c)).and_then(value);
        if time.is_none() {
            time = timec
                .and_then(|c| record.get(c))
                .filter(|t| !t.is_empty())
                .map(str::to_owned);
        }
        let temperature_c = cell(tc);
        let dew_point_c =
            cell(dpc).or_else(|| super::hypsometry::dew_point_c(temperature_c?, cell(rc)?));
        levels.push(Level {
            pressure_pa: cell(pc).map(|p| p * 100.0),
            height_msl_m: cell(Some(hc)),
            temperature_c,
            dew_point_c,
            speed_m_per_s: cell(Some(sc)),
            direction_deg: cell(Some(dc)),
            surface: false,
        });
    }
    Ok(Raw {
        levels,
        station: None,
        time,
        station_elevation_m: None,
        marks_surface: false,
    })
}

pub(super) fn spc(text: &str, bad: &dyn Fn(String) -> Error) -> Result<Raw> {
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
            pressure_pa: value(cells[0]).map(|p| p * 100.0),
            height_msl_m: value(cells[1]),
            temperature_c: value(cells[2]),
            dew_point_c: value(cells[3]),
            direction_deg: value(cells[4]),
            speed_m_per_s: value(cells[5]).map(|v| v * M_PER_S_PER_KNOT),
            surface: false,
        });
    }
    Ok(Raw {
        levels,
        station,
        time,
        station_elevation_m: None,
        marks_surface: false,
    })
}

/// How to give a sounding its ground, for the messages that need one.
pub const GROUND_HINT: &str = "give the station elevation as the ground altitude \
     (--ground-altitude-m; ground_altitude_m in Python and in a configuration's [site]), and for \
     a set of IGRA 2 soundings NOAA's station list igra2-station-list.txt (`stations`)";

/// A sounding's levels as a profile above `ground_m` when given, else above the surface
/// level (the module's conventions); heights missing where a pressure is given are computed
/// first ([`super::hypsometry`]).
pub(super) fn levels_above_ground(
    mut raw: Raw,
    ground_m: Option<f64>,
    bad: &dyn Fn(String) -> Error,
) -> Result<Sounding> {
    let mut s = Sounding::empty();
    let surface_at = raw.levels.iter().position(|l| l.surface);
    let mut ground = ground_m;
    if raw.marks_surface {
        let own = surface_at.and_then(|k| raw.levels[k].height_msl_m);
        match (ground, own, surface_at) {
            (None, Some(h), _) => ground = Some(h),
            (None, None, Some(_)) => {
                return Err(bad(format!(
                    "the surface record (LVLTYP2 = 1) has no height (GPH −9999): {GROUND_HINT}"
                )))
            }
            (None, None, None) => {
                return Err(bad(format!(
                    "no surface record (LVLTYP2 = 1) to measure the heights from: \
                     {GROUND_HINT}"
                )))
            }
            (Some(g), Some(h), _) if (h - g).abs() > SURFACE_TOLERANCE_M => {
                s.source.surface_offset_m = Some(h - g);
            }
            (Some(g), None, Some(k)) => raw.levels[k].height_msl_m = Some(g),
            _ => {}
        }
    } else if ground.is_none() {
        ground = raw.station_elevation_m.or_else(|| {
            raw.levels
                .iter()
                .find(|l| {
                    l.height_msl_m.is_some()
                        && (l.temperature_c.is_some() || l.speed_m_per_s.is_some())
                })
                .and_then(|l| l.height_msl_m)
        });
    }
    // the heights of levels given by pressure alone (none to compute in most files of
    // Wyoming and SPC: nothing done)
    let needs_heights = raw.levels.iter().any(|l| {
        l.height_msl_m.is_none()
            && l.pressure_pa.is_some()
            && l.speed_m_per_s.is_some()
            && l.direction_deg.is_some()
    });
    let filled = needs_heights.then(|| {
        let mut columns: Vec<super::hypsometry::Column> = raw
            .levels
            .iter()
            .map(|l| super::hypsometry::Column {
                pressure_pa: l.pressure_pa,
                height_m: l.height_msl_m,
                temperature_c: l.temperature_c,
                dew_point_c: l.dew_point_c,
                computed: false,
            })
            .collect();
        super::hypsometry::fill_heights(&mut columns);
        columns
    });
    let mut skipped = 0;
    let mut computed = 0;
    for (k, level) in raw.levels.iter().enumerate() {
        let (height, from_pressure) = filled.as_ref().map_or((level.height_msl_m, false), |c| {
            (c[k].height_m, c[k].computed)
        });
        let (Some(h), Some(v), Some(d)) = (height, level.speed_m_per_s, level.direction_deg) else {
            skipped += 1;
            continue;
        };
        if h > SOUNDING_TOP_M {
            s.source.cut_above_m = Some(SOUNDING_TOP_M - ground.unwrap_or(h));
            break;
        }
        let g = *ground.get_or_insert(h);
        // the surface record is the surface, whatever its height's misfit to the ground
        let above = if level.surface { 0.0 } else { h - g };
        if v < 0.0
            || above < 0.0
            || !(0.0..=360.0).contains(&d)
            || s.heights_m.last().is_some_and(|&p| above <= p)
        {
            skipped += 1;
            continue;
        }
        computed += usize::from(from_pressure);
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
    s.source.station_elevation_m = ground;
    s.source.levels_used = s.heights_m.len();
    s.source.levels_skipped = skipped;
    s.source.heights_from_pressure = computed;
    Ok(s)
}

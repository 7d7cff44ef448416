//! A measured wind file of any format: its format detected from its content, and the file read
//! into a profile by its format's reader ([`sounding`]'s CSV, Wyoming and SPC readers, [`igra`]'s
//! station files). Above both readers, so neither needs the other.

use serde::Serialize;
use std::path::Path;

use super::sounding::{self, Sounding, WindFormat, SOUNDING_TOP_M};
use super::{hypsometry, igra};
use crate::error::{Error, Result};

/// The format a file's text is in: IGRA 2 if its first line is a header record, SPC if it
/// has a `%RAW%` line, Wyoming if it has the TEXT:LIST header (a line naming PRES, HGHT,
/// DRCT and SKNT or SPED), Wyoming's CSV if its first line names `geopotential height_m`
/// and `wind speed_m/s`, CSV otherwise.
pub fn detect(text: &str) -> WindFormat {
    if igra::looks_like(text) {
        WindFormat::Igra
    } else if text.lines().any(|l| l.trim() == "%RAW%") {
        WindFormat::Spc
    } else if text.lines().any(sounding::is_wyoming_header) {
        WindFormat::Wyoming
    } else if text
        .lines()
        .next()
        .is_some_and(sounding::is_wyoming_csv_header)
    {
        WindFormat::WyomingCsv
    } else {
        WindFormat::Csv
    }
}

/// Read the profile in `path`, in `format` or the one detected from its content, a sounding's
/// heights measured from `ground_m` [m above sea level] when given (the module's conventions).
///
/// # Errors
/// [`Error::Config`] naming the file for one that cannot be read, and as [`parse`].
pub fn read(path: &Path, format: Option<WindFormat>, ground_m: Option<f64>) -> Result<Sounding> {
    let bytes = crate::input::text::read_whole(path, crate::input::text::MAX_WHOLE_FILE_BYTES)
        .map_err(|e| {
            Error::config_from(
                format!("wind profile {}: cannot read ({e})", path.display()),
                e,
            )
        })?;
    let text = String::from_utf8_lossy(&bytes);
    parse(&text, format, &path.display().to_string(), ground_m)
}

/// Parse a profile from `text` (named `name` in messages), in `format` or the detected one,
/// a sounding's heights measured from `ground_m` when given.
///
/// # Errors
/// [`Error::Config`] naming the file and the row for a CSV that lacks a column or has a cell
/// that is not a number, and for a sounding with no table, a speed in a unit other than knots
/// or m/s, no ground (an IGRA 2 surface without a height and none given) or fewer than two
/// usable levels.
pub fn parse(
    text: &str,
    format: Option<WindFormat>,
    name: &str,
    ground_m: Option<f64>,
) -> Result<Sounding> {
    let format = format.unwrap_or_else(|| detect(text));
    let bad = |why: String| Error::config(format!("wind profile {name}: {why}"));
    let checksum = format!("{:016x}", crate::input::fnv1a64(text.bytes()));
    let mut sounding = match format {
        WindFormat::Csv => sounding::parse_csv(text, &bad)?,
        WindFormat::Wyoming => {
            sounding::levels_above_ground(sounding::wyoming(text, &bad)?, ground_m, &bad)?
        }
        WindFormat::WyomingCsv => {
            sounding::levels_above_ground(sounding::wyoming_csv(text, &bad)?, ground_m, &bad)?
        }
        WindFormat::Spc => {
            sounding::levels_above_ground(sounding::spc(text, &bad)?, ground_m, &bad)?
        }
        WindFormat::Igra => return one_igra_sounding(text, ground_m, &bad),
    };
    sounding.source.format = format;
    sounding.source.checksum_fnv1a64 = checksum;
    Ok(sounding)
}

/// The one sounding of an IGRA 2 file given as a single profile.
fn one_igra_sounding(
    text: &str,
    ground_m: Option<f64>,
    bad: &dyn Fn(String) -> Error,
) -> Result<Sounding> {
    let ground = igra::Ground {
        given_m: ground_m,
        stations: None,
    };
    let mut reader = igra::IgraReader::new(text.as_bytes(), "", ground);
    let first = reader
        .next_kept(&|_| true)
        .ok_or_else(|| bad("no IGRA 2 sounding".into()))??;
    let s = first.profile.map_err(bad)?;
    let soundings = text.lines().filter(|l| igra::is_header(l)).count();
    if soundings > 1 {
        return Err(bad(format!(
            "an IGRA 2 file of {soundings} soundings: a set of profiles (`profiles`, the \
             climate's input) reads them all; a single wind profile is a file of one"
        )));
    }
    Ok(s)
}

/// The standard pressure levels below 11 km [Pa] (WMO's mandatory levels, 1000–250 hPa).
pub const MANDATORY_LEVELS_PA: [f64; 8] = [
    100_000.0, 92_500.0, 85_000.0, 70_000.0, 50_000.0, 40_000.0, 30_000.0, 25_000.0,
];

/// One mandatory level's height as a sounding file gives it and as [`hypsometry`]
/// computes it from the surface's alone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HeightCheck {
    /// Its pressure [Pa].
    pub pressure_pa: f64,
    /// The file's height [gpm above sea level].
    pub file_m: f64,
    /// The height from pressure and temperature [gpm above sea level].
    pub computed_m: f64,
}

/// The hypsometric heights checked against a Wyoming or SPC file's own: every height but the
/// surface level's removed, the heights computed from pressure, temperature and dew point,
/// and compared at the mandatory levels below 11 km that carry a height in the file
/// (`examples/hypsometry_check.rs`; README, "Measured winds").
///
/// # Errors
/// [`Error::Config`] for a file that is not a Wyoming or SPC sounding or has no surface.
pub fn heights_from_surface_check(text: &str, name: &str) -> Result<Vec<HeightCheck>> {
    let bad = |why: String| Error::config(format!("{name}: {why}"));
    let raw = match detect(text) {
        WindFormat::Wyoming => sounding::wyoming(text, &bad)?,
        WindFormat::WyomingCsv => sounding::wyoming_csv(text, &bad)?,
        WindFormat::Spc => sounding::spc(text, &bad)?,
        other => {
            return Err(bad(format!(
                "a {other} file: the check reads Wyoming or SPC"
            )))
        }
    };
    // the surface: the first level with a height, a pressure and a temperature
    let surface = raw
        .levels
        .iter()
        .position(|l| {
            l.height_msl_m.is_some() && l.pressure_pa.is_some() && l.temperature_c.is_some()
        })
        .ok_or_else(|| bad("no level with a height, a pressure and a temperature".into()))?;
    let mut columns: Vec<hypsometry::Column> = raw
        .levels
        .iter()
        .enumerate()
        .map(|(k, l)| hypsometry::Column {
            pressure_pa: l.pressure_pa,
            height_m: if k == surface { l.height_msl_m } else { None },
            temperature_c: l.temperature_c,
            dew_point_c: l.dew_point_c,
            computed: false,
        })
        .filter(|c| {
            c.pressure_pa
                .is_some_and(|p| p <= raw.levels[surface].pressure_pa.unwrap_or(0.0))
        })
        .collect();
    hypsometry::fill_heights(&mut columns);
    let mut checks = Vec::new();
    for p in MANDATORY_LEVELS_PA {
        let file = raw
            .levels
            .iter()
            .find(|l| l.pressure_pa == Some(p))
            .and_then(|l| l.height_msl_m);
        let computed = columns
            .iter()
            .find(|c| c.pressure_pa == Some(p))
            .and_then(|c| c.height_m);
        if let (Some(file_m), Some(computed_m)) = (file, computed) {
            if file_m <= SOUNDING_TOP_M {
                checks.push(HeightCheck {
                    pressure_pa: p,
                    file_m,
                    computed_m,
                });
            }
        }
    }
    Ok(checks)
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
        let s = parse(WYOMING, None, "t.html", None).unwrap();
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
        let b = parse(&bare, None, "t.txt", None).unwrap();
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
        let s = parse(SPC, None, "t.oax", None).unwrap();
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
        let e = parse(SPC, Some(WindFormat::Csv), "t.oax", None)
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
            None,
        )
        .unwrap();
        assert_eq!(s.source.format, WindFormat::Csv);
        assert_eq!(s.directions_deg, vec![270.0, 300.0]);
        let e = parse(
            "height_m,speed_m_per_s,direction_deg\n0,1,400\n",
            None,
            "w.csv",
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("direction_deg = 400") && e.contains("[0, 360]"),
            "{e}"
        );
        let e = parse("%RAW%\n%END%\n", None, "x", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("0 usable levels"), "{e}");
        assert_ne!(
            parse(SPC, None, "a", None).unwrap().source.checksum_fnv1a64,
            parse(&SPC.replace("34.00", "35.00"), None, "a", None)
                .unwrap()
                .source
                .checksum_fnv1a64
        );
    }
}

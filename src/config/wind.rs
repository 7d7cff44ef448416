//! The wind of a design: the power law of paper Eq 6, or a measured profile (a table of
//! speeds at heights, from a CSV file or inline), with its checks and the record outputs keep.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::{non_negative, within, Error, Result};
use crate::measured::sounding::{ProfileSource, WindFormat};

/// Which wind profile a design flies in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WindProfileKind {
    /// The power law of paper Eq 6 (default).
    #[default]
    Power,
    /// A measured profile: `heights_m`/`speeds_m_per_s`, or read from `profile_file`.
    Table,
}

impl WindProfileKind {
    /// Whether this is the default power law (left out of serialised configs).
    pub fn is_power(&self) -> bool {
        *self == WindProfileKind::Power
    }
}

/// The wind: the power-law profile (paper Eq 6), or a measured table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Wind {
    /// Reference wind speed v_ref [m/s]. Default 3. Zero is allowed (no wind).
    pub reference_speed_m_per_s: f64,
    /// Reference height h_ref [m above ground]. Default 10.
    pub reference_height_m: f64,
    /// Shear exponent α [-]. Default 0.2.
    pub shear_exponent: f64,
    /// The direction the wind blows from at the ground [deg clockwise from north, within
    /// [0, 360]]. Default 270 (from the west: the drift points east). A profile whose levels
    /// give directions blows from those instead.
    #[serde(skip_serializing_if = "is_default_direction")]
    pub direction_deg: f64,
    /// The turn of the direction with height [deg per km, within [−360, 360]], clockwise
    /// (veering) positive. Default 0. Not with a profile that gives its own directions.
    #[serde(skip_serializing_if = "is_zero")]
    pub veer_deg_per_km: f64,
    /// `power` (default) or `table`.
    #[serde(skip_serializing_if = "WindProfileKind::is_power")]
    pub profile: WindProfileKind,
    /// A measured profile's CSV file (columns `height_m,speed_m_per_s`, heights above ground),
    /// relative to the config file; read into `heights_m` and `speeds_m_per_s`, which then
    /// record it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile_file: Option<std::path::PathBuf>,
    /// A measured profile's heights, strictly increasing and ≥ 0 [m above ground]. Linear in
    /// height between points; below the first point its speed, above the last the last speed.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub heights_m: Vec<f64>,
    /// The speeds at `heights_m`, finite and within [0, 150] [m/s].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub speeds_m_per_s: Vec<f64>,
    /// The directions the wind blows from at `heights_m` [deg clockwise from north, within
    /// [0, 360]], when the profile gives them (read and recorded; the planar model uses the
    /// speeds only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub directions_deg: Vec<f64>,
    /// The format of `profile_file`: `csv`, `wyoming` or `spc`; detected from its content
    /// when not given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile_format: Option<WindFormat>,
    /// Where a profile read from a file came from (format, checksum, station, time, levels).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<ProfileSource>,
    /// Whether `speeds_m_per_s` were scaled to a wind axis's speed
    /// ([`Wind::at_reference_speed`]): then only the reference speed is held to
    /// [`MAX_WIND_SPEED_M_PER_S`], and the levels far above the balloon (a jet at 10 km scaled
    /// up with the surface wind) need only be finite.
    #[serde(skip)]
    pub scaled: bool,
}

impl Default for Wind {
    fn default() -> Self {
        Self {
            reference_speed_m_per_s: 3.0,
            reference_height_m: 10.0,
            shear_exponent: 0.2,
            direction_deg: DEFAULT_DIRECTION_DEG,
            veer_deg_per_km: 0.0,
            profile: WindProfileKind::Power,
            profile_file: None,
            heights_m: Vec::new(),
            speeds_m_per_s: Vec::new(),
            directions_deg: Vec::new(),
            profile_format: None,
            source: None,
            scaled: false,
        }
    }
}

/// The direction a wind blows from unless it is given [deg]: from the west.
pub const DEFAULT_DIRECTION_DEG: f64 = 270.0;

fn is_default_direction(d: &f64) -> bool {
    *d == DEFAULT_DIRECTION_DEG
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// What an output records of a measured wind: its points and the file they came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindRecord {
    /// `table`.
    pub profile: WindProfileKind,
    /// The CSV file the points were read from, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile_file: Option<std::path::PathBuf>,
    /// Heights [m above ground].
    pub heights_m: Vec<f64>,
    /// Speeds [m/s].
    pub speeds_m_per_s: Vec<f64>,
    /// Directions the wind blows from [deg], when the profile gives them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub directions_deg: Vec<f64>,
    /// Where a profile read from a file came from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source: Option<ProfileSource>,
}

impl WindRecord {
    /// A one-line label of the profile for outputs that carry no structure (a CSV column):
    /// `table <file> <n> points fnv1a64=<hex>`, the checksum over the points' bits, so two
    /// outputs can be told to come from the same profile.
    pub fn label(&self) -> String {
        let hash = crate::input::fnv1a64(
            self.heights_m
                .iter()
                .chain(&self.speeds_m_per_s)
                .flat_map(|v| v.to_bits().to_le_bytes()),
        );
        let from = self.source.as_ref().map_or(String::new(), |s| {
            let mut t = format!("{} ", s.format);
            for part in [&s.station, &s.time].into_iter().flatten() {
                t.push_str(&format!("{part} "));
            }
            t
        });
        format!(
            "table {}{from}{} points fnv1a64={hash:016x}",
            self.profile_file
                .as_ref()
                .map_or(String::new(), |f| format!("{} ", f.display())),
            self.heights_m.len()
        )
    }
}

impl Wind {
    /// The record of a measured wind for an output (None for the power law).
    pub fn record(&self) -> Option<WindRecord> {
        (self.profile == WindProfileKind::Table).then(|| WindRecord {
            profile: self.profile,
            profile_file: self.profile_file.clone(),
            heights_m: self.heights_m.clone(),
            speeds_m_per_s: self.speeds_m_per_s.clone(),
            directions_deg: self.directions_deg.clone(),
            source: self.source.clone(),
        })
    }

    /// The measured profile, for a `table` wind (with its directions, if it gives them).
    pub fn table(&self) -> Option<crate::atmosphere::WindTable> {
        (self.profile == WindProfileKind::Table).then(|| {
            crate::atmosphere::WindTable::with_directions(
                &self.heights_m,
                &self.speeds_m_per_s,
                &self.directions_deg,
            )
        })
    }

    /// The direction of the wind where it does not come from a turning table: the profile's
    /// one direction if its moving levels give one, `direction_deg` otherwise, and the veer.
    pub fn heading(&self) -> crate::atmosphere::Heading {
        let profile_direction = self
            .speeds_m_per_s
            .iter()
            .zip(&self.directions_deg)
            .find(|(&s, _)| s > 0.0)
            .map(|(_, &d)| d);
        crate::atmosphere::Heading {
            from_deg: profile_direction.unwrap_or(self.direction_deg),
            veer_deg_per_km: self.veer_deg_per_km,
        }
    }

    /// Whether the wind's direction changes with height (a veer, or a profile whose
    /// directions turn): the tether then leaves the vertical plane.
    pub fn turns(&self) -> bool {
        self.veer_deg_per_km != 0.0 || self.table().is_some_and(|t| t.turns())
    }

    /// Use the measured profile in the file `path`: a CSV (`height_m,speed_m_per_s`, optionally
    /// `direction_deg`), a Wyoming or an SPC sounding, in `profile_format` or the format
    /// detected from the content ([`crate::measured::sounding`]), a sounding's heights measured from
    /// `ground_m` when given. Returns the ground of a sounding [m above sea level] (the one
    /// given, else its surface's), for the site's ground altitude.
    ///
    /// # Errors
    /// [`Error::Config`] for a file that cannot be read, lacks a column or has a cell that is
    /// not a number, naming the file and the row; a sounding with fewer than 2 usable levels.
    pub fn load_profile_file(&mut self, path: &Path, ground_m: Option<f64>) -> Result<Option<f64>> {
        let s = crate::measured::wind_file::read(path, self.profile_format, ground_m)?;
        self.profile = WindProfileKind::Table;
        self.profile_file = Some(path.to_path_buf());
        self.heights_m = s.heights_m;
        self.speeds_m_per_s = s.speeds_m_per_s;
        self.directions_deg = s.directions_deg;
        let elevation = s.source.station_elevation_m;
        self.source = Some(s.source);
        Ok(elevation)
    }

    /// Check a measured profile: at least two points, as many speeds as heights, heights
    /// finite, ≥ 0 and strictly increasing, speeds finite and ≥ 0; and that a power-law wind
    /// has no points.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the row (`wind.heights_m[k]`, 0-based).
    pub(super) fn validate_profile(&self) -> Result<()> {
        let invalid = |field: String, value: f64, expected: String| Error::InvalidParameter {
            field,
            value,
            expected,
        };
        if self.veer_deg_per_km != 0.0 && !self.directions_deg.is_empty() {
            return Err(invalid(
                "wind.veer_deg_per_km".into(),
                self.veer_deg_per_km,
                "0 with a profile that gives its own directions (its levels' directions \
                 already turn the wind)"
                    .into(),
            ));
        }
        if self.profile == WindProfileKind::Power {
            if !self.heights_m.is_empty() || !self.speeds_m_per_s.is_empty() {
                return Err(invalid(
                    "wind.profile".into(),
                    f64::NAN,
                    "\"table\" when heights_m / speeds_m_per_s are given".into(),
                ));
            }
            return Ok(());
        }
        let (h, v) = (&self.heights_m, &self.speeds_m_per_s);
        if h.len() != v.len() {
            return Err(invalid(
                "wind.speeds_m_per_s (count)".into(),
                v.len() as f64,
                format!("{}, one speed per height", h.len()),
            ));
        }
        if !self.directions_deg.is_empty() && self.directions_deg.len() != h.len() {
            return Err(invalid(
                "wind.directions_deg (count)".into(),
                self.directions_deg.len() as f64,
                format!("{}, one direction per height (or none)", h.len()),
            ));
        }
        if h.len() < 2 {
            return Err(invalid(
                "wind profile points".into(),
                h.len() as f64,
                "at least 2 (rows of height_m, speed_m_per_s)".into(),
            ));
        }
        for (k, (&hk, &vk)) in h.iter().zip(v).enumerate() {
            non_negative(&format!("wind.heights_m[{k}]"), hk)?;
            let top = if self.scaled {
                f64::MAX
            } else {
                MAX_PROFILE_SPEED_M_PER_S
            };
            within(&format!("wind.speeds_m_per_s[{k}]"), vk, 0.0, top)?;
            if let Some(&dk) = self.directions_deg.get(k) {
                within(&format!("wind.directions_deg[{k}]"), dk, 0.0, 360.0)?;
            }
            if k > 0 && hk <= h[k - 1] {
                return Err(invalid(
                    format!("wind.heights_m[{k}]"),
                    hk,
                    format!(
                        "strictly increasing: > {} (profile row {})",
                        h[k - 1],
                        k + 1
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl Wind {
    /// The speed at the reference height of this wind as given [m/s]: v_ref for the power
    /// law, the table's speed at `reference_height_m` for a measured profile.
    pub fn speed_at_reference_m_per_s(&self) -> f64 {
        match self.table() {
            Some(t) => t.speed_m_per_s(self.reference_height_m),
            None => self.reference_speed_m_per_s,
        }
    }

    /// This wind with reference speed `speed_m_per_s` at `reference_height_m` (a point of a
    /// wind axis): the power law's v_ref, or the measured profile scaled by one factor so that
    /// its speed at the reference height is `speed_m_per_s` (its shape kept).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a speed that is negative or not finite, or a table
    /// whose speed at the reference height is zero (it cannot be scaled).
    pub fn at_reference_speed(&self, speed_m_per_s: f64) -> Result<Wind> {
        within(
            "wind_speed_m_per_s",
            speed_m_per_s,
            0.0,
            MAX_WIND_SPEED_M_PER_S,
        )?;
        let mut wind = self.clone();
        wind.reference_speed_m_per_s = speed_m_per_s;
        if self.profile == WindProfileKind::Table {
            let at_reference = self.speed_at_reference_m_per_s();
            if at_reference <= 0.0 || at_reference.is_nan() {
                return Err(Error::InvalidParameter {
                    field: "wind.speeds_m_per_s".into(),
                    value: at_reference,
                    expected: format!(
                        "a speed > 0 at the reference height {} m, so that the profile can be \
                         scaled to a wind axis",
                        self.reference_height_m
                    ),
                });
            }
            let scale = speed_m_per_s / at_reference;
            for v in &mut wind.speeds_m_per_s {
                *v *= scale;
            }
            wind.scaled = true;
        }
        Ok(wind)
    }
}

pub use crate::measured::sounding::MAX_PROFILE_SPEED_M_PER_S;

/// Most speeds a wind axis may hold.
pub const MAX_WIND_SPEEDS: usize = 10_000;

/// The highest reference wind speed accepted [m/s]: above any tethered-balloon operation
/// (the strongest measured gusts are ~110 m/s), low enough that drag and tension stay finite.
pub const MAX_WIND_SPEED_M_PER_S: f64 = 100.0;

/// A wind-speed axis as a user writes it, parsed once: a range `A:B` (sampled as each command
/// needs: the envelope's rows, a seed database's axis, the robust design's worst-case check)
/// or a list `1,2,5,8`. Speeds are reference speeds [m/s] ([`Wind::at_reference_speed`]).
/// Messages name the field as the caller spells it (`--wind-m-per-s`, `wind_m_per_s`) and
/// quote the text.
#[derive(Debug, Clone, PartialEq)]
pub struct WindSpec {
    field: String,
    text: String,
    speeds: SpecSpeeds,
}

#[derive(Debug, Clone, PartialEq)]
enum SpecSpeeds {
    /// `A:B`, B > A.
    Range(f64, f64),
    /// Sorted ascending, each once.
    List(Vec<f64>),
}

impl WindSpec {
    /// Parse `text` given as `field`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `field` for a speed that is not a finite number ≥ 0
    /// (at most [`MAX_WIND_SPEED_M_PER_S`]), a range whose end is not above its start, an empty
    /// list, more than [`MAX_WIND_SPEEDS`] speeds or a speed listed twice.
    pub fn parse(field: &str, text: &str) -> Result<Self> {
        let number = |part: &str| -> Result<f64> {
            let v = part
                .trim()
                .parse::<f64>()
                .map_err(|_| Error::InvalidParameter {
                    field: format!("{field} \"{text}\""),
                    value: f64::NAN,
                    expected: "A:B (a range) or a list such as 1,2,5,8, of speeds in m/s".into(),
                })?;
            within(field, v, 0.0, MAX_WIND_SPEED_M_PER_S)?;
            Ok(v)
        };
        let speeds = if let Some((a, b)) = text.split_once(':') {
            let (a, b) = (number(a)?, number(b)?);
            if b <= a {
                return Err(Error::InvalidParameter {
                    field: format!("{field} \"{text}\""),
                    value: b,
                    expected: format!("a range A:B with B > A = {a}"),
                });
            }
            SpecSpeeds::Range(a, b)
        } else {
            let mut speeds = text
                .split(',')
                .filter(|t| !t.trim().is_empty())
                .map(number)
                .collect::<Result<Vec<f64>>>()?;
            if speeds.is_empty() || speeds.len() > MAX_WIND_SPEEDS {
                return Err(Error::InvalidParameter {
                    field: format!("{field} \"{text}\""),
                    value: speeds.len() as f64,
                    expected: format!("1 to {MAX_WIND_SPEEDS} speeds"),
                });
            }
            speeds.sort_by(f64::total_cmp);
            if let Some(w) = speeds.windows(2).find(|w| w[0] == w[1]) {
                return Err(Error::InvalidParameter {
                    field: format!("{field} \"{text}\""),
                    value: w[0],
                    expected: "each speed once".into(),
                });
            }
            SpecSpeeds::List(speeds)
        };
        Ok(Self {
            field: field.to_owned(),
            text: text.to_owned(),
            speeds,
        })
    }

    /// Parse `text`, which must be a range `A:B` (a requirement held at every speed in it).
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] for a text without `:`; then as [`WindSpec::parse`].
    pub fn parse_range(field: &str, text: &str) -> Result<Self> {
        if !text.contains(':') {
            return Err(Error::InvalidQuestion(format!(
                "{field} \"{text}\": give a range A:B (every speed in it must be met)"
            )));
        }
        Self::parse(field, text)
    }

    /// The range [`from_m_per_s`, `to_m_per_s`] as if written `A:B` (a range held as two
    /// numbers: a requirement set's, a seed database's).
    ///
    /// # Errors
    /// As [`WindSpec::parse`].
    pub fn between(field: &str, from_m_per_s: f64, to_m_per_s: f64) -> Result<Self> {
        Self::parse(field, &format!("{from_m_per_s}:{to_m_per_s}"))
    }

    /// The speeds [m/s]: a range's `samples` evenly spaced speeds, both ends included (the
    /// end exactly); a list's own, whatever `samples`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a range sampled fewer than 2 or more than
    /// [`MAX_WIND_SPEEDS`] times.
    pub fn speeds(&self, samples: usize) -> Result<Vec<f64>> {
        match &self.speeds {
            SpecSpeeds::List(v) => Ok(v.clone()),
            &SpecSpeeds::Range(a, b) => {
                if !(2..=MAX_WIND_SPEEDS).contains(&samples) {
                    return Err(Error::InvalidParameter {
                        field: "samples".into(),
                        value: samples as f64,
                        expected: format!("an integer within [2, {MAX_WIND_SPEEDS}]"),
                    });
                }
                let step = (b - a) / (samples - 1) as f64;
                Ok((0..samples)
                    .map(|k| {
                        if k + 1 == samples {
                            b
                        } else {
                            a + k as f64 * step
                        }
                    })
                    .collect())
            }
        }
    }

    /// The lowest and highest speed [m/s].
    pub fn bounds(&self) -> (f64, f64) {
        match &self.speeds {
            &SpecSpeeds::Range(a, b) => (a, b),
            SpecSpeeds::List(v) => (v[0], v[v.len() - 1]),
        }
    }

    /// The field as the caller spelt it and the text as given (`--wind-m-per-s 1:8`), for
    /// messages about the speeds.
    pub fn as_given(&self) -> String {
        format!("{} {}", self.field, self.text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wind_axis_is_a_range_or_a_list() {
        let parse = |text: &str, samples| WindSpec::parse("wind_m_per_s", text)?.speeds(samples);
        let r = parse("1:8", 8).unwrap();
        assert_eq!(r, vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        let l = parse("5, 1,2,8", 21).unwrap();
        assert_eq!(l, vec![1.0, 2.0, 5.0, 8.0]);
        for bad in ["8:1", "3:3", "", "1,x", "-1:2", "1,1", "nan:2", "1:inf"] {
            let e = parse(bad, 21).unwrap_err();
            assert!(e.to_string().contains("wind_m_per_s"), "{bad}: {e}");
        }
        assert!(parse("1:2", 1).is_err());
        let range = WindSpec::parse_range("wind_m_per_s", "1:3").unwrap();
        assert_eq!(range.bounds(), (1.0, 3.0));
        assert!(WindSpec::parse_range("wind_m_per_s", "1,3").is_err());
    }

    #[test]
    fn a_table_is_scaled_to_the_reference_speed_keeping_its_shape() {
        let w = Wind {
            profile: WindProfileKind::Table,
            heights_m: vec![0.0, 10.0, 1000.0],
            speeds_m_per_s: vec![1.0, 2.0, 6.0],
            ..Wind::default()
        };
        assert_eq!(w.speed_at_reference_m_per_s(), 2.0);
        let s = w.at_reference_speed(5.0).unwrap();
        assert_eq!(s.speeds_m_per_s, vec![2.5, 5.0, 15.0]);
        assert_eq!(s.speed_at_reference_m_per_s(), 5.0);
        let p = Wind::default().at_reference_speed(7.0).unwrap();
        assert_eq!(p.reference_speed_m_per_s, 7.0);
        let calm = Wind {
            speeds_m_per_s: vec![0.0, 0.0, 1.0],
            ..w
        };
        assert!(calm.at_reference_speed(3.0).is_err());
    }
}

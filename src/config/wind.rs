//! The wind of a design: the power law of paper Eq 6, or a measured profile (a table of
//! speeds at heights, from a CSV file or inline), with its checks and the record outputs keep.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::{non_negative, Error, Result};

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
    /// The speeds at `heights_m`, finite and ≥ 0 [m/s].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub speeds_m_per_s: Vec<f64>,
}

impl Default for Wind {
    fn default() -> Self {
        Self {
            reference_speed_m_per_s: 3.0,
            reference_height_m: 10.0,
            shear_exponent: 0.2,
            profile: WindProfileKind::Power,
            profile_file: None,
            heights_m: Vec::new(),
            speeds_m_per_s: Vec::new(),
        }
    }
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
}

impl Wind {
    /// The record of a measured wind for an output (None for the power law).
    pub fn record(&self) -> Option<WindRecord> {
        (self.profile == WindProfileKind::Table).then(|| WindRecord {
            profile: self.profile,
            profile_file: self.profile_file.clone(),
            heights_m: self.heights_m.clone(),
            speeds_m_per_s: self.speeds_m_per_s.clone(),
        })
    }

    /// The measured profile, for a `table` wind.
    pub fn table(&self) -> Option<crate::atmosphere::WindTable> {
        (self.profile == WindProfileKind::Table)
            .then(|| crate::atmosphere::WindTable::new(&self.heights_m, &self.speeds_m_per_s))
    }

    /// Use the measured profile in the CSV file `path` (columns `height_m,speed_m_per_s`).
    ///
    /// # Errors
    /// [`Error::Config`] for a file that cannot be read, lacks a column or has a cell that is
    /// not a number, naming the file and the row.
    pub fn load_profile_file(&mut self, path: &Path) -> Result<()> {
        let bad = |why: String| Error::Config(format!("wind profile {}: {why}", path.display()));
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| bad(format!("cannot read ({e})")))?;
        let header = reader
            .headers()
            .map_err(|e| bad(format!("no header ({e})")))?
            .clone();
        let column = |name: &str| {
            header.iter().position(|h| h == name).ok_or_else(|| {
                bad(format!(
                    "no column {name} (the columns are height_m,speed_m_per_s)"
                ))
            })
        };
        let (hc, vc) = (column("height_m")?, column("speed_m_per_s")?);
        let (mut heights, mut speeds) = (Vec::new(), Vec::new());
        for (k, record) in reader.records().enumerate() {
            let row = k + 1;
            let record = record.map_err(|e| bad(format!("row {row}: {e}")))?;
            let cell = |c: usize, name: &str| -> Result<f64> {
                let text = record.get(c).unwrap_or("");
                text.parse::<f64>()
                    .map_err(|_| bad(format!("row {row}: {name} = \"{text}\" is not a number")))
            };
            heights.push(cell(hc, "height_m")?);
            speeds.push(cell(vc, "speed_m_per_s")?);
        }
        self.profile = WindProfileKind::Table;
        self.profile_file = Some(path.to_path_buf());
        self.heights_m = heights;
        self.speeds_m_per_s = speeds;
        Ok(())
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
        if h.len() != v.len() || h.len() < 2 {
            return Err(invalid(
                "wind.heights_m".into(),
                h.len() as f64,
                format!(
                    "at least two points, with as many speeds ({} given) as heights (that many given)",
                    v.len()
                ),
            ));
        }
        for (k, (&hk, &vk)) in h.iter().zip(v).enumerate() {
            non_negative(&format!("wind.heights_m[{k}]"), hk)?;
            non_negative(&format!("wind.speeds_m_per_s[{k}]"), vk)?;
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

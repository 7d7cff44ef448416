//! Many robust designs from a CSV of requirement sets, answered in parallel; a bad row is
//! reported in place and the others still run.

use rayon::prelude::*;
use std::path::Path;

use crate::config::Config;
use crate::error::{Error, Result};

use super::{Objective, Requirements, RobustDesign, Seeds};
use crate::limits::Limits;

/// The columns a requirement CSV may have.
pub const COLUMNS: [&str; 18] = [
    "id",
    "wind_min_m_per_s",
    "wind_max_m_per_s",
    "min_altitude_m",
    "max_altitude_m",
    "min_drift_m",
    "max_drift_m",
    "max_stress_pa",
    "min_safety_factor",
    "max_diameter_m",
    "max_length_m",
    "min_east_m",
    "max_east_m",
    "min_north_m",
    "max_north_m",
    "allow_grounded",
    "objective",
    "availability",
];

/// One row: its id (the `id` cell, else the row number) and its requirements or why not.
#[derive(Debug, Clone, PartialEq)]
pub struct RequirementSet {
    /// The row's id.
    pub id: String,
    /// The requirements, or what is wrong with the row (naming the column and value).
    pub requirements: std::result::Result<Requirements, String>,
    /// The availability to reach over a site's profiles (`design-batch --profiles`), within
    /// (0, 1]; None for a design over a wind range.
    pub availability: Option<f64>,
}

/// Read a requirement CSV (header row; `wind_min_m_per_s` and `wind_max_m_per_s` required,
/// unless an `availability` column asks for availability designs, where a row without a wind
/// range is one).
///
/// # Errors
/// [`Error::Config`] for a file that cannot be read, an unknown column (listing the known
/// ones) or a missing wind column; a bad cell only fails its row.
pub fn read(path: &Path) -> Result<Vec<RequirementSet>> {
    let bad = |why: String| Error::config(format!("{}: {why}", path.display()));
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_path(path)
        .map_err(|e| bad(format!("cannot read ({e})")))?;
    let header = reader
        .headers()
        .map_err(|e| bad(format!("no header ({e})")))?
        .clone();
    for h in &header {
        if !COLUMNS.contains(&h) {
            return Err(bad(format!(
                "unknown column \"{h}\" (the columns are {})",
                COLUMNS.join(", ")
            )));
        }
    }
    let by_availability = header.iter().any(|h| h == "availability");
    for need in ["wind_min_m_per_s", "wind_max_m_per_s"] {
        if !by_availability && !header.iter().any(|h| h == need) {
            return Err(bad(format!(
                "no column {need} (or an availability column, with design-batch --profiles)"
            )));
        }
    }
    let mut sets = Vec::new();
    for (k, record) in reader.records().enumerate() {
        let row = k + 1;
        let set = match record {
            Err(e) => RequirementSet {
                id: row.to_string(),
                requirements: Err(format!("row {row}: {e}")),
                availability: None,
            },
            Ok(r) => {
                let cell = |name: &str| -> String {
                    header
                        .iter()
                        .position(|h| h == name)
                        .and_then(|c| r.get(c))
                        .unwrap_or("")
                        .to_owned()
                };
                let id = match cell("id").as_str() {
                    "" => row.to_string(),
                    s => s.to_owned(),
                };
                match parse_row(&cell) {
                    Ok((requirements, availability)) => RequirementSet {
                        requirements: Ok(requirements),
                        availability,
                        id,
                    },
                    Err(e) => RequirementSet {
                        requirements: Err(format!("row {row}: {e}")),
                        availability: None,
                        id,
                    },
                }
            }
        };
        sets.push(set);
    }
    Ok(sets)
}

fn parse_row(
    cell: &dyn Fn(&str) -> String,
) -> std::result::Result<(Requirements, Option<f64>), String> {
    let number = |name: &str| -> std::result::Result<Option<f64>, String> {
        match cell(name).as_str() {
            "" => Ok(None),
            t => t
                .parse::<f64>()
                .map(Some)
                .map_err(|_| format!("{name} = \"{t}\" is not a number")),
        }
    };
    let required = |name: &str| number(name)?.ok_or_else(|| format!("{name} is empty"));
    let allow_grounded = match cell("allow_grounded").to_ascii_lowercase().as_str() {
        "" | "false" | "0" | "no" => false,
        "true" | "1" | "yes" => true,
        t => return Err(format!("allow_grounded = \"{t}\" is not true or false")),
    };
    let objective = match cell("objective").as_str() {
        "" | "diameter" => Objective::Diameter,
        "length" => Objective::Length,
        t => return Err(format!("objective = \"{t}\" is not diameter or length")),
    };
    let availability = number("availability")?;
    if let Some(a) = availability {
        if !(a > 0.0 && a <= 1.0) {
            return Err(format!(
                "availability = {} is invalid: must be within (0, 1]",
                crate::error::number(a)
            ));
        }
    }
    let wind = |name: &str| match availability {
        // an availability design has no wind range: each profile is its wind
        Some(_) => number(name).map(|v| v.unwrap_or(0.0)),
        None => required(name),
    };
    let req = Requirements {
        wind_min_m_per_s: wind("wind_min_m_per_s")?,
        wind_max_m_per_s: wind("wind_max_m_per_s")?,
        min_altitude_m: number("min_altitude_m")?,
        max_altitude_m: number("max_altitude_m")?,
        min_drift_m: number("min_drift_m")?,
        max_drift_m: number("max_drift_m")?,
        limits: Limits {
            max_stress_pa: number("max_stress_pa")?,
            min_safety_factor: number("min_safety_factor")?,
            max_diameter_m: number("max_diameter_m")?,
            max_length_m: number("max_length_m")?,
        },
        place: super::Place {
            min_east_m: number("min_east_m")?,
            max_east_m: number("max_east_m")?,
            min_north_m: number("min_north_m")?,
            max_north_m: number("max_north_m")?,
        },
        allow_grounded,
        objective,
    };
    req.validate().map_err(|e| e.to_string())?;
    if availability.is_none() && req.wind_max_m_per_s <= req.wind_min_m_per_s {
        return Err(format!(
            "wind_max_m_per_s = {} must be above wind_min_m_per_s = {}",
            req.wind_max_m_per_s, req.wind_min_m_per_s
        ));
    }
    Ok((req, availability))
}

/// Answer every set in parallel on the current rayon pool, in input order; `seeds(A, B)` gives
/// the seeds of a range (None: they could not be had, which fails the rows of that range).
pub fn run<'s>(
    config: &Config,
    sets: &[RequirementSet],
    seeds: &(dyn Fn(f64, f64) -> Option<&'s Seeds> + Sync),
) -> Vec<std::result::Result<RobustDesign, String>> {
    sets.par_iter()
        .map(crate::cancel::carry(|set: &RequirementSet| {
            let req = set.requirements.as_ref().map_err(Clone::clone)?;
            if set.availability.is_some() {
                return Err("an availability row is answered over profiles, not here".into());
            }
            let s = seeds(req.wind_min_m_per_s, req.wind_max_m_per_s).ok_or_else(|| {
                format!(
                    "no seed database for {}:{} m/s",
                    req.wind_min_m_per_s, req.wind_max_m_per_s
                )
            })?;
            super::design(config, req, s).map_err(|e| e.to_string())
        }))
        .collect()
}

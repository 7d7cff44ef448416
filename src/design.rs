//! The design record: every quantity of one evaluated design (D, L), and the one list of the
//! design database's columns — name, unit and meaning — from which the Parquet schema, the
//! readers and the row access are derived.
//!
//! To add a column: add a [`Column`] variant (with its name, unit and description), a field
//! to [`Design`] filled in [`crate::model::Model::design`], and its arm in [`Design::value`]; the
//! store writes and reads it from then on (bump [`crate::store::SCHEMA_VERSION`]).

use serde::{Deserialize, Serialize};

use crate::model::Model;
use crate::tether::TetherSolution;

/// One column of the design database, in file order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Column {
    /// Balloon diameter D [m].
    DiameterM,
    /// Released (unstretched) tether length L [m].
    TetherLengthM,
    /// u = L / L_max(D) [-].
    LengthFraction,
    /// Balloon centre altitude H [m above ground].
    AltitudeM,
    /// Drift X [m].
    DriftM,
    /// Tension at the balloon [N].
    TensionTopN,
    /// Tension at the anchor [N].
    TensionGroundN,
    /// Largest stress along the tether [Pa].
    StressMaxPa,
    /// Failure strength / largest stress [-].
    SafetyFactor,
    /// Deformed tether length [m].
    DeformedLengthM,
    /// Tether angle at the balloon from the vertical [rad].
    AngleTopRad,
    /// Net lift F_B − W_bal [N].
    NetLiftN,
    /// Balloon drag [N].
    BalloonDragN,
    /// "ok" or why the cell failed.
    Status,
    /// Reference wind speed of the row [m/s] (wind-axis databases only).
    WindSpeedMPerS,
    /// L_max of the row's balloon at the row's wind [m] (wind-axis databases only).
    MaxLengthM,
    /// H_max of the row's balloon at the row's wind [m] (wind-axis databases only).
    MaxAltitudeM,
    /// Drift at L_max of the row's balloon at the row's wind [m] (wind-axis databases only).
    MaxDriftM,
    /// The balloon east of the anchor [m] (databases built in a wind that turns only).
    EastM,
    /// The balloon north of the anchor [m] (databases built in a wind that turns only).
    NorthM,
}

impl Column {
    /// Every column, in file order.
    pub const ALL: [Column; 14] = [
        Column::DiameterM,
        Column::TetherLengthM,
        Column::LengthFraction,
        Column::AltitudeM,
        Column::DriftM,
        Column::TensionTopN,
        Column::TensionGroundN,
        Column::StressMaxPa,
        Column::SafetyFactor,
        Column::DeformedLengthM,
        Column::AngleTopRad,
        Column::NetLiftN,
        Column::BalloonDragN,
        Column::Status,
    ];

    /// The key columns every row has (never null): the cell's place in the grid.
    pub const KEYS: [Column; 3] = [
        Column::DiameterM,
        Column::TetherLengthM,
        Column::LengthFraction,
    ];

    /// The value columns of a solved cell (null for a failed one), in file order.
    pub const VALUES: [Column; 10] = [
        Column::AltitudeM,
        Column::DriftM,
        Column::TensionTopN,
        Column::TensionGroundN,
        Column::StressMaxPa,
        Column::SafetyFactor,
        Column::DeformedLengthM,
        Column::AngleTopRad,
        Column::NetLiftN,
        Column::BalloonDragN,
    ];

    /// The columns a database with a wind axis adds after [`Column::ALL`] (never null): the
    /// row's wind speed and its balloon's reach in that wind.
    pub const WIND_AXIS: [Column; 4] = [
        Column::WindSpeedMPerS,
        Column::MaxLengthM,
        Column::MaxAltitudeM,
        Column::MaxDriftM,
    ];

    /// The columns a database built in a wind that turns adds last (null for a failed
    /// cell): where the balloon is, which its drift (the horizontal distance) no longer says.
    pub const PLACE: [Column; 2] = [Column::EastM, Column::NorthM];

    /// The value columns the query engine reads.
    pub const QUERY: [Column; 4] = [
        Column::AltitudeM,
        Column::DriftM,
        Column::StressMaxPa,
        Column::SafetyFactor,
    ];

    /// The column's name in files (SI unit suffix).
    pub fn name(self) -> &'static str {
        self.info().0
    }

    /// The column's unit, as written in docs (`-` for dimensionless, `text` for the status).
    pub fn unit(self) -> &'static str {
        self.info().1
    }

    /// What the column holds.
    pub fn description(self) -> &'static str {
        self.info().2
    }

    /// The column named `name`, if any.
    pub fn from_name(name: &str) -> Option<Column> {
        Column::ALL
            .into_iter()
            .chain(Column::WIND_AXIS)
            .chain(Column::PLACE)
            .find(|c| c.name() == name)
    }

    /// Whether the column is a number (every column but the status).
    pub fn is_numeric(self) -> bool {
        self != Column::Status
    }

    /// Whether a failed cell leaves it null (the values, and a wind-axis row's reach when
    /// the balloon has none in that wind).
    pub fn is_nullable(self) -> bool {
        Column::VALUES.contains(&self)
            || matches!(
                self,
                Column::MaxLengthM
                    | Column::MaxAltitudeM
                    | Column::MaxDriftM
                    | Column::EastM
                    | Column::NorthM
            )
    }

    fn info(self) -> (&'static str, &'static str, &'static str) {
        match self {
            Column::DiameterM => ("diameter_m", "m", "balloon diameter D"),
            Column::TetherLengthM => (
                "tether_length_m",
                "m",
                "released (unstretched) tether length L",
            ),
            Column::LengthFraction => ("length_fraction", "-", "u = L / L_max(D)"),
            Column::AltitudeM => (
                "altitude_m",
                "m",
                "balloon centre altitude H above the ground anchor",
            ),
            Column::DriftM => (
                "drift_m",
                "m",
                "drift X of the balloon: its horizontal distance from the anchor",
            ),
            Column::TensionTopN => ("tension_top_n", "N", "tether tension at the balloon"),
            Column::TensionGroundN => ("tension_ground_n", "N", "tether tension at the anchor"),
            Column::StressMaxPa => (
                "stress_max_pa",
                "Pa",
                "largest stress along the tether, T_max / A",
            ),
            Column::SafetyFactor => (
                "safety_factor",
                "-",
                "failure strength over the largest stress",
            ),
            Column::DeformedLengthM => ("deformed_length_m", "m", "stretched tether length"),
            Column::AngleTopRad => (
                "angle_top_rad",
                "rad",
                "tether angle at the balloon from the vertical",
            ),
            Column::NetLiftN => ("net_lift_n", "N", "net lift F_B − W_bal of the balloon"),
            Column::BalloonDragN => ("balloon_drag_n", "N", "drag on the balloon"),
            Column::Status => (
                "status",
                "text",
                "\"ok\", \"grounded\" (wind-axis databases: L > L_max in that wind) or why the cell failed",
            ),
            Column::WindSpeedMPerS => (
                "wind_speed_m_per_s",
                "m/s",
                "reference wind speed at the wind's reference height",
            ),
            Column::MaxLengthM => (
                "max_length_m",
                "m",
                "L_max of this balloon in this wind",
            ),
            Column::MaxAltitudeM => (
                "max_altitude_m",
                "m",
                "H_max of this balloon in this wind",
            ),
            Column::MaxDriftM => (
                "max_drift_m",
                "m",
                "drift at L_max of this balloon in this wind",
            ),
            Column::EastM => ("east_m", "m", "the balloon east of the anchor"),
            Column::NorthM => ("north_m", "m", "the balloon north of the anchor"),
        }
    }
}

impl std::fmt::Display for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Every quantity of one evaluated design: the balloon, its released length and the
/// equilibrium there (built by [`crate::model::Model::design`] from a tether solution).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// Released (unstretched) tether length L [m].
    pub tether_length_m: f64,
    /// Balloon centre altitude H [m above ground].
    pub altitude_m: f64,
    /// Drift X: the balloon's horizontal distance from the anchor [m].
    pub drift_m: f64,
    /// The balloon east of the anchor [m].
    #[serde(default)]
    pub east_m: f64,
    /// The balloon north of the anchor [m].
    #[serde(default)]
    pub north_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Largest stress along the tether [Pa].
    pub stress_max_pa: f64,
    /// Failure strength / largest stress [-].
    pub safety_factor: f64,
    /// Deformed tether length [m].
    pub deformed_length_m: f64,
    /// Tether angle at the balloon from the vertical [rad].
    pub angle_top_rad: f64,
    /// Tether angle at the anchor from the vertical [rad].
    pub angle_ground_rad: f64,
    /// Net lift F_B − W_bal [N].
    pub net_lift_n: f64,
    /// Balloon drag [N].
    pub balloon_drag_n: f64,
}

impl Design {
    /// The value of `column` (None for the grid's length fraction and the status, which a
    /// design alone does not know).
    pub fn value(&self, column: Column) -> Option<f64> {
        Some(match column {
            Column::DiameterM => self.diameter_m,
            Column::TetherLengthM => self.tether_length_m,
            Column::AltitudeM => self.altitude_m,
            Column::DriftM => self.drift_m,
            Column::EastM => self.east_m,
            Column::NorthM => self.north_m,
            Column::TensionTopN => self.tension_top_n,
            Column::TensionGroundN => self.tension_ground_n,
            Column::StressMaxPa => self.stress_max_pa,
            Column::SafetyFactor => self.safety_factor,
            Column::DeformedLengthM => self.deformed_length_m,
            Column::AngleTopRad => self.angle_top_rad,
            Column::NetLiftN => self.net_lift_n,
            Column::BalloonDragN => self.balloon_drag_n,
            Column::LengthFraction
            | Column::Status
            | Column::WindSpeedMPerS
            | Column::MaxLengthM
            | Column::MaxAltitudeM
            | Column::MaxDriftM => return None,
        })
    }
}

/// One database row (one (D, u) cell): its place in the grid and, if it was solved, the
/// design; otherwise why not.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignRow {
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// Released (unstretched) tether length L [m] (NaN-free: 0 for a failed diameter).
    pub tether_length_m: f64,
    /// u = L / L_max(D) [-].
    pub length_fraction: f64,
    /// The solved design, or the reason the cell failed.
    pub outcome: std::result::Result<Design, String>,
    /// In a database with a wind axis: the row's wind and how the tether hangs there.
    pub wind: Option<WindCell>,
}

/// The wind part of a row of a wind-axis database.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindCell {
    /// Reference wind speed [m/s].
    pub wind_speed_m_per_s: f64,
    /// L_max of the balloon in this wind [m].
    pub max_length_m: f64,
    /// H_max of the balloon in this wind [m above ground].
    pub max_altitude_m: f64,
    /// Drift at L_max in this wind [m].
    pub max_drift_m: f64,
    /// Whether L > L_max here (the design is the modelled grounded state).
    pub grounded: bool,
}

impl DesignRow {
    /// The row's value of a numeric `column` (None where the cell failed, and for the status).
    pub fn value(&self, column: Column) -> Option<f64> {
        match column {
            Column::DiameterM => Some(self.diameter_m),
            Column::TetherLengthM => Some(self.tether_length_m),
            Column::LengthFraction => Some(self.length_fraction),
            Column::Status => None,
            Column::WindSpeedMPerS => self.wind.map(|w| w.wind_speed_m_per_s),
            Column::MaxLengthM => self.wind.map(|w| w.max_length_m),
            Column::MaxAltitudeM => self.wind.map(|w| w.max_altitude_m),
            Column::MaxDriftM => self.wind.map(|w| w.max_drift_m),
            c => self.outcome.as_ref().ok().and_then(|d| d.value(c)),
        }
    }

    /// "ok", "grounded", or why the cell failed.
    pub fn status(&self) -> &str {
        match &self.outcome {
            Ok(_) if self.wind.is_some_and(|w| w.grounded) => "grounded",
            Ok(_) => "ok",
            Err(why) => why,
        }
    }

    /// Whether the cell was solved.
    pub fn is_ok(&self) -> bool {
        self.outcome.is_ok()
    }
}

/// The record is built here, where its fields are, from the march's solution and the
/// resolved balloon (kept off `model.rs`, which the marches use).
impl Model {
    /// The design record of this balloon in the equilibrium `s`: its largest stress and safety
    /// factor from the tether's largest tension.
    pub fn design(&self, s: &TetherSolution) -> Design {
        let stress = self.stress_pa(s.tension_max_n);
        Design {
            diameter_m: self.diameter_m(),
            tether_length_m: s.released_length_m,
            altitude_m: s.altitude_m,
            drift_m: s.drift_m,
            east_m: s.east_m,
            north_m: s.north_m,
            tension_top_n: s.tension_top_n,
            tension_ground_n: s.tension_ground_n,
            stress_max_pa: stress,
            safety_factor: self.safety_factor(stress),
            deformed_length_m: s.deformed_length_m,
            angle_top_rad: s.angle_top_rad,
            angle_ground_rad: s.angle_ground_rad,
            net_lift_n: s.net_lift_n,
            balloon_drag_n: s.balloon_drag_n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_has_a_unique_name_with_its_unit() {
        for c in Column::ALL {
            assert_eq!(Column::from_name(c.name()), Some(c));
            let suffix = c.name().rsplit('_').next().unwrap_or("");
            match c.unit() {
                "m" => assert_eq!(suffix, "m", "{c}"),
                "N" => assert_eq!(suffix, "n", "{c}"),
                "Pa" => assert_eq!(suffix, "pa", "{c}"),
                "rad" => assert_eq!(suffix, "rad", "{c}"),
                _ => {}
            }
            assert!(!c.description().is_empty());
        }
        assert_eq!(Column::from_name("typo"), None);
        let split: Vec<Column> = Column::KEYS
            .into_iter()
            .chain(Column::VALUES)
            .chain([Column::Status])
            .collect();
        assert_eq!(split, Column::ALL);
    }

    #[test]
    fn a_failed_row_has_keys_but_no_values() {
        let row = DesignRow {
            diameter_m: 3.0,
            tether_length_m: 0.0,
            length_fraction: 0.5,
            outcome: Err("why".into()),
            wind: None,
        };
        assert_eq!(row.value(Column::DiameterM), Some(3.0));
        assert_eq!(row.value(Column::LengthFraction), Some(0.5));
        assert_eq!(row.value(Column::AltitudeM), None);
        assert_eq!(row.status(), "why");
    }
}

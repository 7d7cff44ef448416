//! One output row of a batch, how it was answered, and its columns (one list for the CSV header,
//! the JSON fields and the Parquet schema).

use serde::Serialize;

use crate::error::Error;
use crate::query::{Answer, Status};

/// One output row of a batch (the CSV, Parquet and JSON columns, in order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatchRow {
    /// The row's `id` cell (empty without one).
    pub id: String,
    /// Target drift X\* [m].
    pub target_drift_m: Option<f64>,
    /// Target altitude H\* [m].
    pub target_altitude_m: Option<f64>,
    /// Given diameter D [m].
    pub target_diameter_m: Option<f64>,
    /// Given released length L [m].
    pub target_tether_length_m: Option<f64>,
    /// `exact`, `nearest`, `infeasible` (a valid question no design answers) or `error`.
    pub status: RowStatus,
    /// Answer: diameter [m].
    pub diameter_m: Option<f64>,
    /// Answer: released length [m].
    pub tether_length_m: Option<f64>,
    /// Answer: drift, the horizontal distance from the anchor [m].
    pub drift_m: Option<f64>,
    /// Answer: the balloon east of the anchor [m].
    pub east_m: Option<f64>,
    /// Answer: the balloon north of the anchor [m].
    pub north_m: Option<f64>,
    /// Answer: altitude [m].
    pub altitude_m: Option<f64>,
    /// Distance of the answer from the targets [m].
    pub distance_m: Option<f64>,
    /// Tension at the balloon [N].
    pub tension_top_n: Option<f64>,
    /// Largest tether stress [Pa].
    pub stress_max_pa: Option<f64>,
    /// Safety factor [-].
    pub safety_factor: Option<f64>,
    /// Model evaluations of the refinement.
    pub refine_iterations: Option<u64>,
    /// Number of designs found.
    pub n_solutions: usize,
    /// The row's error (empty when answered).
    pub error: String,
}

impl BatchRow {
    /// A row with no targets and no answer: status `error`, no message, every number
    /// missing (the kind of each column's cell).
    pub fn empty() -> Self {
        BatchRow {
            id: String::new(),
            target_drift_m: None,
            target_altitude_m: None,
            target_diameter_m: None,
            target_tether_length_m: None,
            status: RowStatus::Error,
            diameter_m: None,
            tether_length_m: None,
            drift_m: None,
            east_m: None,
            north_m: None,
            altitude_m: None,
            distance_m: None,
            tension_top_n: None,
            stress_max_pa: None,
            safety_factor: None,
            refine_iterations: None,
            n_solutions: 0,
            error: String::new(),
        }
    }

    /// The row of `result` for the targets `t`.
    pub(super) fn new(
        id: String,
        t: [Option<f64>; 4],
        result: std::result::Result<Answer, RowError>,
    ) -> Self {
        let mut row = BatchRow {
            id,
            target_drift_m: t[0],
            target_altitude_m: t[1],
            target_diameter_m: t[2],
            target_tether_length_m: t[3],
            ..Self::empty()
        };
        match result {
            Ok(a) => {
                row.status = match a.status {
                    Status::Exact => RowStatus::Exact,
                    Status::Nearest => RowStatus::Nearest,
                };
                row.n_solutions = a.solutions.len();
                if let Some(s) = a.solutions.first() {
                    row.diameter_m = Some(s.diameter_m);
                    row.tether_length_m = Some(s.tether_length_m);
                    row.drift_m = Some(s.drift_m);
                    row.east_m = Some(s.east_m);
                    row.north_m = Some(s.north_m);
                    row.altitude_m = Some(s.altitude_m);
                    row.distance_m = Some(s.distance_m);
                    row.tension_top_n = Some(s.tension_top_n);
                    row.stress_max_pa = Some(s.stress_max_pa);
                    row.safety_factor = Some(s.safety_factor);
                    row.refine_iterations = Some(s.refine_iterations);
                }
            }
            Err(e) => {
                if e.infeasible {
                    row.status = RowStatus::Infeasible;
                }
                row.error = e.message;
            }
        }
        row
    }
}

/// Why a row has no answer.
pub(super) struct RowError {
    /// `row N: ` and why.
    pub(super) message: String,
    /// A valid question that no design answers.
    infeasible: bool,
}

impl RowError {
    pub(super) fn of(row: usize, e: &Error) -> Self {
        Self {
            message: format!("row {row}: {e}"),
            infeasible: matches!(e, Error::NoFeasibleDesign { .. }),
        }
    }

    pub(super) fn bad(row: usize, why: &str) -> Self {
        Self {
            message: format!("row {row}: {why}"),
            infeasible: false,
        }
    }
}

/// How a row of a batch was answered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RowStatus {
    /// Every target met ([`Status::Exact`]).
    Exact,
    /// Only the nearest feasible design ([`Status::Nearest`]).
    Nearest,
    /// A valid question that no design answers within the limits.
    Infeasible,
    /// The row could not be read or answered (its `error` says why).
    Error,
}

impl RowStatus {
    /// The name in the `status` column.
    pub fn name(self) -> &'static str {
        match self {
            RowStatus::Exact => "exact",
            RowStatus::Nearest => "nearest",
            RowStatus::Infeasible => "infeasible",
            RowStatus::Error => "error",
        }
    }

    /// The status named `name` in a written `status` column (anything else is an error row).
    pub fn of_name(name: &str) -> Self {
        match name {
            "exact" => RowStatus::Exact,
            "nearest" => RowStatus::Nearest,
            "infeasible" => RowStatus::Infeasible,
            _ => RowStatus::Error,
        }
    }
}

/// One output column of a batch, in [`BatchRow`] order (the CSV header, the Parquet schema).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BatchColumn {
    /// `id`.
    Id,
    /// `target_drift_m`.
    TargetDriftM,
    /// `target_altitude_m`.
    TargetAltitudeM,
    /// `target_diameter_m`.
    TargetDiameterM,
    /// `target_tether_length_m`.
    TargetTetherLengthM,
    /// `status`.
    Status,
    /// `diameter_m`.
    DiameterM,
    /// `tether_length_m`.
    TetherLengthM,
    /// `drift_m`.
    DriftM,
    /// `east_m`.
    EastM,
    /// `north_m`.
    NorthM,
    /// `altitude_m`.
    AltitudeM,
    /// `distance_m`.
    DistanceM,
    /// `tension_top_n`.
    TensionTopN,
    /// `stress_max_pa`.
    StressMaxPa,
    /// `safety_factor`.
    SafetyFactor,
    /// `refine_iterations`.
    RefineIterations,
    /// `n_solutions`.
    NSolutions,
    /// `error`.
    Error,
}

/// One cell of a batch row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BatchCell<'a> {
    /// Text (never missing).
    Text(&'a str),
    /// A number, missing where the row has none.
    Number(Option<f64>),
    /// A count, missing where the row has none.
    Count(Option<u64>),
}

impl BatchColumn {
    /// Every column, in file order.
    pub const ALL: [BatchColumn; 19] = [
        BatchColumn::Id,
        BatchColumn::TargetDriftM,
        BatchColumn::TargetAltitudeM,
        BatchColumn::TargetDiameterM,
        BatchColumn::TargetTetherLengthM,
        BatchColumn::Status,
        BatchColumn::DiameterM,
        BatchColumn::TetherLengthM,
        BatchColumn::DriftM,
        BatchColumn::EastM,
        BatchColumn::NorthM,
        BatchColumn::AltitudeM,
        BatchColumn::DistanceM,
        BatchColumn::TensionTopN,
        BatchColumn::StressMaxPa,
        BatchColumn::SafetyFactor,
        BatchColumn::RefineIterations,
        BatchColumn::NSolutions,
        BatchColumn::Error,
    ];

    /// The column's name.
    pub fn name(self) -> &'static str {
        use BatchColumn as C;
        match self {
            C::Id => "id",
            C::TargetDriftM => "target_drift_m",
            C::TargetAltitudeM => "target_altitude_m",
            C::TargetDiameterM => "target_diameter_m",
            C::TargetTetherLengthM => "target_tether_length_m",
            C::Status => "status",
            C::DiameterM => "diameter_m",
            C::TetherLengthM => "tether_length_m",
            C::DriftM => "drift_m",
            C::EastM => "east_m",
            C::NorthM => "north_m",
            C::AltitudeM => "altitude_m",
            C::DistanceM => "distance_m",
            C::TensionTopN => "tension_top_n",
            C::StressMaxPa => "stress_max_pa",
            C::SafetyFactor => "safety_factor",
            C::RefineIterations => "refine_iterations",
            C::NSolutions => "n_solutions",
            C::Error => "error",
        }
    }

    /// Row `r`'s cell in this column.
    pub fn cell(self, r: &BatchRow) -> BatchCell<'_> {
        use BatchCell::{Count, Number, Text};
        use BatchColumn as C;
        match self {
            C::Id => Text(&r.id),
            C::TargetDriftM => Number(r.target_drift_m),
            C::TargetAltitudeM => Number(r.target_altitude_m),
            C::TargetDiameterM => Number(r.target_diameter_m),
            C::TargetTetherLengthM => Number(r.target_tether_length_m),
            C::Status => Text(r.status.name()),
            C::DiameterM => Number(r.diameter_m),
            C::TetherLengthM => Number(r.tether_length_m),
            C::DriftM => Number(r.drift_m),
            C::EastM => Number(r.east_m),
            C::NorthM => Number(r.north_m),
            C::AltitudeM => Number(r.altitude_m),
            C::DistanceM => Number(r.distance_m),
            C::TensionTopN => Number(r.tension_top_n),
            C::StressMaxPa => Number(r.stress_max_pa),
            C::SafetyFactor => Number(r.safety_factor),
            C::RefineIterations => Count(r.refine_iterations),
            C::NSolutions => Count(Some(r.n_solutions as u64)),
            C::Error => Text(&r.error),
        }
    }
}

//! The question: targets and limits as given ([`Query`]: [`Target`], [`Limits`],
//! [`Metric`]), checked into a typed [`Question`], and the answer ([`Answer`]: a [`Status`] and
//! [`Solution`]s).

use serde::Serialize;

use crate::design::{Column, Design};
use crate::error::{Error, Names, Result};
pub use crate::limits::Limits;
use crate::tether::TetherSolution;

/// A design is exact when it reproduces each target to this [m].
pub const EXACT_TOLERANCE_M: f64 = 0.01;

/// How "nearest" is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Metric {
    /// Euclidean distance in metres.
    #[default]
    Euclidean,
    /// Each quantity relative to its target.
    Relative,
}

/// What is asked: exactly two of the four given.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Target {
    /// Target drift X\* [m].
    pub drift_m: Option<f64>,
    /// Target altitude H\* [m above ground].
    pub altitude_m: Option<f64>,
    /// Given diameter D [m].
    pub diameter_m: Option<f64>,
    /// Given released length L [m].
    pub tether_length_m: Option<f64>,
}

/// A question.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Query {
    /// Targets and given values.
    pub target: Target,
    /// Limits.
    pub constraints: Limits,
    /// Distance measure for the nearest design.
    pub metric: Metric,
}

/// The one target of a 1-D question (D or L given): a drift or an altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Given {
    /// Target drift X\* [m].
    Drift(f64),
    /// Target altitude H\* [m above ground].
    Altitude(f64),
}

impl Given {
    /// The target value [m].
    pub fn target(self) -> f64 {
        match self {
            Given::Drift(v) | Given::Altitude(v) => v,
        }
    }

    /// The value a design has of the targeted quantity [m].
    pub fn of(self, s: &TetherSolution) -> f64 {
        match self {
            Given::Drift(_) => s.drift_m,
            Given::Altitude(_) => s.altitude_m,
        }
    }

    /// The signed miss of a design, its value minus the target [m].
    pub fn miss(self, s: &TetherSolution) -> f64 {
        self.of(s) - self.target()
    }

    /// The database column of the targeted quantity.
    pub fn column(self) -> Column {
        match self {
            Given::Drift(_) => Column::DriftM,
            Given::Altitude(_) => Column::AltitudeM,
        }
    }

    /// The altitude target, if that is what is given.
    pub fn altitude(self) -> Option<f64> {
        match self {
            Given::Altitude(h) => Some(h),
            Given::Drift(_) => None,
        }
    }
}

/// A checked question: which two quantities are given, with their values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Question {
    /// X\* and H\*: find D and L.
    DriftAltitude {
        /// Target drift X\* [m].
        drift_m: f64,
        /// Target altitude H\* [m above ground].
        altitude_m: f64,
    },
    /// D and X\* or H\*: find L.
    Diameter {
        /// Given diameter D [m].
        diameter_m: f64,
        /// The target.
        given: Given,
    },
    /// L and X\* or H\*: find D.
    Length {
        /// Given released length L [m].
        tether_length_m: f64,
        /// The target.
        given: Given,
    },
    /// D and L: the design forward.
    Forward {
        /// Given diameter D [m].
        diameter_m: f64,
        /// Given released length L [m].
        tether_length_m: f64,
    },
}

impl TryFrom<Target> for Question {
    type Error = Error;

    /// Exactly two of the four, each finite and in range.
    fn try_from(t: Target) -> Result<Self> {
        Self::of(t, Names::Keywords)
    }
}

impl Question {
    /// The question of targets `t`: exactly two of the four, each finite and in range; a
    /// wrong count names the targets as `names` spells them.
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] for a wrong count, [`Error::InvalidParameter`] for a value
    /// out of range.
    pub fn of(t: Target, names: Names) -> Result<Self> {
        let names: Vec<String> = ["drift_m", "altitude_m", "diameter_m", "tether_length_m"]
            .into_iter()
            .map(|n| names.target(n))
            .collect();
        let given: Vec<&str> = [t.drift_m, t.altitude_m, t.diameter_m, t.tether_length_m]
            .iter()
            .zip(&names)
            .filter_map(|(v, name)| v.map(|_| name.as_str()))
            .collect();
        if given.len() != 2 {
            return Err(Error::InvalidQuestion(format!(
                "give exactly two of {}: {} given{}",
                names.join(", "),
                given.len(),
                match given.len() {
                    0 => String::new(),
                    _ => format!(" ({})", given.join(", ")),
                }
            )));
        }
        for (name, v, positive) in [
            ("drift_m", t.drift_m, false),
            ("altitude_m", t.altitude_m, true),
            ("diameter_m", t.diameter_m, true),
            ("tether_length_m", t.tether_length_m, false),
        ] {
            if let Some(v) = v {
                if positive {
                    crate::error::positive(name, v)?
                } else {
                    crate::error::non_negative(name, v)?
                }
            }
        }
        let one = |x: Option<f64>, h: Option<f64>| match (x, h) {
            (Some(x), _) => Given::Drift(x),
            (_, Some(h)) => Given::Altitude(h),
            _ => unreachable!("two of four are given"),
        };
        Ok(
            match (t.drift_m, t.altitude_m, t.diameter_m, t.tether_length_m) {
                (Some(drift_m), Some(altitude_m), None, None) => Question::DriftAltitude {
                    drift_m,
                    altitude_m,
                },
                (x, h, Some(diameter_m), None) => Question::Diameter {
                    diameter_m,
                    given: one(x, h),
                },
                (x, h, None, Some(tether_length_m)) => Question::Length {
                    tether_length_m,
                    given: one(x, h),
                },
                (_, _, Some(diameter_m), Some(tether_length_m)) => Question::Forward {
                    diameter_m,
                    tether_length_m,
                },
                _ => unreachable!("two of four are given"),
            },
        )
    }
}

/// Exact or only nearest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Every target met to [`EXACT_TOLERANCE_M`].
    Exact,
    /// No design meets the targets: the closest feasible one.
    Nearest,
}

impl Status {
    /// Exact if a design misses its targets by at most [`EXACT_TOLERANCE_M`], else nearest.
    pub(super) fn of_miss(miss_m: f64) -> Self {
        if miss_m.abs() <= EXACT_TOLERANCE_M {
            Self::Exact
        } else {
            Self::Nearest
        }
    }

    /// The status as written in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Status::Exact => "exact",
            Status::Nearest => "nearest",
        }
    }
}

/// One design, as a query answers it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Solution {
    /// Balloon diameter [m].
    pub diameter_m: f64,
    /// Released length [m].
    pub tether_length_m: f64,
    /// Drift: the balloon's horizontal distance from the anchor [m] (what an X target asks).
    pub drift_m: f64,
    /// The balloon east of the anchor [m].
    pub east_m: f64,
    /// The balloon north of the anchor [m].
    pub north_m: f64,
    /// The bearing from the anchor to the balloon, clockwise from north [deg].
    pub bearing_deg: f64,
    /// Altitude [m above ground].
    pub altitude_m: f64,
    /// Euclidean distance of the given quantities from their targets [m].
    pub distance_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Largest tether stress [Pa].
    pub stress_max_pa: f64,
    /// Safety factor [-].
    pub safety_factor: f64,
    /// Model evaluations spent refining it.
    pub refine_iterations: u64,
}

impl Solution {
    /// The answer row of `design` for the targets `t`.
    pub(super) fn new(design: &Design, t: &Target, refine_iterations: u64) -> Self {
        let mut s = Solution {
            diameter_m: design.diameter_m,
            tether_length_m: design.tether_length_m,
            drift_m: design.drift_m,
            east_m: design.east_m,
            north_m: design.north_m,
            bearing_deg: crate::atmosphere::bearing_deg(design.east_m, design.north_m),
            altitude_m: design.altitude_m,
            distance_m: 0.0,
            tension_top_n: design.tension_top_n,
            stress_max_pa: design.stress_max_pa,
            safety_factor: design.safety_factor,
            refine_iterations,
        };
        s.distance_m = distance(t, &s);
        s
    }
}

/// The answer to a query.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Answer {
    /// Exact or nearest.
    pub status: Status,
    /// Designs, the primary one first.
    pub solutions: Vec<Solution>,
    /// The question.
    pub target: Target,
    /// A measured wind's points (absent for the power law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<crate::config::WindRecord>,
}

pub(super) fn invalid(field: &str, value: f64, expected: &str) -> Error {
    Error::InvalidParameter {
        field: field.into(),
        value,
        expected: expected.into(),
    }
}

impl Query {
    /// The checked question: exactly two of the four targets, each finite and in range, and
    /// each constraint finite and positive.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the offending input.
    pub fn question(&self) -> Result<Question> {
        self.question_as(Names::Keywords)
    }

    /// [`Query::question`], naming the targets as `names` spells them.
    ///
    /// # Errors
    /// As [`Query::question`].
    pub fn question_as(&self, names: Names) -> Result<Question> {
        let question = Question::of(self.target, names)?;
        self.constraints.validate()?;
        Ok(question)
    }

    /// Check the question (see [`Query::question`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the offending input.
    pub fn validate(&self) -> Result<()> {
        self.question().map(|_| ())
    }

    /// [`Query::validate`], naming the targets as `names` spells them.
    ///
    /// # Errors
    /// As [`Query::validate`].
    pub fn validate_as(&self, names: Names) -> Result<()> {
        self.question_as(names).map(|_| ())
    }
}

/// Euclidean distance of a design's given quantities from the targets [m]; a target so far
/// (1e300 m) that the sum of squares overflows is measured by `hypot` instead, which stays
/// finite.
fn distance(t: &Target, s: &Solution) -> f64 {
    let gaps: Vec<f64> = [
        (t.drift_m, s.drift_m),
        (t.altitude_m, s.altitude_m),
        (t.diameter_m, s.diameter_m),
        (t.tether_length_m, s.tether_length_m),
    ]
    .iter()
    .filter_map(|(target, value)| target.map(|v| value - v))
    .collect();
    let d2: f64 = gaps.iter().map(|g| g * g).sum();
    if d2.is_finite() {
        d2.sqrt()
    } else {
        gaps.iter().fold(0.0, |d, g| d.hypot(*g))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_query_needs_exactly_two_givens() {
        let q = Query {
            target: Target {
                drift_m: Some(1.0),
                ..Default::default()
            },
            ..Default::default()
        };
        assert!(q
            .validate()
            .unwrap_err()
            .to_string()
            .contains("exactly two"));
        let q = Query {
            target: Target {
                drift_m: Some(-1.0),
                altitude_m: Some(5.0),
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(
            q.validate().unwrap_err().to_string(),
            "drift_m = -1 is invalid: must be finite and ≥ 0"
        );
    }

    #[test]
    fn each_pair_of_givens_is_its_own_question() {
        let t = |x, h, d, l| Target {
            drift_m: x,
            altitude_m: h,
            diameter_m: d,
            tether_length_m: l,
        };
        let q = |t| Question::try_from(t).unwrap();
        assert_eq!(
            q(t(Some(1.0), Some(2.0), None, None)),
            Question::DriftAltitude {
                drift_m: 1.0,
                altitude_m: 2.0
            }
        );
        assert_eq!(
            q(t(None, Some(2.0), Some(3.0), None)),
            Question::Diameter {
                diameter_m: 3.0,
                given: Given::Altitude(2.0)
            }
        );
        assert_eq!(
            q(t(Some(1.0), None, None, Some(4.0))),
            Question::Length {
                tether_length_m: 4.0,
                given: Given::Drift(1.0)
            }
        );
        assert_eq!(
            q(t(None, None, Some(3.0), Some(4.0))),
            Question::Forward {
                diameter_m: 3.0,
                tether_length_m: 4.0
            }
        );
        assert!(Question::try_from(t(Some(1.0), Some(2.0), Some(3.0), None)).is_err());
    }
}

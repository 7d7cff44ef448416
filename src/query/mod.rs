//! Inverse design on the database: given any two of diameter D, released length L, drift X and
//! altitude H, find the other two (paper §5.2), refined on the forward model so that answers
//! are not limited by the grid spacing.
//!
//! A [`Query`] (the two givens as a [`Target`], [`Constraints`], a [`Metric`]) is checked and
//! turned into a typed [`Question`]; [`Engine::answer`] sends each kind to its own module:
//!
//! - **X\* and H\*** ([`drift_altitude`]): the isolines X(D, u) = X\* and H(D, u) = H\* of the
//!   database grid ([`isoline`]: marching squares, the `contour` crate, with its half-cell
//!   origin and its border rings split into open polylines, run only in windows around the
//!   cells where both X − X\* and H − H\* change sign) are intersected ([`intersect`]); each
//!   intersection seeds a Brent root in D of X(D, H\*) − X\*, where one continuous march with
//!   the balloon at H\* gives X and L at once, so the refined design hits H\* exactly and X\* to
//!   the root tolerance. Several intersections → all, sorted by tether length. None (or none
//!   within the constraints) → the nearest feasible design ([`nearest`]): the closest grid cell
//!   by the metric (brute force over the whole grid), refined on the model along the boundary
//!   it lies on (the maxima curve L = L_max(D), each H_max root started from the database's
//!   maxima row, or a diameter bound; argmin's Brent minimiser started on the parabola through
//!   the grid's distances) or, with stress, safety-factor or length limits, inside (argmin's
//!   Nelder–Mead); a refinement is kept only if it is feasible and closer.
//! - **D and X\* or H\*** ([`given_diameter`]): a root on the ascent path of that balloon
//!   (Brent in H); out of reach → the nearest end (usually L_max).
//! - **L and X\* or H\*** ([`given_length`]): the grid diameters that reach L bracket a Brent
//!   root in D on the model (with H\*: L(D, H\*) = L, one march per step; with X\*: each step a
//!   Brent root in H of L(H) = L bracketed from the grid). Below the first column that reaches
//!   L lies the edge L_max(D) = L (Brent on L_max(D)); between it and that column there may be
//!   a root, and it is where the nearest lies when the target is beyond the small-balloon end.
//!   No sign change → the nearest: an end of the line, or a Brent minimisation between grid
//!   diameters.
//! - **D and L**: a forward evaluation.
//!
//! Constraints (maximum stress, minimum safety factor, maximum diameter, maximum length) make a
//! design infeasible. In the X\*/H\* case they shape the nearest-feasible search. In the 1-D
//! cases the length and diameter limits bound the line; a stress or safety-factor limit (one
//! stress limit: the safety factor's is the failure strength over it) that the free answer
//! breaks is searched along the line ([`limited`]: 33 altitudes of the ascent for D; for L the
//! L_max edge and the grid diameters): a root between feasible samples, else the nearest of the
//! best feasible sample and the points where the stress meets the limit. A question none of
//! whose designs meets the constraints has no answer: [`Error::NoFeasibleDesign`].
//!
//! Accuracy: exact answers reproduce their targets to the root tolerance (≪ 1 mm); a nearest
//! answer on the maxima curve carries a few mm of noise, and its place along the curve about
//! 1e-3 m in D: L_max and X there are ill-conditioned where the tether meets the ground
//! tangentially (near touchdown h ≈ (L − s)²/2R, so an integrator error δh in height moves the
//! touchdown by √(2R δh)), and the distance is flat along the curve.
//!
//! A batch of questions ([`batch`]) runs on rayon's pool, one row per question.

pub mod batch;
mod drift_altitude;
mod evaluate;
mod given_diameter;
mod given_length;
mod grid;
pub mod intersect;
pub mod isoline;
mod limited;
mod nearest;

use serde::Serialize;

use crate::ascent::{self, Reach};
use crate::config::Config;
use crate::design::{Column, Design};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::store::DesignTable;
use crate::tether::TetherSolution;
use crate::Method;

pub use intersect::Polyline;

use grid::Grid;

/// A design is exact when it reproduces each target to this [m].
pub const EXACT_TOLERANCE_M: f64 = 0.01;

/// Limits a design must respect.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Constraints {
    /// Largest tether stress [Pa].
    pub max_stress_pa: Option<f64>,
    /// Smallest safety factor [-].
    pub min_safety_factor: Option<f64>,
    /// Largest balloon diameter [m].
    pub max_diameter_m: Option<f64>,
    /// Largest released length [m].
    pub max_length_m: Option<f64>,
}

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
    pub constraints: Constraints,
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
        let given = [t.drift_m, t.altitude_m, t.diameter_m, t.tether_length_m]
            .iter()
            .filter(|v| v.is_some())
            .count();
        if given != 2 {
            return Err(invalid(
                "query",
                given as f64,
                "exactly two of drift_m, altitude_m, diameter_m, tether_length_m (got that many)",
            ));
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
    fn of_miss(miss_m: f64) -> Self {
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
    /// Drift [m].
    pub drift_m: f64,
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
    fn new(design: &Design, t: &Target, refine_iterations: u64) -> Self {
        let mut s = Solution {
            diameter_m: design.diameter_m,
            tether_length_m: design.tether_length_m,
            drift_m: design.drift_m,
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
}

fn invalid(field: &str, value: f64, expected: &str) -> Error {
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
        let question = Question::try_from(self.target)?;
        let c = &self.constraints;
        for (name, v) in [
            ("max_stress_pa", c.max_stress_pa),
            ("min_safety_factor", c.min_safety_factor),
            ("max_diameter_m", c.max_diameter_m),
            ("max_length_m", c.max_length_m),
        ] {
            if let Some(v) = v {
                crate::error::positive(name, v)?;
            }
        }
        Ok(question)
    }

    /// Check the question (see [`Query::question`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the offending input.
    pub fn validate(&self) -> Result<()> {
        self.question().map(|_| ())
    }
}

/// The designs of an answer and whether they are exact.
type Found = (Status, Vec<Solution>);

/// The query engine: a database and the parameters it was built with.
pub struct Engine<'a> {
    config: &'a Config,
    /// The database's design resolved (tether area and strength for stresses).
    base: Model,
    grid: Grid<'a>,
}

impl<'a> Engine<'a> {
    /// An engine over `table`, whose parameters must be `config` (see
    /// [`crate::store::check_matches`]).
    ///
    /// # Errors
    /// [`Error::Database`] if `table` lacks a column the engine reads ([`Column::QUERY`]),
    /// [`Error::InvalidParameter`] for an invalid `config`.
    pub fn new(table: &'a DesignTable, config: &'a Config) -> Result<Self> {
        Ok(Self {
            config,
            base: Model::new(&config.with_diameter_m(table.meta.grid.d_min_m))?,
            grid: Grid::new(table)?,
        })
    }

    /// The database the engine answers from.
    pub fn table(&self) -> &DesignTable {
        self.grid.table
    }

    fn model(&self, d: f64) -> Result<Model> {
        Model::new(&self.config.with_diameter_m(d))
    }

    /// What balloon `m` reaches (its H_max root started from the maxima row), or None if it
    /// does not fly.
    fn reach(&self, m: &Model) -> Option<Reach> {
        let hint = self.grid.max_altitude_hint(m.diameter_m());
        ascent::reach(m, Method::Continuous, hint).ok()
    }

    /// The diameters a question may use: the grid's, up to its diameter limit.
    fn d_range(&self, q: &Query) -> (f64, f64) {
        let g = &self.grid.table.meta.grid;
        let hi = q
            .constraints
            .max_diameter_m
            .map_or(g.d_max_m, |m| m.min(g.d_max_m));
        (g.d_min_m, hi)
    }

    /// The answer row of balloon `d` in equilibrium `s`.
    fn solution(&self, d: f64, s: &TetherSolution, q: &Query, iterations: u64) -> Solution {
        let design = Design {
            diameter_m: d,
            ..self.base.design(s)
        };
        Solution::new(&design, &q.target, iterations)
    }

    /// The largest tether stress of `s` [Pa].
    fn stress_pa(&self, s: &TetherSolution) -> f64 {
        self.base.stress_pa(s.tension_max_n)
    }

    fn feasible(&self, s: &Solution, q: &Query) -> bool {
        let c = &q.constraints;
        c.max_stress_pa.is_none_or(|m| s.stress_max_pa <= m)
            && c.min_safety_factor.is_none_or(|m| s.safety_factor >= m)
            && c.max_diameter_m.is_none_or(|m| s.diameter_m <= m + 1e-12)
            && c.max_length_m.is_none_or(|m| s.tether_length_m <= m + 1e-9)
    }

    /// Answer `q`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a malformed query, [`Error::LengthBeyondMax`] for a D and
    /// L that do not fit, [`Error::NoFeasibleDesign`] when no design meets the constraints, or
    /// a solver failure.
    pub fn answer(&self, q: &Query) -> Result<Answer> {
        let (status, solutions) = match q.question()? {
            Question::DriftAltitude {
                drift_m,
                altitude_m,
            } => self.drift_and_altitude(q, drift_m, altitude_m)?,
            Question::Diameter { diameter_m, given } => {
                let free = self.given_diameter(q, diameter_m, given)?;
                if free.1.iter().all(|s| self.feasible(s, q)) {
                    free
                } else {
                    self.diameter_line_limited(q, diameter_m, given)?
                }
            }
            Question::Length {
                tether_length_m,
                given,
            } => {
                let free = self.given_length(q, tether_length_m, given)?;
                if free.1.iter().all(|s| self.feasible(s, q)) {
                    free
                } else {
                    self.length_line_limited(q, tether_length_m, given)?
                }
            }
            Question::Forward {
                diameter_m,
                tether_length_m,
            } => {
                let m = self.model(diameter_m)?;
                let s = ascent::profile(
                    &m,
                    Method::Continuous,
                    tether_length_m,
                    ascent::Lookup::Root,
                    0.0,
                )?;
                (Status::Exact, vec![self.solution(diameter_m, &s, q, 0)])
            }
        };
        if let Some(s) = solutions.iter().find(|s| !self.feasible(s, q)) {
            return Err(Error::NoFeasibleDesign {
                reason: format!(
                    "the given design (D = {} m, L = {} m: stress {} Pa, safety factor {}) breaks the constraints; relax --max-stress-pa / --min-safety-factor",
                    s.diameter_m, s.tether_length_m, s.stress_max_pa, s.safety_factor
                ),
            });
        }
        Ok(Answer {
            status,
            solutions,
            target: q.target,
        })
    }
}

/// The weights of the squared misses in X and H under `metric` (the squared distance is
/// w_x (X − X\*)² + w_h (H − H\*)²).
fn weights(x: f64, h: f64, metric: Metric) -> (f64, f64) {
    match metric {
        Metric::Euclidean => (1.0, 1.0),
        Metric::Relative => (x.abs().max(1e-9).powi(-2), h.abs().max(1e-9).powi(-2)),
    }
}

/// The abscissa of the vertex of the parabola through three points, if it opens upwards.
fn parabola_vertex(p: [(f64, f64); 3]) -> Option<f64> {
    let [(x0, y0), (x1, y1), (x2, y2)] = p;
    let (a, b) = ((y1 - y0) / (x1 - x0), (y2 - y1) / (x2 - x1));
    let curvature = (b - a) / (x2 - x0);
    // y = y0 + a (x − x0) + curvature (x − x0)(x − x1)
    (curvature > 0.0 && curvature.is_finite()).then(|| 0.5 * (x0 + x1) - a / (2.0 * curvature))
}

/// Euclidean distance of a design's given quantities from the targets [m].
fn distance(t: &Target, s: &Solution) -> f64 {
    let mut d2 = 0.0;
    for (target, value) in [
        (t.drift_m, s.drift_m),
        (t.altitude_m, s.altitude_m),
        (t.diameter_m, s.diameter_m),
        (t.tether_length_m, s.tether_length_m),
    ] {
        if let Some(v) = target {
            d2 += (value - v).powi(2);
        }
    }
    d2.sqrt()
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

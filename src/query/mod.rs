//! Inverse design on the database: given any two of diameter D, released length L, drift X and
//! altitude H, find the other two (paper §5.2), refined on the forward model so that answers
//! are not limited by the grid spacing.
//!
//! A [`Query`] (the two givens as a [`Target`], [`Limits`], a [`Metric`]) is checked and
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
//! Limits (maximum stress, minimum safety factor, maximum diameter, maximum length) make a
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
mod question;

use crate::ascent::{self, Reach};
use crate::config::Config;
use crate::design::Design;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::store::DesignTable;
use crate::tether::Method;
use crate::tether::TetherSolution;

pub use intersect::Polyline;
pub use question::{
    Answer, Given, Limits, Metric, Query, Question, Solution, Status, Target, EXACT_TOLERANCE_M,
};

use question::invalid;

use grid::Grid;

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
    /// [`Error::Database`] if `table` lacks a column the engine reads ([`crate::design::Column::QUERY`]),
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
            wind_profile: self.config.wind.record(),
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

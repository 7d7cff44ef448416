//! Designs along one line of the design plane, each solved at most once: the evaluation type
//! every refinement uses. A line maps its parameter t (a diameter, an altitude, …) to the
//! design there, or to none where no equilibrium exists; root finders and minimisers see a
//! number, with an explicit stand-in where there is no design.

use crate::error::Result;
use crate::numerics::recent::Recent;

/// Stand-in cost of a point without a design in a minimisation: worse than any design.
pub(super) const NO_DESIGN_COST: f64 = 1e30;

/// Stand-in residual of a point without a design in a root search that approaches a
/// feasibility edge from inside: far on the side of the edge, and finite, so Brent keeps it.
pub(super) const NO_DESIGN_RESIDUAL: f64 = 1e12;

/// A refinement's root is close enough once the design misses its drift, altitude or length
/// target by this [m]: five orders below [`super::EXACT_TOLERANCE_M`], and the bracket need
/// not shrink further.
pub(super) const DRIFT_RESIDUAL_M: f64 = 1e-7;

/// An equilibrium at a released length is found once its length is within this of the
/// target [m] (it defines the drift the outer root in D sees, to ~1e-9 m).
pub(super) const LENGTH_RESIDUAL_M: f64 = 1e-9;

/// The edge L_max(D) = L is found once L_max is within this of L [m]: the order of L_max's
/// own noise where the tether meets the ground tangentially.
pub(super) const EDGE_RESIDUAL_M: f64 = 1e-3;

/// A line of designs `t ↦ solve(t)`, the latest evaluations kept (see [`Recent`]).
pub(super) struct Line<T, F> {
    recent: Recent<Option<T>>,
    solve: F,
}

impl<T: Clone, F: Fn(f64) -> Result<Option<T>>> Line<T, F> {
    /// The line of `solve`.
    pub fn new(solve: F) -> Self {
        Self {
            recent: Recent::default(),
            solve,
        }
    }

    /// The design at `t`, or None where there is none.
    ///
    /// # Errors
    /// Whatever `solve` returns.
    pub fn at(&self, t: f64) -> Result<Option<T>> {
        self.recent.get(t, &self.solve)
    }

    /// `f` of the design at `t`, or `otherwise` where there is none.
    ///
    /// # Errors
    /// Whatever `solve` returns.
    pub fn value(&self, t: f64, otherwise: f64, f: impl FnOnce(&T) -> f64) -> Result<f64> {
        Ok(self.at(t)?.as_ref().map_or(otherwise, f))
    }

    /// Designs solved so far (repeats not counted).
    pub fn evaluations(&self) -> u64 {
        self.recent.evaluations()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn each_point_is_solved_once_and_gaps_take_the_stand_in() {
        let calls = Cell::new(0);
        let line = Line::new(|t: f64| {
            calls.set(calls.get() + 1);
            Ok((t > 0.0).then_some(t * 2.0))
        });
        assert_eq!(line.value(1.5, NO_DESIGN_COST, |v| *v).unwrap(), 3.0);
        assert_eq!(line.value(1.5, NO_DESIGN_COST, |v| *v + 1.0).unwrap(), 4.0);
        assert_eq!(line.value(-1.0, NO_DESIGN_COST, |v| *v).unwrap(), 1e30);
        assert_eq!(line.at(-1.0).unwrap(), None);
        assert_eq!((calls.get(), line.evaluations()), (2, 2));
    }
}

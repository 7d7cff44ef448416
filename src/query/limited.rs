//! A 1-D question (D or L given) whose free answer breaks the stress limit: the line is
//! sampled, and the answer is a root of the miss between feasible samples, or else the nearest
//! of the best feasible sample and the points where the stress meets the limit.

use crate::error::{Error, Result};
use crate::numerics::root;
use crate::tether::TetherSolution;

use super::evaluate::Line;
use super::{Engine, Found, Query, Solution, Status, EXACT_TOLERANCE_M};

impl<'a> Engine<'a> {
    /// The largest tether stress `q` allows [Pa]: its stress limit, or the failure strength over
    /// its smallest safety factor, whichever is lower; None without either.
    pub(super) fn stress_limit(&self, q: &Query) -> Option<f64> {
        let c = &q.constraints;
        let from_sf = c
            .min_safety_factor
            .map(|sf| self.config.tether.failure_strength_pa / sf);
        match (c.max_stress_pa, from_sf) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// A 1-D query whose free answer breaks the stress limit: along the line's parameter t,
    /// `samples` (t, value − target, stress) in increasing t mark where the line is feasible;
    /// `eval(t)` solves the design at t, `miss` is its signed miss. Exact answers are roots of
    /// the miss between feasible samples; otherwise the nearest is the best feasible sample or a
    /// point where the stress reaches the limit (Brent on stress − limit, on the feasible side).
    ///
    /// # Errors
    /// [`Error::NoFeasibleDesign`] if no design on the line meets the stress limit.
    pub(super) fn limited_line(
        &self,
        q: &Query,
        samples: &[(f64, f64, f64)],
        eval: impl Fn(f64) -> Result<Option<(f64, TetherSolution)>>,
        miss: impl Fn(&TetherSolution) -> f64,
    ) -> Result<Found> {
        let limit = self.stress_limit(q).unwrap_or(f64::INFINITY);
        let line = Line::new(eval);
        let solution = |t: f64| -> Result<Option<Solution>> {
            Ok(line
                .at(t)?
                .map(|(d, s)| self.solution(d, &s, q, line.evaluations()))
                .filter(|s| self.feasible(s, q)))
        };
        let over = |t: f64| line.value(t, f64::NAN, |(_, s)| self.stress_pa(s) - limit);
        let mut exact: Vec<Solution> = Vec::new();
        let mut near: Vec<Solution> = Vec::new();
        for w in samples.windows(2) {
            let ((ta, ga, sa), (tb, gb, sb)) = (w[0], w[1]);
            let (fa, fb) = (sa <= limit, sb <= limit);
            if fa != fb {
                if let Ok(r) = root::brent(over, ta, tb, 1e-9, 100) {
                    // step from the root towards the feasible end until the design is feasible
                    let toward = if fa { ta - r.x } else { tb - r.x };
                    let mut k = 1e-9;
                    while k < 1.0 {
                        if let Some(s) = solution(r.x + k * toward)? {
                            near.push(s);
                            break;
                        }
                        k *= 8.0;
                    }
                }
            }
            if fa && fb && ga * gb <= 0.0 {
                let g = |t: f64| line.value(t, f64::NAN, |(_, s)| miss(s));
                if let Ok(r) = root::brent(g, ta, tb, 1e-10, 100) {
                    exact.extend(solution(r.x)?.filter(|s| s.distance_m <= EXACT_TOLERANCE_M));
                }
            }
        }
        if !exact.is_empty() {
            exact.sort_by(|a, b| a.tether_length_m.total_cmp(&b.tether_length_m));
            return Ok((Status::Exact, exact));
        }
        let best_sample = samples
            .iter()
            .filter(|s| s.2 <= limit)
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
        if let Some(&(t, _, _)) = best_sample {
            near.extend(solution(t)?);
        }
        let best = near
            .into_iter()
            .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))
            .ok_or_else(|| Error::NoFeasibleDesign {
                reason: format!(
                    "no design with the given D or L keeps the tether stress under {limit} Pa; relax --max-stress-pa / --min-safety-factor"
                ),
            })?;
        Ok((Status::of_miss(best.distance_m), vec![best]))
    }
}

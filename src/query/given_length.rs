//! L and X\* or H\* given: the grid diameters that reach L bracket a Brent root in D on the
//! model (with H\*: L(D, H\*) = L, one march per step; with X\*: each step a Brent root in H of
//! L(H) = L bracketed from the grid). Below the first column that reaches L lies the edge
//! L_max(D) = L (Brent on L_max(D)): a root between it and that column, or where the nearest
//! lies when the target is beyond the small-balloon end. No sign change → the nearest: an end
//! of the line, or a Brent minimisation between grid diameters.

use crate::ascent;
use crate::error::{Error, Result};
use crate::numerics::{minimise, root, SolveError};
use crate::tether::TetherSolution;

use super::evaluate::{
    Line, DRIFT_RESIDUAL_M, EDGE_RESIDUAL_M, LENGTH_RESIDUAL_M, NO_DESIGN_COST, NO_DESIGN_RESIDUAL,
};
use super::{invalid, Engine, Found, Given, Query, Solution, Status, EXACT_TOLERANCE_M};

/// A grid diameter that reaches the given length: (index, D [m], grid value at L − target).
type Sample = (usize, f64, f64);

impl<'a> Engine<'a> {
    /// The equilibrium of balloon `d` at released length `l`, or None beyond its L_max: a Brent
    /// root in H of L(H) − l bracketed around the grid's estimate; next to L_max, where L(H)
    /// turns vertical, or when the estimate fails, [`ascent::at_length`] on the path parameter.
    fn at_length_near(&self, d: f64, l: f64) -> Result<Option<TetherSolution>> {
        if let Some((h0, lmax)) = self.grid.at_length(d, l).filter(|e| l < 0.98 * e.1) {
            let line = Line::new(|hh| self.at_altitude(d, hh));
            let r = |hh: f64| line.value(hh, f64::NAN, |s| s.released_length_m - l);
            let floor = 0.5 * d + 1e-9;
            let mut half = 0.5 + 1e-4 * h0;
            for _ in 0..3 {
                let (a, b) = ((h0 - half).max(floor), h0 + half);
                let (ra, rb) = (r(a)?, r(b)?);
                if ra <= 0.0 && rb >= 0.0 {
                    match root::brent_to(r, a, b, 1e-10, LENGTH_RESIDUAL_M, 100) {
                        Ok(root) => return line.at(root.x),
                        Err(SolveError::Function(e)) => return Err(e),
                        Err(_) => break,
                    }
                }
                if !rb.is_finite() && lmax > l {
                    break; // the bracket reaches past H_max: leave it to the path parameter
                }
                half *= 8.0;
            }
        }
        let m = self.model(d)?;
        let Some(reach) = self.reach(&m) else {
            return Ok(None);
        };
        if l > reach.top.max_length_m {
            return Ok(None);
        }
        Ok(Some(ascent::at_length(&m, &reach, l, 0.0, 0.0)?.0))
    }

    /// The diameter between grid columns `i − 1` (short of `l`) and `i` (reaching it) whose
    /// L_max is `l`, with its top solution: Brent on L_max(D) − l, started from a tight bracket
    /// around the root of the cubic through the maxima row, and stopped once L_max is within
    /// [`EDGE_RESIDUAL_M`] of `l` (L_max itself carries mm of noise); then stepped to the side
    /// that reaches `l`. Also returns the evaluations it took.
    fn length_edge(&self, i: usize, l: f64) -> Result<(Option<(f64, TetherSolution)>, u64)> {
        let t = self.grid.table;
        let (da, db) = (t.diameters[i - 1], t.diameters[i]);
        let top = Line::new(|d| Ok(self.reach(&self.model(d)?)));
        let f = |d: f64| top.value(d, -l, |r| r.top.max_length_m - l);
        let (la, lb) = (t.max_length_m(i - 1), t.max_length_m(i));
        let linear = if la.is_finite() && lb > la {
            da + (db - da) * ((l - la) / (lb - la)).clamp(0.0, 1.0)
        } else {
            0.5 * (da + db)
        };
        // the cubic's root by a few secant steps from the linear estimate (no marches)
        let cubic = |d: f64| self.grid.top_at(d).map(|(_, _, lm)| lm - l);
        let mut guess = linear;
        let (mut d0, mut r0) = (da, la - l);
        for _ in 0..6 {
            let Some(r) = cubic(guess) else { break };
            if r == r0 || !r.is_finite() {
                break;
            }
            let next = guess - r * (guess - d0) / (r - r0);
            (d0, r0) = (guess, r);
            if !(next > da && next < db) {
                break;
            }
            guess = next;
        }
        let eps = 1e-3 * (db - da);
        let (a, b) = ((guess - eps).max(da), (guess + eps).min(db));
        let (a, b) = if f(a)? <= 0.0 && f(b)? >= 0.0 {
            (a, b)
        } else {
            (da, db)
        };
        let Ok(r) = root::brent_to(f, a, b, 1e-9, EDGE_RESIDUAL_M, 100) else {
            return Ok((None, top.evaluations()));
        };
        // the side of the root that reaches l (L_max carries mm of noise: step out until it does)
        let mut d = r.x;
        let mut nudge = 1e-9;
        while f(d)? < 0.0 {
            if nudge > 1e-4 {
                return Ok((None, top.evaluations()));
            }
            d = (r.x + nudge).min(db);
            nudge *= 4.0;
        }
        let edge = top.at(d)?.map(|reach| (d, reach.top_solution));
        Ok((edge, top.evaluations()))
    }

    /// The grid diameters within the question's range that reach `l`, with the grid's miss of
    /// `given` there.
    fn length_samples(&self, q: &Query, l: f64, given: Given) -> Vec<Sample> {
        let (d_lo, d_hi) = self.d_range(q);
        let v = self.grid.values(given.column());
        let target = given.target();
        let mut samples = Vec::new();
        for (i, &d) in self.grid.table.diameters.iter().enumerate() {
            if d < d_lo || d > d_hi {
                continue;
            }
            if let Some(value) = self.grid.column_at_length(v, i, l) {
                samples.push((i, d, value - target));
            }
        }
        samples
    }

    pub(super) fn given_length(&self, q: &Query, l: f64, given: Given) -> Result<Found> {
        if let Some(m) = q.constraints.max_length_m {
            if l > m {
                return Err(invalid(
                    "tether_length_m",
                    l,
                    &format!("≤ max_length_m = {m}"),
                ));
            }
        }
        let t = self.grid.table;
        let (d_lo, _) = self.d_range(q);
        let samples = self.length_samples(q, l, given);
        if samples.is_empty() {
            let longest = (0..t.diameters.len())
                .map(|i| t.max_length_m(i))
                .fold(0.0, f64::max);
            return Err(Error::LengthBeyondMax {
                length_m: l,
                max_length_m: longest,
            });
        }
        let target = given.target();
        let eval = Line::new(|d| self.at_length_near(d, l));
        let mut found = Vec::new();
        for w in samples.windows(2) {
            let ((_, da, ga), (_, db, gb)) = (w[0], w[1]);
            if ga * gb <= 0.0 {
                found.extend(self.length_root(q, l, given, &eval, da, db)?);
            }
        }
        if !found.is_empty() {
            return Ok((Status::Exact, found));
        }
        // Below the first reaching column lies the edge where L_max(D) = l, the design at its
        // maximum altitude: a root between it and the first column, or else a candidate nearest.
        let (i0, d0, g0) = samples[0];
        let (edge, edge_evaluations) = if i0 > 0 && t.diameters[i0 - 1] >= d_lo - 1e-12 {
            self.length_edge(i0, l)?
        } else {
            (None, 0)
        };
        if let Some((de, se)) = &edge {
            if (given.of(se) - target) * g0 <= 0.0 {
                if let Some(mut sol) = self.length_root(q, l, given, &eval, *de, d0)? {
                    sol.refine_iterations += edge_evaluations;
                    return Ok((Status::Exact, vec![sol]));
                }
            }
        }
        self.length_nearest(q, l, given, &samples, &eval, edge, edge_evaluations)
    }

    /// A root in D on [a, b] of the miss at length `l`, if it is exact. With H\* given,
    /// L(D, H\*) = l is one march per evaluation (and H\* out of reach at D means that D needs
    /// more than L_max ≥ l); with X\* the drift at length l, each evaluation a root in H.
    fn length_root(
        &self,
        q: &Query,
        l: f64,
        given: Given,
        eval: &Line<TetherSolution, impl Fn(f64) -> Result<Option<TetherSolution>>>,
        a: f64,
        b: f64,
    ) -> Result<Option<Solution>> {
        let r = if let Some(hh) = given.altitude() {
            let at = Line::new(|d| self.at_altitude(d, hh));
            let f = |d: f64| at.value(d, NO_DESIGN_RESIDUAL, |s| s.released_length_m - l);
            root::brent_to(f, a, b, 1e-10, DRIFT_RESIDUAL_M, 100)
        } else {
            let g = |d: f64| {
                eval.value(d, f64::NAN, |s| given.miss(s)).map(|v| {
                    if v.is_finite() {
                        v
                    } else {
                        NO_DESIGN_RESIDUAL
                    }
                })
            };
            root::brent_to(g, a, b, 1e-10, DRIFT_RESIDUAL_M, 100)
        };
        match r {
            Ok(r) => Ok(eval
                .at(r.x)?
                .map(|s| self.solution(r.x, &s, q, eval.evaluations()))
                .filter(|s| s.distance_m <= EXACT_TOLERANCE_M)),
            Err(SolveError::Function(e)) => Err(e),
            Err(_) => Ok(None),
        }
    }

    /// Nearest on an L line without a root: the grid diameter with the smallest miss. At an
    /// end of the line (the edge, or the diameter bound) with the miss growing inwards, the end
    /// itself; elsewhere Brent minimisation between its neighbours.
    #[allow(clippy::too_many_arguments)]
    fn length_nearest(
        &self,
        q: &Query,
        l: f64,
        given: Given,
        samples: &[Sample],
        eval: &Line<TetherSolution, impl Fn(f64) -> Result<Option<TetherSolution>>>,
        edge: Option<(f64, TetherSolution)>,
        edge_evaluations: u64,
    ) -> Result<Found> {
        let (_, d_hi) = self.d_range(q);
        let k = (0..samples.len())
            .min_by(|&a, &b| samples[a].2.abs().total_cmp(&samples[b].2.abs()))
            .unwrap_or(0);
        let last = samples.len() - 1;
        let grows = |other: usize| samples[other].2.abs() >= samples[k].2.abs();
        let miss = |d: f64| eval.value(d, NO_DESIGN_COST, |s| given.miss(s).abs());
        let at =
            |d: f64| -> Result<Option<(f64, TetherSolution)>> { Ok(eval.at(d)?.map(|s| (d, s))) };
        let mut candidates: Vec<(f64, TetherSolution)> = Vec::new();
        if k == 0 && (last == 0 || grows(1)) {
            candidates.extend(edge);
            candidates.extend(at(samples[0].1)?);
        } else if k == last && grows(last - 1) {
            // the diameter bound may lie between grid columns
            let end = if d_hi - samples[k].1 < self.grid.step() {
                d_hi
            } else {
                samples[k].1
            };
            candidates.extend(at(end)?);
            candidates.extend(at(samples[k].1)?);
        } else {
            let (da, db) = (samples[k.saturating_sub(1)].1, samples[(k + 1).min(last)].1);
            if let Ok(m) = minimise::brent(miss, da, db, 1e-6, 100) {
                candidates.extend(at(m.x)?);
            }
            candidates.extend(at(samples[k].1)?);
        }
        let best = candidates
            .iter()
            .map(|(d, s)| self.solution(*d, s, q, eval.evaluations() + edge_evaluations))
            .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))
            .ok_or_else(|| Error::NoConvergence {
                what: "length query".into(),
                detail: format!("no equilibrium at L = {l} m near D = {} m", samples[k].1),
            })?;
        Ok((Status::of_miss(best.distance_m), vec![best]))
    }

    /// [`Self::given_length`] under a stress limit: the edge L_max(D) = `l` (on the model) and
    /// the grid diameters that reach `l`, with the value and the stress at `l` from the grid.
    pub(super) fn length_line_limited(&self, q: &Query, l: f64, given: Given) -> Result<Found> {
        let g = &self.grid;
        let t = g.table;
        let (d_lo, d_hi) = self.d_range(q);
        let target = given.target();
        let column = g.values(given.column());
        let columns: Vec<(usize, (f64, f64, f64))> = t
            .diameters
            .iter()
            .enumerate()
            .filter(|(_, &d)| d >= d_lo && d <= d_hi)
            .filter_map(|(i, &d)| {
                let value = g.column_at_length(column, i, l)?;
                Some((i, (d, value - target, g.column_at_length(g.stress, i, l)?)))
            })
            .collect();
        let miss = |s: &TetherSolution| given.miss(s);
        let eval = |d: f64| -> Result<Option<(f64, TetherSolution)>> {
            Ok(self.at_length_near(d, l)?.map(|s| (d, s)))
        };
        // the line starts at the edge L_max(D) = l below the first column that reaches l
        let mut samples = Vec::with_capacity(columns.len() + 1);
        if let Some(&(i0, _)) = columns.first() {
            if i0 > 0 && t.diameters[i0 - 1] >= d_lo - 1e-12 {
                if let (Some((d, s)), _) = self.length_edge(i0, l)? {
                    samples.push((d, miss(&s), self.stress_pa(&s)));
                }
            }
        }
        samples.extend(columns.into_iter().map(|(_, sample)| sample));
        self.limited_line(q, &samples, eval, miss)
    }
}

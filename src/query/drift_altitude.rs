//! X\* and H\* given: the isolines' crossings seed Brent roots in D of X(D, H\*) − X\* on the
//! model (one march at H\* gives X and L); with none, the sign changes of X − X\* along H\*
//! between grid columns; with none of those either, the nearest feasible design.

use crate::ascent;
use crate::error::{Error, Result};
use crate::numerics::root;
use crate::tether::march_continuous;
use crate::tether::{March, TetherSolution};

use super::evaluate::{Line, DRIFT_RESIDUAL_M, NO_DESIGN_RESIDUAL};
use super::{Engine, Found, Query, Solution, Status, EXACT_TOLERANCE_M};

impl<'a> Engine<'a> {
    /// The tether below balloon D at altitude H, if it reaches the ground.
    pub(super) fn at_altitude(&self, d: f64, h: f64) -> Result<Option<TetherSolution>> {
        let m = self.model(d)?;
        if ascent::check_flies(&m).is_err() {
            return Ok(None);
        }
        match march_continuous(&m, h, 0.0) {
            Ok(March::Grounded(s)) => Ok(Some(s)),
            Ok(March::Infeasible(_)) | Err(Error::AltitudeOutOfRange { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }

    pub(super) fn drift_and_altitude(&self, q: &Query, x: f64, h: f64) -> Result<Found> {
        let mut found: Vec<Solution> = Vec::new();
        let seeds: Vec<f64> = self
            .isoline_intersections(x, h)?
            .into_iter()
            .map(|p| p.0)
            .collect();
        self.refine_seeds(q, x, h, &seeds, &mut found)?;
        if found.is_empty() {
            // Fallback: the sign changes of X − X* along H = H* between grid columns.
            let seeds = self.column_seeds(x, h);
            self.refine_seeds(q, x, h, &seeds, &mut found)?;
        }
        found.retain(|s| self.feasible(s, q));
        found.sort_by(|a, b| a.tether_length_m.total_cmp(&b.tether_length_m));
        if !found.is_empty() {
            return Ok((Status::Exact, found));
        }
        Ok((Status::Nearest, vec![self.nearest(q, x, h)?]))
    }

    /// Diameters between grid columns where X − X* changes sign along H = H* (X interpolated
    /// in u at the H* crossing of each column).
    fn column_seeds(&self, x: f64, h: f64) -> Vec<f64> {
        let g = &self.grid;
        let t = g.table;
        let n_u = g.n_u();
        let (xs, hs) = (g.xs, g.hs);
        let at = |i: usize| -> Option<f64> {
            let col = |j: usize| (hs[i * n_u + j], xs[i * n_u + j]);
            let crossing = |j: usize| {
                let ((h0, x0), (h1, x1)) = (col(j), col(j + 1));
                (h0 <= h && h <= h1 && h1 > h0).then(|| x0 + (x1 - x0) * (h - h0) / (h1 - h0) - x)
            };
            if g.rising[i] {
                // the first sample above H* ends the one cell that can hold it
                let p = hs[i * n_u..(i + 1) * n_u].partition_point(|&v| v <= h);
                return (1..n_u).contains(&p).then(|| crossing(p - 1)).flatten();
            }
            (0..n_u - 1).find_map(crossing)
        };
        let values: Vec<Option<f64>> = (0..g.n_d()).map(at).collect();
        values
            .windows(2)
            .enumerate()
            .filter_map(|(i, w)| match (w[0], w[1]) {
                (Some(a), Some(b)) if a * b <= 0.0 => {
                    Some(0.5 * (t.diameters[i] + t.diameters[i + 1]))
                }
                // H* becomes reachable between these columns: a root sits at the edge if X − X*
                // on the maxima curve (u = 1 row) where H_max = H* has the other sign
                (None, Some(v)) | (Some(v), None) => {
                    let top = |k: usize| (hs[t.top_index(k)], xs[t.top_index(k)]);
                    let ((h0, x0), (h1, x1)) = (top(i), top(i + 1));
                    let edge = if h1 != h0 {
                        x0 + (x1 - x0) * ((h - h0) / (h1 - h0)).clamp(0.0, 1.0)
                    } else {
                        x0
                    } - x;
                    (edge * v <= 0.0).then_some(if w[0].is_none() {
                        t.diameters[i + 1]
                    } else {
                        t.diameters[i]
                    })
                }
                _ => None,
            })
            .collect()
    }

    /// Refine the seed diameters (ascending) into Brent roots in D of X(D, H*) − X*, adding
    /// the exact designs to `found` (once each). Where the isolines cross at a shallow angle
    /// their polylines cross several times around one real crossing, so the drift miss is
    /// first evaluated at every seed: consecutive seeds where it changes sign bracket a root
    /// directly (one Brent search for the cluster); a seed without such a neighbour gets its
    /// own bracket, widened from a quarter cell around it, unless its miss merely shrinks
    /// towards a neighbour's (the flank of a root already bracketed).
    fn refine_seeds(
        &self,
        q: &Query,
        x: f64,
        h: f64,
        seeds: &[f64],
        found: &mut Vec<Solution>,
    ) -> Result<()> {
        let line = Line::new(|d| self.at_altitude(d, h));
        let g = |d: f64| line.value(d, f64::NAN, |s| s.drift_m - x);
        let misses: Vec<f64> = if seeds.len() > 1 {
            seeds.iter().map(|&d| g(d)).collect::<Result<_>>()?
        } else {
            vec![f64::NAN; seeds.len()]
        };
        let mut explained = vec![false; seeds.len()];
        let mut brackets: Vec<(f64, f64)> = Vec::new();
        for k in 1..seeds.len() {
            let (ga, gb) = (misses[k - 1], misses[k]);
            if ga.is_finite() && gb.is_finite() && ga * gb <= 0.0 {
                brackets.push((seeds[k - 1], seeds[k]));
                explained[k - 1] = true;
                explained[k] = true;
            }
        }
        // A seed outside those brackets whose miss shrinks towards a neighbour lies on the
        // flank of that neighbour's root; one whose miss is smaller than its neighbours' (or
        // whose miss is unknown) may mark a root the seeds do not bracket.
        let flank = |k: usize| {
            let m = misses[k].abs();
            let smaller = |j: usize| misses[j].is_finite() && misses[j].abs() < m;
            m.is_finite() && ((k > 0 && smaller(k - 1)) || (k + 1 < seeds.len() && smaller(k + 1)))
        };
        for (k, &dc) in seeds.iter().enumerate() {
            let on_a_flank = !(brackets.is_empty() && found.is_empty()) && flank(k);
            if !explained[k] && !on_a_flank {
                if let Some(ab) = self.drift_bracket(dc, &g)? {
                    brackets.push(ab);
                }
            }
        }
        for (a, b) in brackets {
            let r = root::brent_to(
                |d| g(d).map(|v| if v.is_finite() { v } else { NO_DESIGN_RESIDUAL }),
                a,
                b,
                1e-10,
                DRIFT_RESIDUAL_M,
                100,
            )
            .map_err(|e| e.into_error("drift root in D"))?;
            if let Some(s) = line.at(r.x)? {
                let sol = self.solution(r.x, &s, q, line.evaluations());
                if sol.distance_m <= EXACT_TOLERANCE_M
                    && !found
                        .iter()
                        .any(|f| (f.diameter_m - sol.diameter_m).abs() < 1e-6)
                {
                    found.push(sol);
                }
            }
        }
        Ok(())
    }

    /// A bracket of a sign change of `g` (X − X\*, NaN where H\* is out of reach) around the
    /// grid estimate `dc`, inside the range where H\* is reachable. The estimate is good to a
    /// small part of a cell, but where the isolines cross at a shallow angle (short tethers) it
    /// can be many cells off, so the bracket widens geometrically (each try is two marches).
    fn drift_bracket(
        &self,
        dc: f64,
        g: &impl Fn(f64) -> Result<f64>,
    ) -> Result<Option<(f64, f64)>> {
        let (d_lo, d_hi) = (
            self.grid.table.meta.grid.d_min_m,
            self.grid.table.meta.grid.d_max_m,
        );
        let step = self.grid.step();
        // The last feasible point between an infeasible `bad` and a feasible `good` end
        // (H* just reachable), by bisection on feasibility.
        let boundary = |mut bad: f64, mut good: f64| -> Result<(f64, f64)> {
            let mut g_good = g(good)?;
            for _ in 0..24 {
                let mid = 0.5 * (bad + good);
                let gm = g(mid)?;
                if gm.is_finite() {
                    (good, g_good) = (mid, gm);
                } else {
                    bad = mid;
                }
            }
            Ok((good, g_good))
        };
        let mut w = 0.25;
        while w * step <= 4.0 * (d_hi - d_lo) {
            let (mut a, mut b) = ((dc - w * step).max(d_lo), (dc + w * step).min(d_hi));
            let (mut ga, mut gb) = (g(a)?, g(b)?);
            if !ga.is_finite() && gb.is_finite() {
                (a, ga) = boundary(a, b)?;
            } else if ga.is_finite() && !gb.is_finite() {
                (b, gb) = boundary(b, a)?;
            }
            if ga.is_finite() && gb.is_finite() && ga * gb <= 0.0 {
                return Ok(Some((a, b)));
            }
            w *= 4.0;
        }
        Ok(None)
    }
}

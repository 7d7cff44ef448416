//! The feasible design nearest to (X\*, H\*) when none meets both: the closest grid cell by
//! the metric (brute force over the whole grid), then a refinement on the model along the
//! boundary that cell lies on — the maxima curve L = L_max(D) or a diameter bound (1-D Brent
//! minimisation started on the parabola through the grid's distances) — or, with stress,
//! safety-factor or length limits, inside (Nelder–Mead over the neighbouring cells). A
//! refinement is kept only if it is feasible and closer than the cell.

use crate::error::{Error, Result};
use crate::numerics::minimise;
use crate::numerics::SolveError;

use super::evaluate::{Line, NO_DESIGN_COST};
use super::{parabola_vertex, weights, Engine, Query, Solution};

/// The best grid cell and what the refinements around it need.
struct Cell {
    /// Diameter index.
    i: usize,
    /// Length-fraction index.
    j: usize,
    /// Its diameter [m].
    d: f64,
    /// The neighbouring diameters (clamped to the question's range) [m].
    d_span: (f64, f64),
    /// The neighbouring rows' altitudes [m].
    h_span: (f64, f64),
    /// The neighbouring rows (clamped to the grid).
    j_span: (usize, usize),
}

impl<'a> Engine<'a> {
    /// The feasible design closest to (X\*, H\*): grid brute force, then model refinement.
    ///
    /// # Errors
    /// [`Error::NoFeasibleDesign`] if no grid cell meets the constraints, or a solver failure.
    pub(super) fn nearest(&self, q: &Query, x: f64, h: f64) -> Result<Solution> {
        let (wx, wh) = weights(x, h, q.metric);
        let metric = |xv: f64, hv: f64| wx * (xv - x).powi(2) + wh * (hv - h).powi(2);
        let c = &q.constraints;
        let limited =
            c.max_stress_pa.is_some() || c.min_safety_factor.is_some() || c.max_length_m.is_some();
        let cell = self.best_cell(q, (x, h, wx, wh), limited)?;
        let n_u = self.grid.n_u();
        // The grid cell itself, on the model (grid values are model values).
        let chosen = self
            .at_altitude(cell.d, self.grid.hs[cell.i * n_u + cell.j])?
            .map(|s| self.solution(cell.d, &s, q, 1));
        let score = |s: &Solution| metric(s.drift_m, s.altitude_m);
        let (d_lo, d_hi) = self.d_range(q);
        let step = self.grid.step();
        // Without stress, safety-factor or length limits the feasible set is the (D, L) box
        // under the maxima curve, and a smooth distance has its minimum on that boundary:
        // refine along the edge the best cell lies on (1-D Brent); otherwise in 2-D.
        let d_edge = if cell.d + step > d_hi + 1e-12 {
            Some(d_hi)
        } else if cell.d - step < d_lo - 1e-12 {
            Some(d_lo)
        } else {
            None
        };
        let refined = if cell.j == n_u - 1 && c.max_length_m.is_none() {
            self.along_maxima(q, &cell, &metric)?
        } else if let (Some(d), false) = (d_edge, limited) {
            self.along_diameter(q, &cell, d, &metric)?
        } else {
            self.inside(q, &cell, &score)?
        };
        let chosen = match refined.filter(|s| self.feasible(s, q)) {
            Some(r) if chosen.is_none_or(|c| score(&r) <= score(&c)) => Some(r),
            _ => chosen,
        };
        chosen.ok_or_else(|| Error::NoConvergence {
            what: "nearest design".into(),
            detail: format!("no equilibrium at the best grid cell D = {} m", cell.d),
        })
    }

    /// The grid cell closest by `metric` among those in the question's diameter range (and,
    /// when `limited`, within its stress, safety-factor and length limits): the whole grid's
    /// minimum, first cell on ties. Columns whose (X, H) box lies farther than a bound (the
    /// best cell of the column whose box is nearest) cannot hold it and are skipped.
    fn best_cell(&self, q: &Query, target: (f64, f64, f64, f64), limited: bool) -> Result<Cell> {
        let (x, h, wx, wh) = target;
        let metric = |xv: f64, hv: f64| wx * (xv - x).powi(2) + wh * (hv - h).powi(2);
        let g = &self.grid;
        let t = g.table;
        let n_u = g.n_u();
        let (d_lo, d_hi) = self.d_range(q);
        let (xs, hs, ls) = (g.xs, g.hs, &t.tether_length_m);
        let (stress, sf) = (g.stress, g.sf);
        let c = &q.constraints;
        let in_range = |d: f64| d <= d_hi + 1e-12 && d >= d_lo - 1e-12;
        // the column's best feasible cell (j, distance)
        let column_best = |i: usize| -> Option<(usize, f64)> {
            let column = i * n_u..(i + 1) * n_u;
            let (cx, ch, cok) = (&xs[column.clone()], &hs[column.clone()], &t.ok[column]);
            let mut best: Option<(usize, f64)> = None;
            for j in 0..n_u {
                let k = i * n_u + j;
                let ok = cok[j]
                    && (!limited
                        || (c.max_stress_pa.is_none_or(|m| stress[k] <= m)
                            && c.min_safety_factor.is_none_or(|m| sf[k] >= m)
                            && c.max_length_m.is_none_or(|m| ls[k] <= m)));
                let dist = metric(cx[j], ch[j]);
                if ok && best.is_none_or(|b| dist < b.1) {
                    best = Some((j, dist));
                }
            }
            best
        };
        // a lower bound of the metric over column i: the distance to its box
        let box_distance = |i: usize| {
            let [x0, x1, h0, h1] = g.bounds[i];
            if x0 > x1 {
                return f64::INFINITY;
            }
            let (dx, dh) = (x - x.clamp(x0, x1), h - h.clamp(h0, h1));
            wx * dx * dx + wh * dh * dh
        };
        let lower: Vec<f64> = (0..g.n_d())
            .map(|i| {
                if in_range(t.diameters[i]) {
                    box_distance(i)
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let bound = (0..g.n_d())
            .min_by(|&a, &b| lower[a].total_cmp(&lower[b]))
            .and_then(column_best)
            .map_or(f64::INFINITY, |(_, d)| d);
        let mut best: Option<(usize, usize, f64)> = None;
        for (i, &lower_i) in lower.iter().enumerate() {
            if !in_range(t.diameters[i]) || lower_i > bound {
                continue;
            }
            if let Some((j, dist)) = column_best(i) {
                if best.is_none_or(|b| dist < b.2) {
                    best = Some((i, j, dist));
                }
            }
        }
        let (i, j, _) = best.ok_or_else(|| Error::NoFeasibleDesign {
            reason: "no design in the database meets the constraints (relax --max-stress-pa, --min-safety-factor, --max-diameter-m or --max-length-m)".into(),
        })?;
        let d = t.diameters[i];
        let step = g.step();
        let j_span = (j.saturating_sub(1), (j + 1).min(n_u - 1));
        Ok(Cell {
            i,
            j,
            d,
            d_span: ((d - step).max(d_lo), (d + step).min(d_hi)),
            h_span: (hs[i * n_u + j_span.0], hs[i * n_u + j_span.1]),
            j_span,
        })
    }

    /// On the maxima curve: minimise along D with L = L_max(D). The curve between grid
    /// columns is the cubic through the database's maxima row ([`super::grid::Grid::top_at`];
    /// each column is a model solve), so the minimisation costs no march; the design at the
    /// minimiser is then solved on the model (its H_max root started from the row). Where the
    /// row cannot be interpolated, each evaluation is a model solve instead.
    fn along_maxima(
        &self,
        q: &Query,
        cell: &Cell,
        metric: &impl Fn(f64, f64) -> f64,
    ) -> Result<Option<Solution>> {
        let g = &self.grid;
        let t = g.table;
        let top = Line::new(|d| Ok(self.reach(&self.model(d)?)));
        let (da, db) = cell.d_span;
        let interpolated = [da, cell.d, db].iter().all(|&d| g.top_at(d).is_some());
        let f = |d: f64| -> Result<f64> {
            if interpolated {
                Ok(g.top_at(d).map_or(NO_DESIGN_COST, |(x, h, _)| metric(x, h)))
            } else {
                top.value(d, NO_DESIGN_COST, |r| {
                    metric(r.top_solution.drift_m, r.top_solution.altitude_m)
                })
            }
        };
        // Started on the parabola through the maxima row's distances. L_max and X_max carry
        // mm of noise (the tether meets the ground tangentially, see the module doc), so a
        // tolerance of 1e-4 m in D, which costs < 1e-5 m of distance, is enough.
        let bi = cell.i;
        let guess = (bi > 0 && bi + 1 < g.n_d())
            .then(|| {
                let p = |i: usize| {
                    let k = t.top_index(i);
                    (t.diameters[i], metric(g.xs[k], g.hs[k]))
                };
                parabola_vertex([p(bi - 1), p(bi), p(bi + 1)])
            })
            .flatten();
        match minimise::brent_near(f, da, db, guess, 0.3 * g.step(), 1e-4, 100) {
            Ok(mn) => Ok(top
                .at(mn.x)?
                .map(|r| self.solution(mn.x, &r.top_solution, q, top.evaluations()))),
            Err(SolveError::Function(e)) => Err(e),
            Err(_) => Ok(None),
        }
    }

    /// On a diameter bound `d`: minimise along H at that diameter.
    fn along_diameter(
        &self,
        q: &Query,
        cell: &Cell,
        d: f64,
        metric: &impl Fn(f64, f64) -> f64,
    ) -> Result<Option<Solution>> {
        let g = &self.grid;
        let n_u = g.n_u();
        let line = Line::new(|hh| self.at_altitude(d, hh));
        let f = |hh: f64| line.value(hh, NO_DESIGN_COST, |s| metric(s.drift_m, s.altitude_m));
        // started on the parabola through the column's distances; 1e-4 m in H costs
        // < 1e-8 m of distance
        let ((j0, j1), (ha, hb)) = (cell.j_span, cell.h_span);
        let guess = (j0 < cell.j && cell.j < j1)
            .then(|| {
                let p = |j: usize| {
                    let k = cell.i * n_u + j;
                    (g.hs[k], metric(g.xs[k], g.hs[k]))
                };
                parabola_vertex([p(j0), p(cell.j), p(j1)])
            })
            .flatten();
        let half = 0.3 * (hb - ha).abs().max(1e-3);
        match minimise::brent_near(f, ha, hb, guess, half, 1e-4, 100) {
            Ok(mn) => Ok(line
                .at(mn.x)?
                .map(|s| self.solution(d, &s, q, line.evaluations()))),
            Err(SolveError::Function(e)) => Err(e),
            Err(_) => Ok(None),
        }
    }

    /// Elsewhere: Nelder–Mead in (D, H) over the neighbouring cells.
    fn inside(
        &self,
        q: &Query,
        cell: &Cell,
        score: &impl Fn(&Solution) -> f64,
    ) -> Result<Option<Solution>> {
        let n_u = self.grid.n_u();
        let ((da, db), (ha, hb)) = (cell.d_span, cell.h_span);
        let iterations = std::cell::Cell::new(0u64);
        let map = |p: [f64; 2]| (da + p[0] * (db - da), ha + p[1] * (hb - ha));
        let eval = |p: [f64; 2]| -> Result<Option<Solution>> {
            iterations.set(iterations.get() + 1);
            let (d, hh) = map(p);
            Ok(self
                .at_altitude(d, hh)?
                .map(|s| self.solution(d, &s, q, 0))
                .filter(|s| self.feasible(s, q)))
        };
        let f = |p: [f64; 2]| -> Result<f64> { Ok(eval(p)?.map_or(NO_DESIGN_COST, |s| score(&s))) };
        let start = [
            if db > da {
                (cell.d - da) / (db - da)
            } else {
                0.0
            },
            if hb > ha {
                (self.grid.hs[cell.i * n_u + cell.j] - ha) / (hb - ha)
            } else {
                0.0
            },
        ];
        match minimise::nelder_mead_unit_square(f, start, 0.25, 200) {
            Ok(m) => Ok(eval(m.point)?.map(|mut s| {
                s.refine_iterations = iterations.get();
                s
            })),
            Err(SolveError::Function(e)) => Err(e),
            Err(_) => Ok(None),
        }
    }
}

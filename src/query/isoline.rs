//! Isolines of the database grid: marching squares (the `contour` crate) over the whole grid
//! or over windows of it, with contour's conventions undone — its samples sit at i + ½ (the
//! origin is shifted half a cell) and its rings close through a padded border (they are split
//! there into open polylines) — and the windows where two isolines can cross.
//!
//! The lines every figure draws and the API returns are those of [`Engine::isolines_on_model`]:
//! the grid's vertices moved onto the model. Marching squares interpolates linearly inside a
//! cell, which misses the level by metres (tens of metres on a coarse grid) and puts a vertex
//! near the L_max edge beyond the balloon's reach; each vertex keeps its diameter and its
//! altitude is solved on the model instead — an altitude level directly (one march with the
//! balloon at that altitude gives the released length), a drift level by a secant in the
//! altitude started from the column's cubic interpolation (the cell's bilinear one off the
//! columns) — so every vertex lies on its level to [`VERTEX_DRIFT_TOLERANCE_M`].

use rayon::prelude::*;

use crate::design::Column;
use crate::error::{Error, Result};

use super::{Engine, Polyline};

/// A drift vertex is on its level once the model's drift there is within this [m].
pub const VERTEX_DRIFT_TOLERANCE_M: f64 = 1e-2;

/// Secant steps a drift vertex may take before it is given up.
const VERTEX_STEPS: usize = 12;

/// The least distance between two vertices of an isoline on the model, as a fraction of the
/// grid's extent (see [`Engine::isolines_on_model`]).
const VERTEX_SPACING: f64 = 1.0 / 200.0;

/// An isoline on the model: vertices (D, L) [m], in order along the line.
pub type ModelPolyline = Vec<(f64, f64)>;

/// The two gridded columns the isolines are drawn from, in `Grid::contour` order.
const GRID_COLUMNS: [Column; 2] = [Column::DriftM, Column::AltitudeM];

/// A rectangle of grid samples, diameters `i0..=i1` by length fractions `j0..=j1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Window {
    pub i0: usize,
    pub i1: usize,
    pub j0: usize,
    pub j1: usize,
}

impl<'a> Engine<'a> {
    /// The isolines `column` = `level` of the database grid as open polylines in (D, u)
    /// (`column`: [`Column::DriftM`] or [`Column::AltitudeM`]).
    ///
    /// # Errors
    /// [`Error::NoConvergence`] if the contour extraction fails, [`Error::InvalidParameter`]
    /// for another column.
    pub fn isolines(&self, column: Column, level: f64) -> Result<Vec<Polyline>> {
        let which = GRID_COLUMNS
            .iter()
            .position(|&c| c == column)
            .ok_or_else(|| Error::InvalidParameter {
                field: format!("isoline column {column}"),
                value: level,
                expected: "drift_m or altitude_m".into(),
            })?;
        let (nx, ny) = (self.grid.n_d(), self.grid.n_u());
        if nx < 2 || ny < 2 {
            return Ok(Vec::new());
        }
        let all = Window {
            i0: 0,
            i1: nx - 1,
            j0: 0,
            j1: ny - 1,
        };
        self.isolines_in(which, level, all)
    }

    /// The isolines `column` = `level` drawn on the model, in (D, L): the grid's isolines
    /// ([`Self::isolines`]), thinned to vertices [`VERTEX_SPACING`] apart, with each vertex's
    /// altitude solved on the model at the vertex's diameter (see the module doc), so each
    /// vertex misses its level by at most [`VERTEX_DRIFT_TOLERANCE_M`] in drift, the
    /// integrator's tolerance in altitude. A vertex
    /// the model has no equilibrium for (where the line meets the L_max edge between grid
    /// rows, the level beyond the balloon's reach) is left out: the line ends at the last
    /// vertex on the model, or is split there. Vertices are solved in parallel.
    ///
    /// # Errors
    /// As [`Self::isolines`], or a march's own failure.
    pub fn isolines_on_model(&self, column: Column, level: f64) -> Result<Vec<ModelPolyline>> {
        let lines: Vec<Polyline> = self
            .isolines(column, level)?
            .iter()
            .map(|l| self.thinned(l))
            .collect();
        let mut out = Vec::new();
        for line in &lines {
            let vertices: Vec<Option<(f64, f64)>> = line
                .par_iter()
                .map(|&(d, u)| self.vertex_on_model(column, level, d, u))
                .collect::<Result<_>>()?;
            let mut current = ModelPolyline::new();
            for v in vertices {
                match v {
                    Some(p) => current.push(p),
                    None => {
                        if current.len() > 1 {
                            out.push(std::mem::take(&mut current));
                        }
                        current.clear();
                    }
                }
            }
            if current.len() > 1 {
                out.push(current);
            }
        }
        Ok(out)
    }

    /// `line` (grid vertices in (D, u)) with a vertex kept only where it lies at least
    /// [`VERTEX_SPACING`] of the grid's extent from the last one kept (D over the grid's
    /// diameter range, u over [0, 1]), and both ends: a line that crosses every one of 738
    /// columns needs no more vertices than a figure has pixels, and each vertex costs marches.
    fn thinned(&self, line: &Polyline) -> Polyline {
        let t = self.grid.table;
        let span = (t.diameters[t.diameters.len() - 1] - t.diameters[0]).max(f64::MIN_POSITIVE);
        let mut out: Polyline = Vec::with_capacity(line.len());
        for (k, &p) in line.iter().enumerate() {
            let far = out.last().is_none_or(|q: &(f64, f64)| {
                ((p.0 - q.0) / span).hypot(p.1 - q.1) >= VERTEX_SPACING
            });
            if far || k + 1 == line.len() {
                out.push(p);
            }
        }
        out
    }

    /// The point (D, L) of the isoline `column` = `level` at the diameter `d` of a grid vertex
    /// (d, u) (see [`Self::isolines_on_model`]); None where the model has none near it or the
    /// secant does not reach the tolerance in [`VERTEX_STEPS`] marches.
    fn vertex_on_model(
        &self,
        column: Column,
        level: f64,
        d: f64,
        u: f64,
    ) -> Result<Option<(f64, f64)>> {
        if column == Column::AltitudeM {
            return Ok(self
                .at_altitude(d, level)?
                .map(|s| (d, s.released_length_m)));
        }
        let guess = self
            .column_altitude_at_drift(d, u, level)
            .or_else(|| self.grid_altitude_and_slope(d, u));
        let Some((mut h, dh_dx)) = guess else {
            return Ok(None);
        };
        // secant in H on X(H) − level, the first step along the guess's slope dH/dX
        let mut previous: Option<(f64, f64)> = None;
        for _ in 0..VERTEX_STEPS {
            let Some(s) = self.at_altitude(d, h)? else {
                // above this balloon's H_max (near the L_max edge): step back below
                h = previous.map_or(h - 1.0, |p: (f64, f64)| 0.5 * (p.0 + h));
                continue;
            };
            let r = s.drift_m - level;
            if r.abs() <= VERTEX_DRIFT_TOLERANCE_M {
                return Ok(Some((d, s.released_length_m)));
            }
            let step = match previous {
                Some((hp, rp)) if rp != r => -r * (h - hp) / (r - rp),
                _ => -r * dh_dx,
            };
            if !step.is_finite() {
                break;
            }
            previous = Some((h, r));
            h += step;
        }
        Ok(None)
    }

    /// For a vertex on a grid column (d one of the grid's diameters, as most are: an isoline
    /// crosses every column), the altitude where that column's drift is `level` and dH/dX
    /// there, by inverse cubic interpolation through the four samples around u (the column is
    /// smooth in u: the guess is good to millimetres where the cell's line misses by metres);
    /// None off the columns or next to a failed cell.
    fn column_altitude_at_drift(&self, d: f64, u: f64, level: f64) -> Option<(f64, f64)> {
        let g = &self.grid;
        let (nx, ny) = (g.n_d(), g.n_u());
        let p = (d - g.table.diameters[0]) / g.step();
        let i = p.round();
        if (p - i).abs() > 1e-9 || i < 0.0 || i as usize >= nx || ny < 4 {
            return None;
        }
        let i = i as usize;
        let j = ((u * (ny - 1) as f64).floor() as usize).clamp(1, ny - 3) - 1;
        let pts: Vec<(f64, f64)> = (j..j + 4)
            .map(|k| (g.xs[i * ny + k], g.hs[i * ny + k]))
            .collect();
        if pts.iter().any(|q| !q.0.is_finite() || !q.1.is_finite())
            || pts.windows(2).any(|w| w[1].0 <= w[0].0)
        {
            return None;
        }
        // Lagrange in X through the four (X, H) samples, and its derivative
        let (h, dh) = crate::numerics::interpolate::lagrange(&pts, level);
        (h.is_finite() && dh.is_finite() && dh > 0.0).then_some((h, dh))
    }

    /// The grid's altitude at (d, u), bilinear in the cell that holds it, and the cell's
    /// dH/dX along u there; None next to a failed cell.
    fn grid_altitude_and_slope(&self, d: f64, u: f64) -> Option<(f64, f64)> {
        let g = &self.grid;
        let (nx, ny) = (g.n_d(), g.n_u());
        if nx < 2 || ny < 2 {
            return None;
        }
        let p = ((d - g.table.diameters[0]) / g.step()).clamp(0.0, (nx - 1) as f64);
        let q = (u * (ny - 1) as f64).clamp(0.0, (ny - 1) as f64);
        let (i, j) = (
            (p.floor() as usize).min(nx - 2),
            (q.floor() as usize).min(ny - 2),
        );
        let (a, b) = (p - i as f64, q - j as f64);
        let at = |v: &[f64], i: usize, j: usize| v[i * ny + j];
        let bilinear = |v: &[f64]| {
            (1.0 - a) * ((1.0 - b) * at(v, i, j) + b * at(v, i, j + 1))
                + a * ((1.0 - b) * at(v, i + 1, j) + b * at(v, i + 1, j + 1))
        };
        let along_u = |v: &[f64]| {
            (1.0 - a) * (at(v, i, j + 1) - at(v, i, j))
                + a * (at(v, i + 1, j + 1) - at(v, i + 1, j))
        };
        let (h, dh, dx) = (bilinear(g.hs), along_u(g.hs), along_u(g.xs));
        let slope = dh / dx;
        (h.is_finite() && slope.is_finite()).then_some((h, slope))
    }

    /// The isolines of grid `which` (0 = X, 1 = H) = `level` over the samples of `w` only, as
    /// open polylines in (D, u). Inside the window the marching-squares segments are those of
    /// the whole grid; the ring closures through the window's padded border are removed.
    pub(super) fn isolines_in(&self, which: usize, level: f64, w: Window) -> Result<Vec<Polyline>> {
        let t = self.grid.table;
        let nx = t.diameters.len();
        let (wx, wy) = (w.i1 - w.i0 + 1, w.j1 - w.j0 + 1);
        if wx < 2 || wy < 2 {
            return Ok(Vec::new());
        }
        // contour wants values[j·nx + i], i along x (D), j along y (u)
        let grid = &self.grid.contour[which];
        let mut values = Vec::with_capacity(wx * wy);
        for j in w.j0..=w.j1 {
            values.extend_from_slice(&grid[j * nx + w.i0..=j * nx + w.i1]);
        }
        let (dx, dy) = (self.grid.step(), 1.0 / (t.n_u() - 1) as f64);
        let (x0, y0) = (t.diameters[w.i0], w.j0 as f64 * dy);
        // d3 convention: sample i sits at i + 0.5 → shift the origin by half a cell
        let builder = contour::ContourBuilder::new(wx, wy, false)
            .x_origin(x0 - 0.5 * dx)
            .y_origin(y0 - 0.5 * dy)
            .x_step(dx)
            .y_step(dy);
        let lines = builder
            .lines(&values, &[level])
            .map_err(|e| Error::NoConvergence {
                what: format!("isoline {} = {level}", GRID_COLUMNS[which]),
                detail: e.to_string(),
            })?;
        let (xa, xb) = (x0 - 0.49 * dx, x0 + (wx as f64 - 0.51) * dx);
        let (ya, yb) = (y0 - 0.49 * dy, y0 + (wy as f64 - 0.51) * dy);
        let on_border = |x: f64, y: f64| x < xa || x > xb || y < ya || y > yb;
        let mut out = Vec::new();
        for line in &lines {
            for ring in &line.geometry().0 {
                // split the closed ring at the padded border into open polylines
                let mut current: Polyline = Vec::new();
                for c in &ring.0 {
                    if on_border(c.x, c.y) {
                        if current.len() > 1 {
                            out.push(std::mem::take(&mut current));
                        }
                        current.clear();
                    } else {
                        current.push((c.x, c.y));
                    }
                }
                if current.len() > 1 {
                    out.push(current);
                }
            }
        }
        Ok(out)
    }

    /// Windows of the grid, one sample wider than the cells they cover, that hold every cell
    /// where both X − X\* and H − H\* change sign: the only cells where the two isolines can
    /// cross. Columns closer than three cells share a window.
    pub(super) fn crossing_windows(&self, x: f64, h: f64) -> Vec<Window> {
        let g = &self.grid;
        let (nx, ny) = (g.n_d(), g.n_u());
        let (xs, hs) = (g.xs, g.hs);
        if nx < 2 || ny < 2 {
            return Vec::new();
        }
        let column = |v: &'a [f64], i: usize| &v[i * ny..(i + 1) * ny];
        // Cells j of the column pair (i, i + 1) where `v` − `level` changes sign: for columns
        // that rise with u, those between the two columns' first samples at or above the level
        // (a binary search each); for any other column pair, a scan of its cells (NaN counts as
        // below, as in contour).
        let straddling = |v: &'a [f64], level: f64, i: usize| -> Option<(usize, usize)> {
            let (a, b) = (column(v, i), column(v, i + 1));
            if g.rising[i] && g.rising[i + 1] {
                let (pa, pb) = (
                    a.partition_point(|&s| s < level),
                    b.partition_point(|&s| s < level),
                );
                let lo = pa.min(pb).max(1) - 1;
                let hi = (pa.max(pb).max(1) - 1).min(ny - 2);
                return (pa.min(pb) < ny && pa.max(pb) > 0 && lo <= hi).then_some((lo, hi));
            }
            let above = |s: f64| s >= level;
            let cells = (0..ny - 1).filter(|&j| {
                let c = [above(a[j]), above(a[j + 1]), above(b[j]), above(b[j + 1])];
                c.iter().any(|&y| y) && !c.iter().all(|&y| y)
            });
            let mut range: Option<(usize, usize)> = None;
            for j in cells {
                range = Some(range.map_or((j, j), |(lo, _)| (lo, j)));
            }
            range
        };
        let mut windows: Vec<Window> = Vec::new();
        for i in 0..nx - 1 {
            let (Some(cx), Some(ch)) = (straddling(xs, x, i), straddling(hs, h, i)) else {
                continue;
            };
            // both isolines pass this column pair; the window covers both cell ranges
            if cx.0.max(ch.0) > cx.1.min(ch.1) {
                continue; // in different cells: they cannot cross here
            }
            let cell = Window {
                i0: i.saturating_sub(1),
                i1: (i + 2).min(nx - 1),
                j0: cx.0.max(ch.0).saturating_sub(1),
                j1: (cx.1.min(ch.1) + 2).min(ny - 1),
            };
            match windows.last_mut() {
                Some(last) if cell.i0 <= last.i1 + 1 => {
                    last.i1 = cell.i1;
                    last.j0 = last.j0.min(cell.j0);
                    last.j1 = last.j1.max(cell.j1);
                }
                _ => windows.push(cell),
            }
        }
        windows
    }
}

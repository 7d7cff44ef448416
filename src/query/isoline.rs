//! Isolines of the database grid: marching squares (the `contour` crate) over the whole grid
//! or over windows of it, with contour's conventions undone — its samples sit at i + ½ (the
//! origin is shifted half a cell) and its rings close through a padded border (they are split
//! there into open polylines) — and the windows where two isolines can cross.

use crate::design::Column;
use crate::error::{Error, Result};

use super::{Engine, Polyline};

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

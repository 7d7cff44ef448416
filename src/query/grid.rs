//! The database grid as the query engine reads it: the four columns it needs, in the store's
//! layout (diameter-major, `k = i·n_u + j`) and transposed for `contour`, which columns rise
//! with u, and the interpolations that seed the refinements (H_max along the maxima row, any
//! column at a released length).

use crate::design::Column;
use crate::error::Result;
use crate::store::DesignTable;

/// The grid of a database, with the columns the engine reads.
pub(super) struct Grid<'a> {
    /// The database.
    pub table: &'a DesignTable,
    /// Drift X per cell [m].
    pub xs: &'a [f64],
    /// Altitude H per cell [m].
    pub hs: &'a [f64],
    /// Largest stress per cell [Pa].
    pub stress: &'a [f64],
    /// Safety factor per cell [-].
    pub sf: &'a [f64],
    /// X and H in the contour crate's layout (values[j·n_d + i]), made once.
    pub contour: [Vec<f64>; 2],
    /// Per diameter: X and H finite and non-decreasing in u (true of every design the model
    /// produces; a column where it fails is scanned cell by cell instead).
    pub rising: Vec<bool>,
    /// Per diameter: the box of its finite (X, H) samples, [X_min, X_max, H_min, H_max] (an
    /// empty box, min > max, for a column without any).
    pub bounds: Vec<[f64; 4]>,
}

impl<'a> Grid<'a> {
    /// The grid of `table`.
    ///
    /// # Errors
    /// [`crate::error::Error::Database`] if a column the engine reads was not loaded.
    pub fn new(table: &'a DesignTable) -> Result<Self> {
        let [xs, hs, stress, sf] = table.columns([
            Column::DriftM,
            Column::AltitudeM,
            Column::StressMaxPa,
            Column::SafetyFactor,
        ])?;
        let (nx, ny) = (table.diameters.len(), table.n_u());
        let transpose = |v: &[f64]| {
            let mut out = vec![f64::NAN; nx * ny];
            for i in 0..nx {
                for j in 0..ny {
                    out[j * nx + i] = v[i * ny + j];
                }
            }
            out
        };
        let rising = (0..nx)
            .map(|i| {
                [xs, hs].iter().all(|v| {
                    v[i * ny..(i + 1) * ny]
                        .windows(2)
                        .all(|w| w[0].is_finite() && w[1].is_finite() && w[0] <= w[1])
                })
            })
            .collect();
        let bounds = (0..nx)
            .map(|i| {
                let mut b = [
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                    f64::NEG_INFINITY,
                ];
                for k in i * ny..(i + 1) * ny {
                    if xs[k].is_finite() && hs[k].is_finite() {
                        b = [
                            b[0].min(xs[k]),
                            b[1].max(xs[k]),
                            b[2].min(hs[k]),
                            b[3].max(hs[k]),
                        ];
                    }
                }
                b
            })
            .collect();
        Ok(Self {
            table,
            xs,
            hs,
            stress,
            sf,
            contour: [transpose(xs), transpose(hs)],
            rising,
            bounds,
        })
    }

    /// One of the engine's columns ([`Column::QUERY`]); empty for any other.
    pub fn values(&self, column: Column) -> &'a [f64] {
        match column {
            Column::DriftM => self.xs,
            Column::AltitudeM => self.hs,
            Column::StressMaxPa => self.stress,
            Column::SafetyFactor => self.sf,
            _ => &[],
        }
    }

    /// Number of diameters.
    pub fn n_d(&self) -> usize {
        self.table.diameters.len()
    }

    /// Number of length fractions.
    pub fn n_u(&self) -> usize {
        self.table.n_u()
    }

    /// The diameter step [m].
    pub fn step(&self) -> f64 {
        self.table.meta.grid.d_step_m
    }

    /// H_max at diameter `d` interpolated along the database's maxima row (u = 1), quadratic
    /// through the three nearest columns; None outside the grid or next to a failed column.
    pub fn max_altitude_hint(&self, d: f64) -> Option<f64> {
        let t = self.table;
        let nx = self.n_d();
        if nx < 3 {
            return None;
        }
        let p = (d - t.diameters[0]) / self.step();
        if !(-0.5..=nx as f64 - 0.5).contains(&p) {
            return None;
        }
        let i = (p.round() as usize).clamp(1, nx - 2);
        let top = |k: usize| t.ok[t.top_index(k)].then(|| self.hs[t.top_index(k)]);
        let (a, b, c) = (top(i - 1)?, top(i)?, top(i + 1)?);
        let s = p - i as f64;
        Some(b + 0.5 * s * (c - a) + 0.5 * s * s * (c - 2.0 * b + a))
    }

    /// (X_max, H_max, L_max) at diameter `d` from the database's maxima row (u = 1): Lagrange cubic
    /// through the four nearest columns (the row is smooth in D, so the interpolant is good to
    /// far below the millimetre noise of X_max itself); None outside the grid or next to a
    /// failed column.
    pub fn top_at(&self, d: f64) -> Option<(f64, f64, f64)> {
        let t = self.table;
        let nx = self.n_d();
        if nx < 4 {
            return None;
        }
        let p = (d - t.diameters[0]) / self.step();
        if !(0.0..=(nx - 1) as f64).contains(&p) {
            return None;
        }
        let i0 = (p.floor() as usize).saturating_sub(1).min(nx - 4);
        let (mut x, mut h, mut l) = (0.0, 0.0, 0.0);
        for a in 0..4 {
            let k = t.top_index(i0 + a);
            if !t.ok[k] {
                return None;
            }
            let mut w = 1.0;
            for b in 0..4 {
                if a != b {
                    w *= (p - (i0 + b) as f64) / (a as f64 - b as f64);
                }
            }
            x += w * self.xs[k];
            h += w * self.hs[k];
            l += w * t.tether_length_m[k];
        }
        Some((x, h, l))
    }

    /// `values` (a table column) of grid diameter `k` at released length `l`, linear in u; None
    /// if that diameter failed or does not reach `l`.
    pub fn column_at_length(&self, values: &[f64], k: usize, l: f64) -> Option<f64> {
        let n_u = self.n_u();
        let lmax = self.table.max_length_m(k);
        if lmax.is_nan() || lmax < l || n_u < 2 || values.len() < (k + 1) * n_u {
            return None;
        }
        let u = l / lmax * (n_u - 1) as f64;
        let j = (u.floor() as usize).min(n_u - 2);
        let w = u - j as f64;
        Some(values[k * n_u + j] * (1.0 - w) + values[k * n_u + j + 1] * w)
    }

    /// The grid's estimate at diameter `d` and length `l`: (H, L_max), linear in u along the
    /// two neighbouring columns and linear in D between them; None if either column fails or
    /// does not reach `l`.
    pub fn at_length(&self, d: f64, l: f64) -> Option<(f64, f64)> {
        let t = self.table;
        let nx = self.n_d();
        if nx < 2 {
            return None;
        }
        let p = (d - t.diameters[0]) / self.step();
        let i = (p.floor().max(0.0) as usize).min(nx - 2);
        let w = (p - i as f64).clamp(0.0, 1.0);
        let column = |k: usize| Some((self.column_at_length(self.hs, k, l)?, t.max_length_m(k)));
        let ((ha, la), (hb, lb)) = (column(i)?, column(i + 1)?);
        Some((ha + w * (hb - ha), la + w * (lb - la)))
    }
}

//! The seeds of a robust design: a wind-axis database's cells as the quantities the
//! requirements look at, at each of its winds.

use std::path::Path;

use crate::config::Config;
use crate::design::Column;
use crate::error::{Error, Result};
use crate::store::{self, AxisTable};

use super::{Quantities, Requirement, Requirements, UNSOLVED_MARGIN};

/// A wind-axis database's common grid, as requirement quantities.
#[derive(Debug, Clone)]
pub struct Seeds {
    /// The diameters [m].
    pub diameters: Vec<f64>,
    /// Lengths per diameter.
    pub n_u: usize,
    /// L_j(D_i), `i * n_u + j` [m].
    pub lengths: Vec<f64>,
    /// The winds [m/s].
    pub winds_m_per_s: Vec<f64>,
    /// `cells[w][i * n_u + j]` (None where the cell failed).
    pub cells: Vec<Vec<Option<Quantities>>>,
}

impl Seeds {
    /// The seeds of the wind-axis database at `path` for a design over `[a, b]` m/s with
    /// `config`: its axis must run from `a` to `b` and its parameters be `config`'s.
    ///
    /// # Errors
    /// [`Error::Database`] for a file that is not a wind-axis database, has another axis, or was
    /// built with other parameters (each named).
    pub fn load(path: &Path, config: &Config, a: f64, b: f64) -> Result<Self> {
        let t = store::load_axis(path)?;
        let axis = t.meta.wind_axis_m_per_s.clone().unwrap_or_default();
        if axis.first() != Some(&a) || axis.last() != Some(&b) {
            return Err(Error::database(format!(
                "{}: its wind axis runs {:?} m/s, not over the range {a}:{b}",
                path.display(),
                axis
            )));
        }
        let base = t.meta.parameters.at_wind_speed(a)?;
        let here = config.at_wind_speed(a)?;
        let at_a = store::DbMetadata {
            parameters: base,
            ..t.meta.clone()
        };
        store::check_matches(&at_a, &here, path)?;
        Ok(Self::from_axis(&t))
    }

    /// The seeds of a wind-axis table.
    pub fn from_axis(t: &AxisTable) -> Self {
        let at = |c: Column| AxisTable::column_index(c).unwrap_or(0);
        // where the balloon is: the database's own columns in a wind that turns, else along
        // the one direction of the wind
        let [de, dn] = crate::atmosphere::downwind(t.meta.parameters.wind.heading().from_deg);
        let place = |v: &[f64]| {
            let column = |c: Column| AxisTable::column_index(c).and_then(|k| v.get(k).copied());
            match (column(Column::EastM), column(Column::NorthM)) {
                (Some(e), Some(n)) => (e, n),
                _ => {
                    let x = v[at(Column::DriftM)];
                    (x * de, x * dn)
                }
            }
        };
        let cells = t
            .values
            .iter()
            .map(|per_wind| {
                per_wind
                    .iter()
                    .zip(&t.tether_length_m)
                    .map(|(v, &l)| {
                        v.as_ref().map(|v| Quantities {
                            altitude_m: v[at(Column::AltitudeM)],
                            drift_m: v[at(Column::DriftM)],
                            east_m: place(v).0,
                            north_m: place(v).1,
                            stress_max_pa: v[at(Column::StressMaxPa)],
                            safety_factor: v[at(Column::SafetyFactor)],
                            max_length_m: v[at(Column::MaxLengthM)],
                            tether_length_m: l,
                        })
                    })
                    .collect()
            })
            .collect();
        Self {
            diameters: t.diameters.clone(),
            n_u: t.fractions.len(),
            lengths: t.tether_length_m.clone(),
            winds_m_per_s: t.meta.wind_axis_m_per_s.clone().unwrap_or_default(),
            cells,
        }
    }

    /// Cell `k`'s margin of requirement `r` (limit `limit`) at its worst seed wind, and that
    /// wind's index.
    pub fn worst_margin(&self, k: usize, r: Requirement, limit: f64) -> (f64, usize) {
        self.cells
            .iter()
            .enumerate()
            .map(|(w, cells)| {
                let m = cells[k].map_or(UNSOLVED_MARGIN, |q| Requirements::margin(r, limit, &q));
                (m, w)
            })
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
    }

    /// Each cell's robust margin over the seed winds.
    pub fn margins(&self, req: &Requirements, active: &[(Requirement, f64)]) -> Vec<f64> {
        (0..self.lengths.len())
            .map(|k| {
                self.cells
                    .iter()
                    .map(|w| w[k].map_or(UNSOLVED_MARGIN, |q| req.min_margin(active, &q)))
                    .fold(f64::INFINITY, f64::min)
            })
            .collect()
    }
}

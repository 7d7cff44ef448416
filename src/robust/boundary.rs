//! Each requirement's boundary over the design plane, as `plot design` draws it: where the
//! requirement's margin at its worst seed wind changes sign along a diameter column of the
//! seed grid, the crossing found on the model (a Brent root in L at that diameter, the margin
//! taken over the worst winds of the two cells around it), not interpolated between cells.

use rayon::prelude::*;

use super::{BalloonInWinds, Requirement, Requirements, Seeds, UNSOLVED_MARGIN};
use crate::config::Config;
use crate::numerics::root;

/// A boundary point's released length is found to this [m].
const BOUNDARY_LENGTH_TOLERANCE_M: f64 = 1e-2;

/// A boundary point is also found once the requirement's margin there is within this of zero
/// (relative to its limit: 2 mm of a 2000 m altitude).
const BOUNDARY_MARGIN: f64 = 1e-6;

/// One requirement's boundary: the points (D, L) [m] where its margin at its worst wind is
/// zero, one per sign change along each column, ascending in D.
#[derive(Debug, Clone, PartialEq)]
pub struct Boundary {
    /// The requirement.
    pub requirement: Requirement,
    /// Its limit (NaN for `free`).
    pub limit: f64,
    /// The points (D, L) [m].
    pub points: Vec<(f64, f64)>,
}

/// The boundary of every active requirement of `req` on the seed grid `seeds` (see the module
/// doc). A crossing whose root the model cannot bracket (a cell the model no longer solves)
/// is left out. The crossings are solved in parallel.
pub fn boundaries(config: &Config, req: &Requirements, seeds: &Seeds) -> Vec<Boundary> {
    let n_u = seeds.n_u;
    req.active()
        .into_iter()
        .map(|(r, limit)| {
            // the grid's sign changes: (column, the cells below and above)
            let crossings: Vec<(usize, usize)> = (0..seeds.diameters.len())
                .flat_map(|i| (1..n_u).map(move |j| (i, j)))
                .filter(|&(i, j)| {
                    let (a, b) = (
                        seeds.worst_margin(i * n_u + j - 1, r, limit).0,
                        seeds.worst_margin(i * n_u + j, r, limit).0,
                    );
                    a.is_finite() && b.is_finite() && (a < 0.0) != (b < 0.0)
                })
                .collect();
            let points = crossings
                .par_iter()
                .filter_map(crate::cancel::carry(|&(i, j): &(usize, usize)| {
                    crossing_on_model(config, seeds, r, limit, i, j)
                }))
                .collect();
            Boundary {
                requirement: r,
                limit,
                points,
            }
        })
        .collect()
}

/// The root in L of requirement `r`'s margin at diameter `i` between cells `j − 1` and `j`, the
/// margin the smaller at the worst seed winds of the two cells.
fn crossing_on_model(
    config: &Config,
    seeds: &Seeds,
    r: Requirement,
    limit: f64,
    i: usize,
    j: usize,
) -> Option<(f64, f64)> {
    let n_u = seeds.n_u;
    let (k0, k1) = (i * n_u + j - 1, i * n_u + j);
    let ((m0, w0), (m1, w1)) = (
        seeds.worst_margin(k0, r, limit),
        seeds.worst_margin(k1, r, limit),
    );
    let mut winds = vec![seeds.winds_m_per_s[w0]];
    if w1 != w0 {
        winds.push(seeds.winds_m_per_s[w1]);
    }
    let d = seeds.diameters[i];
    let balloon = BalloonInWinds::new(config, d, &winds);
    let margin = |l: f64| {
        balloon
            .at(l)
            .iter()
            .map(|q| q.map_or(UNSOLVED_MARGIN, |q| Requirements::margin(r, limit, &q)))
            .fold(f64::INFINITY, f64::min)
    };
    // the ends are the seed cells, the model's own values at their worst winds (among the
    // two here): Brent–Dekker starts from them, to the length tolerance or a margin of 1e-7
    let (l0, l1) = (seeds.lengths[k0], seeds.lengths[k1]);
    let (l, _, _) = root::zero_to(
        margin,
        l0,
        l1,
        m0,
        m1,
        BOUNDARY_LENGTH_TOLERANCE_M,
        BOUNDARY_MARGIN,
        60,
    )?;
    Some((d, l))
}

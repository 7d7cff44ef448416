//! The ascent path: HATASIM's stepped ascent for the segment method, and the continuous
//! method's adaptive path in the parameter u (H = D/2 + (H_max − D/2)(1 − (1 − u)²)), bisected
//! until every interval's midpoint is within `path_tolerance_m` of the linear interpolation.

use crate::continuum::march_continuous;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::tether::{march_segments, Infeasible, March, Method, TetherSolution};

use super::top::top_by_root;
use super::{ceiling_m, limit_of, path_point, too_heavy, AscentLimit, MaxAltitude, PathPoint};

/// Path rows, the maximum, marches and evaluations.
pub(super) type PathResult = (Vec<PathPoint>, MaxAltitude, usize, usize);

/// HATASIM's stepped ascent (Algorithm 1 with its step control).
pub(super) fn stepped_ascent(model: &Model) -> Result<PathResult> {
    let n = &model.config.numerics;
    let ceiling = ceiling_m(model);
    let mut h = 0.5 * model.diameter_m();
    let mut step = n.initial_step_m;
    let mut path = Vec::new();
    let mut last: Option<TetherSolution> = None;
    let mut limit = AscentLimit::TetherOnGround;
    let (mut marches, mut evaluations) = (0, 0);
    while step >= n.min_step_m {
        let trial = h + step;
        let outcome = if trial > ceiling {
            limit = AscentLimit::Tropopause;
            None
        } else {
            marches += 1;
            match march_segments(model, trial, false)? {
                March::Grounded(s) => Some(s),
                March::Infeasible(i) => {
                    limit = limit_of(&i);
                    None
                }
            }
        };
        match outcome {
            Some(s) => {
                evaluations += s.evaluations;
                path.push(path_point(model, &s));
                h = trial;
                last = Some(s);
            }
            None => step *= n.step_factor,
        }
    }
    let Some(top) = last else {
        return Err(too_heavy(model));
    };
    let max = MaxAltitude {
        max_altitude_m: top.altitude_m,
        max_length_m: top.released_length_m,
        drift_at_max_length_m: top.drift_m,
        limit,
        marches,
    };
    Ok((path, max, marches, evaluations))
}

/// The balloon altitude at path parameter u ∈ [0, 1] between `lo` and `top` [m].
pub(super) fn path_altitude(lo: f64, top: f64, u: f64) -> f64 {
    lo + (top - lo) * (1.0 - (1.0 - u) * (1.0 - u))
}

pub(super) fn continuous_ascent(model: &Model) -> Result<PathResult> {
    let (top, top_solution) = top_by_root(model, Method::Continuous, None)?;
    let lo = 0.5 * model.diameter_m();
    let tol = model.config.numerics.path_tolerance_m;
    let mut marches = top.marches;
    let mut evaluations = 0;
    let top_point = path_point(model, &top_solution);
    let mut eval = |u: f64| -> Result<PathPoint> {
        if u >= 1.0 {
            return Ok(top_point);
        }
        let h = path_altitude(lo, top.max_altitude_m, u);
        marches += 1;
        match march_continuous(model, h, 0.0)? {
            March::Grounded(s) => {
                evaluations += s.evaluations;
                Ok(path_point(model, &s))
            }
            March::Infeasible(i) => Err(infeasible_on_path(h, &i)),
        }
    };
    const START: usize = 16;
    let mut samples: Vec<(f64, PathPoint)> = Vec::new();
    for i in 0..=START {
        let u = i as f64 / START as f64;
        samples.push((u, eval(u)?));
    }
    // Bisect until every interval's midpoint is within tolerance of linear interpolation.
    let mut i = 0;
    while i + 1 < samples.len() {
        let (ua, a) = samples[i];
        let (ub, b) = samples[i + 1];
        if ub - ua < 1e-7 {
            i += 1;
            continue;
        }
        let um = 0.5 * (ua + ub);
        let m = eval(um)?;
        let off = |f: fn(&PathPoint) -> f64| (f(&m) - 0.5 * (f(&a) + f(&b))).abs();
        let worst = off(|p| p.tether_length_m)
            .max(off(|p| p.altitude_m))
            .max(off(|p| p.drift_m));
        samples.insert(i + 1, (um, m));
        if worst <= tol {
            // Accept both halves; the inserted midpoint stays as a sample.
            i += 2;
        }
    }
    let path = samples.into_iter().map(|(_, p)| p).collect();
    Ok((path, top, marches, evaluations))
}

fn infeasible_on_path(h: f64, i: &Infeasible) -> Error {
    Error::NoConvergence {
        what: "continuous ascent path".into(),
        detail: format!("no equilibrium at H = {h} m below the maximum altitude: {i:?}"),
    }
}

//! The ascent path: HATASIM's stepped ascent for the segment method, and the continuous
//! method's adaptive path in the parameter u (H = D/2 + (H_max − D/2)(1 − (1 − u)²)), bisected
//! until every interval's midpoint is within `path_tolerance_m` of the linear interpolation.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::tether::march_continuous;
use crate::tether::{march_segments, Infeasible, March, Method, TetherSolution};

use super::top::top_by_root;
use super::{ceiling, limit_of, path_point, too_heavy, AscentLimit, MaxAltitude, PathPoint};

/// Path rows, the maximum, marches and evaluations.
pub(super) type PathResult = (Vec<PathPoint>, MaxAltitude, usize, usize);

/// HATASIM's stepped ascent (Algorithm 1 with its step control).
pub(super) fn stepped_ascent(model: &Model) -> Result<PathResult> {
    let n = &model.config.numerics;
    let (ceiling, ceiling_limit) = ceiling(model)?;
    let mut h = 0.5 * model.diameter_m();
    let mut step = n.initial_step_m;
    let mut path = Vec::new();
    let mut last: Option<TetherSolution> = None;
    let mut limit = AscentLimit::TetherOnGround;
    let (mut marches, mut evaluations) = (0, 0);
    while step >= n.min_step_m {
        crate::cancel::check()?;
        let trial = h + step;
        let outcome = if trial > ceiling {
            limit = ceiling_limit;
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
    let (top, top_solution, _) = top_by_root(model, Method::Continuous, None)?;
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
            // Below H_max a tether whose vertical force vanishes just above the ground is the
            // integrator's error, not the physics (a light, stiff tether lands within
            // micrometres of tangency over the ascent's last millimetres, 72 km of it at
            // 1 kg/m³, 1e12 Pa; a near-calm wind that reverses lands 10 mm off): marched again
            // tighter, and within 1 mm of the ground taken as landed there
            March::Infeasible(i @ Infeasible::TetherOnGround { .. }) => {
                marches += 1;
                match super::march_below_top(model, Method::Continuous, h, false, 0.0)? {
                    March::Grounded(s) => {
                        evaluations += s.evaluations;
                        Ok(path_point(model, &s))
                    }
                    March::Infeasible(_) => Err(infeasible_on_path(h, &i)),
                }
            }
            March::Infeasible(i) => Err(infeasible_on_path(h, &i)),
        }
    };
    const START: usize = 16;
    // the predicted offsets are kept within 80 % of the tolerance: the ratio is measured one
    // level up, and a 9 m balloon at 8 m/s came out 0.4 % over with no margin
    const PREDICTION_MARGIN: f64 = 0.8;
    // samples (u, row, offset of the chord that the interval to the next sample halves; ∞ for
    // the starting intervals)
    let mut samples: Vec<(f64, PathPoint, f64)> = Vec::new();
    for i in 0..=START {
        let u = i as f64 / START as f64;
        samples.push((u, eval(u)?, f64::INFINITY));
    }
    // Bisect until the rows are within tolerance of the path between them. The midpoint's
    // offset e from its interval's chord, against the offset the parent interval had, shows
    // how fast the offsets shrink as the spacing halves: by 4 where the path is smooth, by 2
    // at a kink (a drag-curve jump along a short tether). Both halves are accepted, their
    // midpoint inserted, once their own offsets, predicted as e times that ratio, are within
    // tolerance (with a margin); the ratio is taken as 1 for a starting interval and never
    // below 1/4.
    let mut i = 0;
    while i + 1 < samples.len() {
        crate::cancel::check()?;
        let (ua, a, parent) = samples[i];
        let (ub, b, _) = samples[i + 1];
        if ub - ua < 1e-7 {
            i += 1;
            continue;
        }
        let um = 0.5 * (ua + ub);
        let m = eval(um)?;
        let off = |f: fn(&PathPoint) -> f64| (f(&m) - 0.5 * (f(&a) + f(&b))).abs();
        let e = off(|p| p.tether_length_m)
            .max(off(|p| p.altitude_m))
            .max(off(|p| p.drift_m));
        let ratio = if parent.is_finite() && parent > 0.0 {
            (e / parent).clamp(0.25, 1.0)
        } else {
            1.0
        };
        samples[i].2 = e;
        samples.insert(i + 1, (um, m, e));
        if e * ratio <= PREDICTION_MARGIN * tol {
            i += 2;
        }
    }
    let path = samples.into_iter().map(|(_, p, _)| p).collect();
    Ok((path, top, marches, evaluations))
}

fn infeasible_on_path(h: f64, i: &Infeasible) -> Error {
    Error::NoConvergence {
        what: "continuous ascent path".into(),
        detail: format!("no equilibrium at H = {h:.3} m below the maximum altitude: {i}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;

    /// The largest offset of the ascent's rows from the model between them: each pair of
    /// consecutive rows against a march at their midpoint in u (the path parameter).
    fn largest_gap(c: &Config) -> (f64, usize) {
        let model = Model::new(c).unwrap();
        let (path, top, _, _) = continuous_ascent(&model).unwrap();
        let lo = 0.5 * model.diameter_m();
        let u_of = |h: f64| 1.0 - (1.0 - (h - lo) / (top.max_altitude_m - lo)).max(0.0).sqrt();
        let mut worst: f64 = 0.0;
        for w in path.windows(2) {
            let um = 0.5 * (u_of(w[0].altitude_m) + u_of(w[1].altitude_m));
            let h = path_altitude(lo, top.max_altitude_m, um);
            let Ok(March::Grounded(s)) = march_continuous(&model, h, 0.0) else {
                continue;
            };
            let p = path_point(&model, &s);
            let off = |f: fn(&PathPoint) -> f64| (f(&p) - 0.5 * (f(&w[0]) + f(&w[1]))).abs();
            worst = worst
                .max(off(|p| p.tether_length_m))
                .max(off(|p| p.altitude_m))
                .max(off(|p| p.drift_m));
        }
        (worst, path.len())
    }

    #[test]
    fn rows_are_within_the_path_tolerance_of_the_model_between_them() {
        // Balloons whose ascent crosses no jump of the drag curves (a 3 m balloon at 1 m/s
        // rises through the sphere's drag crisis, Re = 2·10⁵, where the drift itself jumps and
        // no spacing of rows can follow it).
        for (d, v) in [(5.0, 3.0), (3.5, 2.0), (9.0, 8.0), (7.0, 5.0)] {
            let mut c = Config::default().with_diameter_m(d);
            c.wind.reference_speed_m_per_s = v;
            let tol = c.numerics.path_tolerance_m;
            let (gap, rows) = largest_gap(&c);
            assert!(
                gap <= tol,
                "D {d} m, {v} m/s: {gap} m between rows > {tol} m ({rows} rows)"
            );
        }
    }
}

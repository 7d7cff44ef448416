//! The maximum altitude as a root: φ(H) = F_z,ground² while the tether reaches the ground and
//! −((w h)² + 2 w h T_h) beyond (h the height where F_z vanished), linear in H across the root,
//! found by Brent from a bracket that a hint of H_max narrows.

use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::recent::Recent;
use crate::numerics::{root, SolveError};
use crate::tether::{Infeasible, March, Method, TetherSolution};

use super::{
    ceiling, march, path_altitude, too_heavy, AscentLimit, MaxAltitude, PathSamples, FOLD_SAMPLES,
};

/// Signed squared anchor force φ(H) (see the module doc) with the march it came from.
fn anchor_force_signed(model: &Model, method: Method, altitude_m: f64) -> Result<(f64, March)> {
    let m = march(model, method, altitude_m, false, 0.0)?;
    let phi = match &m {
        March::Grounded(s) => s.vertical_force_ground_n * s.vertical_force_ground_n,
        March::Infeasible(Infeasible::TetherOnGround {
            height_m,
            horizontal_force_n,
            ..
        }) => {
            // The catenary hanging from the point where F_z vanished would need the length ΔL
            // to climb height_m: (wΔL)² = (w h)² + 2 w h T_h; −(wΔL)² continues F_z² smoothly.
            let wh = model.tether_weight_n_per_m * height_m;
            -(wh * wh + 2.0 * wh * horizontal_force_n)
        }
        March::Infeasible(Infeasible::Overweight { margin_n }) => -margin_n * margin_n,
        March::Infeasible(Infeasible::NoNetLift { net_lift_n }) => -net_lift_n * net_lift_n,
    };
    Ok((phi, m))
}

/// H_max as the root of φ with the grounded solution there, for either method; started from a
/// bracket around `hint_m` (an estimate of H_max, e.g. interpolated between database columns)
/// when given: a good hint halves the marches; a poor one only costs the few marches that find
/// it wanting. For a measured profile also the released length along the path
/// ([`PathSamples`]), from the marches that checked for a lower root.
pub(super) fn top_by_root(
    model: &Model,
    method: Method,
    hint_m: Option<f64>,
) -> Result<(MaxAltitude, TetherSolution, Option<PathSamples>)> {
    let lo = 0.5 * model.diameter_m();
    let (ceiling, ceiling_limit) = ceiling(model)?;
    // With wind the anchor force is smaller than without, so the no-wind root (inextensible)
    // bounds H_max from above once the stretch is allowed for.
    let no_wind = model.no_wind_max_altitude_m().unwrap_or(ceiling);
    let strain = model.ground_net_lift_n()? / model.axial_stiffness_n;
    let mut hi = (no_wind + (no_wind - lo) * 2.0 * strain + 1.0).min(ceiling);
    // shared by the bracket search, Brent's own end evaluations and the final check
    let seen = Recent::default();
    let at = |h: f64| seen.get(h, |h| anchor_force_signed(model, method, h));
    let phi = |h: f64| -> Result<f64> { Ok(at(h)?.0) };
    // Not a bound for a lifting body: its lift in the wind adds to the anchor's force, so it
    // can fly above the no-wind root; one still lifting its tether there is bounded by the
    // ceiling.
    if model.config.body.is_table() && hi < ceiling && phi(hi)? > 0.0 {
        hi = ceiling;
    }
    let (mut a, mut b) = (lo + 1e-9, hi);
    if let Some(g) = hint_m.filter(|g| g.is_finite() && *g > lo && *g < hi) {
        let mut half = 0.005;
        while half < 5.0 {
            let (ta, tb) = ((g - half).max(lo + 1e-9), (g + half).min(hi));
            if phi(ta)? > 0.0 && (tb >= hi || phi(tb)? <= 0.0) {
                (a, b) = (ta, tb);
                break;
            }
            half *= 20.0;
        }
    }
    let brent = |a: f64, b: f64| {
        root::brent(phi, a, b, 1e-9, 200)
            .map(|r| r.x)
            .map_err(|e| match e {
                SolveError::NotBracketed { .. } => too_heavy(model),
                other => other.into_error("maximum altitude"),
            })
    };
    let (mut root_m, mut limit) = if b >= hi && phi(hi)? > 0.0 {
        (hi, ceiling_limit) // still lifting at the top of the model (or of a body's trim)
    } else {
        (brent(a, b)?, AscentLimit::TetherOnGround)
    };
    // A lifting body's anchor force need not fall with H (its lift grows with the wind): it
    // can touch down, have no equilibrium for a while and fly again higher up. Paying out
    // tether the balloon stops at the first touchdown: look for a sign change of φ below the
    // root on a grid fine near the ground (H_k = lo + (root − lo)(k/64)²) and take the first.
    let body = model.config.body.is_table();
    if body {
        let mut below = lo + 1e-9;
        for k in 1..BODY_SCAN {
            let t = k as f64 / BODY_SCAN as f64;
            let h = lo + (root_m - lo) * t * t;
            if phi(h)? <= 0.0 {
                (a, root_m, limit) = (below, brent(below, h)?, AscentLimit::TetherOnGround);
                break;
            }
            below = h;
        }
    }
    // A measured profile's jet can fold the ascent path: the tether meets the ground at a
    // first altitude, has no equilibrium above it for a while, and has one again higher up.
    // Paying out tether from the ground the balloon stops at the first, so H_max is the
    // lowest root: look for a sign change below the one found, at the path's altitudes
    // H(u_k), u_k = k/32 (the same marches give the released lengths that the reach keeps for
    // its length lookups, [`PathSamples`]), and take the lowest. (The power law does not fold.)
    let table = model.tether_wind.table.is_some();
    let mut settled = 0;
    let (top, points) = loop {
        let top = match highest_feasible(model, method, &at, root_m) {
            Ok((top, settling)) => {
                settled += settling;
                top
            }
            // a body's φ can jump there (its trim moves to another branch): the highest
            // altitude with an equilibrium below the jump, by bisection
            Err(e) if body => highest_grounded(&at, a, root_m)?.ok_or(e)?,
            Err(e) => return Err(e),
        };
        if !table {
            break (top, None);
        }
        let mut points = vec![(0.0, 0.0)]; // u = 0: the balloon on the ground, no tether out
        let mut lower = None;
        // (H, the anchor's vertical force) at each sample, for the dips below
        let mut anchor = Vec::with_capacity(FOLD_SAMPLES);
        for k in 1..FOLD_SAMPLES {
            let u = k as f64 / FOLD_SAMPLES as f64;
            let h = path_altitude(lo, top.altitude_m, u);
            match at(h)? {
                (_, March::Grounded(s)) => {
                    points.push((u, s.continuous_length_m));
                    anchor.push((h, s.vertical_force_ground_n));
                }
                _ => {
                    lower = Some(h);
                    break;
                }
            }
        }
        // In a wind that turns, drag can lift the tether and the anchor's vertical force need
        // not fall with H: it can dip to zero between two samples and recover (a gap of
        // altitudes with no equilibrium, the first touchdown below the root found). Where the
        // sampled force has a dip, minimise φ between the dip's neighbours; a negative
        // minimum is a lower root.
        if lower.is_none() && model.tether_wind.turns() {
            for w in anchor.windows(3) {
                let ((a, fa), (_, fm), (b, fb)) = (w[0], w[1], w[2]);
                if !(fm < fa && fm < fb) {
                    continue;
                }
                let m = crate::numerics::minimise::brent(phi, a, b, 1e-4 * (b - a), 60)
                    .map_err(|e| e.into_error("a gap below the maximum altitude"))?;
                if m.value < 0.0 {
                    lower = Some(m.x);
                    break;
                }
            }
        }
        match lower {
            Some(h) => (root_m, limit) = (brent(lo + 1e-9, h)?, AscentLimit::TetherOnGround),
            None => {
                points.push((1.0, top.continuous_length_m));
                break (top, Some(points));
            }
        }
    };
    let samples = match points {
        Some(points) => {
            let length_at = |u: f64| -> Result<f64> {
                let h = path_altitude(lo, top.altitude_m, u);
                Ok(match at(h)?.1 {
                    March::Grounded(s) => s.continuous_length_m,
                    March::Infeasible(_) => top.continuous_length_m,
                })
            };
            Some(PathSamples::refine(points, &length_at)?)
        }
        None => None,
    };
    let max = MaxAltitude {
        max_altitude_m: top.altitude_m,
        max_length_m: top.released_length_m,
        drift_at_max_length_m: top.drift_m,
        limit,
        marches: seen.evaluations() as usize + settled,
    };
    Ok((max, top, samples))
}

/// Samples of a lifting body's φ below the root, looking for a lower one.
const BODY_SCAN: usize = 64;

/// The highest altitude in [`grounded_m`, `root_m`] whose march reaches the ground (bisection
/// to 1e-7 m on whether it does), `grounded_m` known to; `None` if it does not.
fn highest_grounded(
    at: &impl Fn(f64) -> Result<(f64, March)>,
    grounded_m: f64,
    root_m: f64,
) -> Result<Option<TetherSolution>> {
    let March::Grounded(mut best) = at(grounded_m)?.1 else {
        return Ok(None);
    };
    let (mut a, mut b) = (grounded_m, root_m);
    while b - a > 1e-7 {
        let m = 0.5 * (a + b);
        match at(m)?.1 {
            March::Grounded(s) => {
                (a, best) = (m, s);
            }
            March::Infeasible(_) => b = m,
        }
    }
    Ok(Some(best))
}

/// The highest feasible altitude next to a root of φ (known to ~1e-9 m, it may sit just
/// beyond ground contact), so that every altitude below H_max has an equilibrium.
///
/// Near the root the tether meets the ground tangentially, and the march's own error in the
/// height of its lowest point decides whether it landed: ~1e-6 of the tether's length at the
/// default tolerance (10 mm on 5.6 km of tether in a near-calm wind that reverses, where the
/// lowest point rises 1.9 m per metre of balloon altitude — a band of 5 mm below the root
/// whose marches end just above the ground). Where the default marches find no equilibrium
/// within 1 µm below the root, the root is settled again with marches [`TIGHTENING`] times
/// tighter ([`settle`]), whose band is a thousand times narrower.
fn highest_feasible(
    model: &Model,
    method: Method,
    at: &impl Fn(f64) -> Result<(f64, March)>,
    root_m: f64,
) -> Result<(TetherSolution, usize)> {
    let mut h = root_m;
    let mut backoff = 1e-9;
    loop {
        match at(h)?.1 {
            March::Grounded(s) => return Ok((s, 0)),
            March::Infeasible(_) if backoff > 1e-6 && method == Method::Continuous => {
                return settle(model, root_m)
            }
            March::Infeasible(i) if backoff > 1e-3 => return Err(no_equilibrium(root_m, &i)),
            March::Infeasible(_) => {
                h = root_m - backoff;
                backoff *= 4.0;
            }
        }
    }
}

/// How much tighter the marches that settle a root near tangency are than the model's own.
pub(super) const TIGHTENING: f64 = 1e-3;

/// `model` with its integrator's tolerance [`TIGHTENING`] times tighter (not below 1e-14).
pub(super) fn tightened(model: &Model) -> Model {
    let mut m = model.clone();
    let rtol = &mut m.config.numerics.ode_relative_tolerance;
    *rtol = (*rtol * TIGHTENING).max(1e-14);
    m
}

fn no_equilibrium(root_m: f64, i: &Infeasible) -> Error {
    Error::NoConvergence {
        what: "maximum altitude".into(),
        detail: format!("no equilibrium within 1 mm below the root H = {root_m:.3} m: {i}"),
    }
}

/// The root of φ near `root_m` found again with tightened marches: an altitude below it where
/// they land (1 mm, 4 mm, … up to 4 m below), the root between it and the first one above
/// where they do not, the highest landing altitude next to it; with the tightened marches made.
fn settle(model: &Model, root_m: f64) -> Result<(TetherSolution, usize)> {
    let tight = tightened(model);
    let seen = Recent::default();
    let at = |h: f64| seen.get(h, |h| anchor_force_signed(&tight, Method::Continuous, h));
    let phi = |h: f64| -> Result<f64> { Ok(at(h)?.0) };
    let (mut below, mut step) = (root_m - 1e-3, 1e-3);
    while phi(below)? <= 0.0 {
        step *= 4.0;
        if step > 4.0 {
            let i = match at(below)?.1 {
                March::Infeasible(i) => i,
                March::Grounded(_) => unreachable!("φ ≤ 0 is no landing"),
            };
            return Err(no_equilibrium(root_m, &i));
        }
        below = root_m - step;
    }
    let mut above = root_m;
    let mut up = 1e-3;
    while phi(above)? > 0.0 {
        above = root_m + up;
        up *= 4.0;
        if up > 16.0 {
            break;
        }
    }
    let root = root::brent(phi, below, above, 1e-9, 200)
        .map(|r| r.x)
        .map_err(|e| e.into_error("maximum altitude"))?;
    let mut h = root;
    let mut backoff = 1e-9;
    loop {
        match at(h)?.1 {
            March::Grounded(s) => return Ok((s, seen.evaluations() as usize)),
            March::Infeasible(i) if backoff > 1e-3 => return Err(no_equilibrium(root, &i)),
            March::Infeasible(_) => {
                h = root - backoff;
                backoff *= 4.0;
            }
        }
    }
}

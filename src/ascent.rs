//! The ascent of one balloon as tether is paid out: the path (L, H, X, tensions), the maximum
//! altitude, and the equilibrium at a prescribed released length (paper Algorithm 1, §3.3).
//!
//! What bounds the ascent: not Eq 26 (buoyancy vs weights keeps tens of newtons of margin,
//! 67.9 N for Table 1) but the tether's vertical force reaching zero at the anchor, i.e. the
//! tether meeting the ground tangentially. Near the maximum altitude H_max the released length
//! behaves like L(H) ≈ L_max − √(2 (H_max − H) T_h / w), so L_max and the drift there are
//! ill-conditioned in H: a stepped H gives them to a few metres only.
//!
//! - [`Method::Segments`]: HATASIM's stepping. Start at D/2 (not evaluated), try H + ΔH; on
//!   an infeasible height go back to the last feasible one and multiply ΔH by the step factor;
//!   stop once ΔH < `min_step_m`. H_max is the last feasible height.
//! - [`Method::Continuous`]: H_max is the root of the signed squared anchor force
//!   φ(H) = F_z,ground² while the tether reaches the ground and −((w h)² + 2 w h T_h) beyond,
//!   with h the height where F_z vanished (the catenary from there needs ΔL with
//!   (wΔL)² = (w h)² + 2 w h T_h to climb h), which is linear in H across the root, so Brent converges fast; L_max and X_max come from the
//!   march at the root. The path is sampled in u with H = D/2 + (H_max − D/2)(1 − (1 − u)²)
//!   (which makes L smooth at u = 1) and bisected until the midpoint of every interval is
//!   within `path_tolerance_m` of the linear interpolation in each of L, H and X.

use serde::Serialize;

use crate::continuum::march_continuous;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::recent::Recent;
use crate::numerics::{root, SolveError};
use crate::tether::{march_segments, Infeasible, March, Method, TetherSolution};

/// One equilibrium of the ascent path (CSV/JSON row).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPoint {
    /// Released (unstretched) tether length L [m].
    pub tether_length_m: f64,
    /// Balloon centre height H above ground [m].
    pub altitude_m: f64,
    /// Drift X [m].
    pub drift_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Largest stress along the tether, T_max / A_tet [Pa].
    pub stress_max_pa: f64,
    /// Deformed tether length [m].
    pub deformed_length_m: f64,
}

/// What stopped the ascent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AscentLimit {
    /// The tether's vertical force reached zero at the anchor (the usual limit).
    TetherOnGround,
    /// Eq 26: buoyancy no longer carries balloon and tether.
    Overweight,
    /// The balloon reached the top of the troposphere model (11 km above sea level).
    Tropopause,
}

/// The top of the ascent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MaxAltitude {
    /// H_max [m above ground].
    pub max_altitude_m: f64,
    /// L_max, the released length at H_max [m].
    pub max_length_m: f64,
    /// Drift at L_max [m].
    pub drift_at_max_length_m: f64,
    /// What stopped the ascent.
    pub limit: AscentLimit,
    /// Marches spent finding it.
    pub marches: usize,
}

/// Summary of an ascent.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AscentSummary {
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// H_max [m above ground].
    pub max_altitude_m: f64,
    /// L_max [m].
    pub max_length_m: f64,
    /// X at L_max [m].
    pub drift_at_max_length_m: f64,
    /// Largest tension over the path (at the balloon) [N].
    pub max_tension_n: f64,
    /// Altitude where it occurs [m].
    pub max_tension_altitude_m: f64,
    /// Released length where it occurs [m].
    pub max_tension_length_m: f64,
    /// Largest stress over the path [Pa].
    pub max_stress_pa: f64,
    /// Failure strength / largest stress [-].
    pub min_safety_factor: f64,
    /// Maximum altitude with no wind (vertical tether) [m above ground].
    pub no_wind_max_altitude_m: f64,
    /// What stopped the ascent.
    pub limit: AscentLimit,
    /// Solver method.
    pub method: Method,
    /// Model profile.
    pub model: &'static str,
    /// Tether marches run.
    pub marches: usize,
    /// Segment or right-hand-side evaluations.
    pub evaluations: usize,
}

/// An ascent: summary and path (sorted by released length).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ascent {
    /// Summary.
    pub summary: AscentSummary,
    /// Path rows.
    pub path: Vec<PathPoint>,
}

/// March with the chosen method (no nodes for segments; `node_spacing_m` for continuous).
pub fn march(
    model: &Model,
    method: Method,
    altitude_m: f64,
    nodes: bool,
    node_spacing_m: f64,
) -> Result<March> {
    match method {
        Method::Segments => march_segments(model, altitude_m, nodes),
        Method::Continuous => {
            march_continuous(model, altitude_m, if nodes { node_spacing_m } else { 0.0 })
        }
    }
}

fn path_point(model: &Model, s: &TetherSolution) -> PathPoint {
    PathPoint {
        tether_length_m: s.released_length_m,
        altitude_m: s.altitude_m,
        drift_m: s.drift_m,
        tension_top_n: s.tension_top_n,
        tension_ground_n: s.tension_ground_n,
        stress_max_pa: s.tension_max_n / model.tether_area_m2,
        deformed_length_m: s.deformed_length_m,
    }
}

/// Highest centre height the atmosphere model covers [m above ground].
fn ceiling_m(model: &Model) -> f64 {
    crate::units::TROPOPAUSE_ALTITUDE_M - model.config.site.ground_altitude_m
}

/// The ascent of the design with `method`.
///
/// # Errors
/// [`Error::BalloonTooSmall`], [`Error::TetherTooHeavy`], or a solver failure.
pub fn ascent(model: &Model, method: Method) -> Result<Ascent> {
    check_flies(model)?;
    let (path, top, marches, evaluations) = match method {
        Method::Segments => stepped_ascent(model)?,
        Method::Continuous => continuous_ascent(model)?,
    };
    let Some(first_max) = path
        .iter()
        .max_by(|a, b| a.tension_top_n.total_cmp(&b.tension_top_n))
    else {
        return Err(too_heavy(model));
    };
    let max_stress = path.iter().map(|p| p.stress_max_pa).fold(0.0, f64::max);
    Ok(Ascent {
        summary: AscentSummary {
            diameter_m: model.diameter_m(),
            max_altitude_m: top.max_altitude_m,
            max_length_m: top.max_length_m,
            drift_at_max_length_m: top.drift_at_max_length_m,
            max_tension_n: first_max.tension_top_n,
            max_tension_altitude_m: first_max.altitude_m,
            max_tension_length_m: first_max.tether_length_m,
            max_stress_pa: max_stress,
            min_safety_factor: model.config.tether.failure_strength_pa / max_stress,
            no_wind_max_altitude_m: model.no_wind_max_altitude_m()?,
            limit: top.limit,
            method,
            model: model.options.profile.name(),
            marches,
            evaluations,
        },
        path,
    })
}

/// The balloon lifts itself, and can carry at least one altitude step of vertical tether.
///
/// # Errors
/// [`Error::BalloonTooSmall`] or [`Error::TetherTooHeavy`].
pub fn check_flies(model: &Model) -> Result<()> {
    let net = model.check_lifts()?;
    if net <= model.tether_weight_n_per_m * model.config.numerics.initial_step_m {
        return Err(too_heavy(model));
    }
    Ok(())
}

fn too_heavy(model: &Model) -> Error {
    Error::TetherTooHeavy {
        net_lift_n: model.ground_net_lift_n().unwrap_or(f64::NAN),
        step_m: model.config.numerics.initial_step_m,
        weight_per_length_n_per_m: model.tether_weight_n_per_m,
    }
}

fn limit_of(i: &Infeasible) -> AscentLimit {
    match i {
        Infeasible::Overweight { .. } => AscentLimit::Overweight,
        _ => AscentLimit::TetherOnGround,
    }
}

type PathResult = (Vec<PathPoint>, MaxAltitude, usize, usize);

/// HATASIM's stepped ascent (Algorithm 1 with its step control).
fn stepped_ascent(model: &Model) -> Result<PathResult> {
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

/// The maximum altitude with `method` (the segment method steps as HATASIM; the continuous
/// method finds the root of φ).
///
/// # Errors
/// [`Error::BalloonTooSmall`], [`Error::TetherTooHeavy`], or a solver failure.
pub fn max_altitude(model: &Model, method: Method) -> Result<MaxAltitude> {
    check_flies(model)?;
    match method {
        Method::Segments => Ok(stepped_ascent(model)?.1),
        Method::Continuous => Ok(top_by_root(model, method, None)?.0),
    }
}

/// H_max as the root of φ with the grounded solution there, for either method; started from a
/// bracket around `hint_m` (an estimate of H_max, e.g. interpolated between database columns)
/// when given: a good hint halves the marches; a poor one only costs the few marches that find
/// it wanting.
fn top_by_root(
    model: &Model,
    method: Method,
    hint_m: Option<f64>,
) -> Result<(MaxAltitude, TetherSolution)> {
    let lo = 0.5 * model.diameter_m();
    let ceiling = ceiling_m(model);
    // With wind the anchor force is smaller than without, so the no-wind root (inextensible)
    // bounds H_max from above once the stretch is allowed for.
    let no_wind = model.no_wind_max_altitude_m().unwrap_or(ceiling);
    let strain = model.ground_net_lift_n()? / model.axial_stiffness_n;
    let hi = (no_wind + (no_wind - lo) * 2.0 * strain + 1.0).min(ceiling);
    // shared by the bracket search, Brent's own end evaluations and the final check
    let seen = Recent::default();
    let at = |h: f64| seen.get(h, |h| anchor_force_signed(model, method, h));
    let phi = |h: f64| -> Result<f64> { Ok(at(h)?.0) };
    let (mut a, mut b) = (lo + 1e-9, hi);
    if let Some(g) = hint_m.filter(|g| g.is_finite() && *g > lo && *g < hi) {
        let mut half = 0.05;
        while half < 50.0 {
            let (ta, tb) = ((g - half).max(lo + 1e-9), (g + half).min(hi));
            if phi(ta)? > 0.0 && (tb >= hi || phi(tb)? <= 0.0) {
                (a, b) = (ta, tb);
                break;
            }
            half *= 20.0;
        }
    }
    let (root_m, limit) = if b >= hi && phi(hi)? > 0.0 {
        (hi, AscentLimit::Tropopause) // still lifting at the top of the model
    } else {
        let r = root::brent(phi, a, b, 1e-9, 200).map_err(|e| match e {
            SolveError::NotBracketed { .. } => too_heavy(model),
            other => other.into_error("maximum altitude"),
        })?;
        (r.x, AscentLimit::TetherOnGround)
    };
    // The root is known to ~1e-9 m and may sit just beyond ground contact: take the highest
    // feasible altitude next to it, so that every altitude below H_max has an equilibrium.
    let mut h = root_m;
    let mut backoff = 1e-9;
    let top = loop {
        match at(h)?.1 {
            March::Grounded(s) => break s,
            March::Infeasible(i) if backoff > 1e-3 => {
                return Err(Error::NoConvergence {
                    what: "maximum altitude".into(),
                    detail: format!(
                        "no equilibrium within 1 mm below the root H = {root_m} m: {i:?}"
                    ),
                })
            }
            March::Infeasible(_) => {
                h = root_m - backoff;
                backoff *= 4.0;
            }
        }
    };
    let max = MaxAltitude {
        max_altitude_m: top.altitude_m,
        max_length_m: top.released_length_m,
        drift_at_max_length_m: top.drift_m,
        limit,
        marches: seen.evaluations() as usize,
    };
    Ok((max, top))
}

fn path_altitude(lo: f64, top: f64, u: f64) -> f64 {
    lo + (top - lo) * (1.0 - (1.0 - u) * (1.0 - u))
}

fn continuous_ascent(model: &Model) -> Result<PathResult> {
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

/// How the altitude of a profile is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Lookup {
    /// Root of L(H) = L (bracketing Brent on the monotone map).
    #[default]
    Root,
    /// HATASIM's query: the recorded ascent step whose L is nearest (first on a tie).
    NearestStep,
}

/// What a design can reach: the root-found maximum and the largest length the root on L(H)
/// hits (for segments the top solution's whole-segment length exceeds its interpolated one by
/// up to K; lengths in between are answered by H_max itself).
#[derive(Debug, Clone, PartialEq)]
pub struct Reach {
    /// Method the reach was found with.
    pub method: Method,
    /// The maximum altitude and L_max.
    pub top: MaxAltitude,
    /// The solution at H_max.
    pub top_solution: TetherSolution,
    /// Largest continuous length [m].
    pub reach_m: f64,
}

/// The reach of the design with `method` (checks that it flies): H_max as the root of φ (see
/// the module doc) for either method — well conditioned in L_max and X_max, unlike the stepped
/// ascent — started from `max_altitude_hint_m` when given (see the database's maxima row); the
/// answer is the same to the root tolerance, with fewer marches for a good hint.
///
/// # Errors
/// [`Error::BalloonTooSmall`], [`Error::TetherTooHeavy`], or a solver failure.
pub fn reach(model: &Model, method: Method, max_altitude_hint_m: Option<f64>) -> Result<Reach> {
    check_flies(model)?;
    let (top, top_solution) = top_by_root(model, method, max_altitude_hint_m)?;
    Ok(Reach {
        method,
        reach_m: top_solution.continuous_length_m,
        top,
        top_solution,
    })
}

/// The equilibrium at released length `length_m` within a known reach, solving L(H) = L by
/// Brent on the path parameter u ∈ [`u_lo`, 1] (H = D/2 + (H_max − D/2)(1 − (1 − u)²)); returns
/// the solution and its u, so a caller walking up in L can narrow the next bracket.
///
/// # Errors
/// [`Error::LengthBeyondMax`] above L_max, or a solver failure.
pub fn at_length(
    model: &Model,
    reach: &Reach,
    length_m: f64,
    u_lo: f64,
    node_spacing_m: f64,
) -> Result<(TetherSolution, f64)> {
    crate::error::non_negative("tether_length_m", length_m)?;
    let top = &reach.top;
    if length_m > top.max_length_m {
        return Err(Error::LengthBeyondMax {
            length_m,
            max_length_m: top.max_length_m,
        });
    }
    let lo = 0.5 * model.diameter_m();
    let u = if length_m == 0.0 {
        0.0
    } else if length_m >= reach.reach_m {
        1.0
    } else {
        let f = |u: f64| -> Result<f64> {
            let h = path_altitude(lo, top.max_altitude_m, u);
            Ok(match march(model, reach.method, h, false, 0.0)? {
                March::Grounded(s) => s.continuous_length_m - length_m,
                March::Infeasible(_) => top.max_length_m - length_m,
            })
        };
        root::brent(f, u_lo.clamp(0.0, 1.0), 1.0, 1e-13, 200)
            .map_err(|e| e.into_error(&format!("altitude for tether_length_m = {length_m}")))?
            .x
    };
    if u >= 1.0 && node_spacing_m <= 0.0 {
        return Ok((reach.top_solution.clone(), 1.0));
    }
    let altitude_m = if u >= 1.0 {
        top.max_altitude_m
    } else {
        path_altitude(lo, top.max_altitude_m, u)
    };
    let s = march(model, reach.method, altitude_m, true, node_spacing_m)?
        .grounded()
        .ok_or_else(|| Error::NoConvergence {
            what: format!("profile at tether_length_m = {length_m}"),
            detail: format!("no equilibrium at H = {altitude_m} m"),
        })?;
    Ok((s, u))
}

/// The equilibrium at released length `length_m`, with the tether nodes.
///
/// # Errors
/// [`Error::InvalidParameter`] for a negative or non-finite length, [`Error::LengthBeyondMax`]
/// above L_max, [`Error::BalloonTooSmall`], [`Error::TetherTooHeavy`], or a solver failure.
pub fn profile(
    model: &Model,
    method: Method,
    length_m: f64,
    lookup: Lookup,
    node_spacing_m: f64,
) -> Result<TetherSolution> {
    crate::error::non_negative("tether_length_m", length_m)?;
    check_flies(model)?;
    if lookup == Lookup::NearestStep && method == Method::Segments {
        let (path, top, _, _) = stepped_ascent(model)?;
        if length_m > top.max_length_m {
            return Err(Error::LengthBeyondMax {
                length_m,
                max_length_m: top.max_length_m,
            });
        }
        let altitude_m = path
            .iter()
            .min_by(|a, b| {
                (a.tether_length_m - length_m)
                    .abs()
                    .total_cmp(&(b.tether_length_m - length_m).abs())
            })
            .map_or(top.max_altitude_m, |p| p.altitude_m);
        return march(model, method, altitude_m, true, node_spacing_m)?
            .grounded()
            .ok_or_else(|| Error::NoConvergence {
                what: format!("profile at tether_length_m = {length_m}"),
                detail: format!("no equilibrium at H = {altitude_m} m"),
            });
    }
    let r = reach(model, method, None)?;
    Ok(at_length(model, &r, length_m, 0.0, node_spacing_m)?.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use approx::assert_relative_eq;

    #[test]
    fn continuous_maximum_is_where_the_tether_meets_the_ground_tangentially() {
        let m = Model::new(&Config::default()).unwrap();
        let top = max_altitude(&m, Method::Continuous).unwrap();
        let below = march_continuous(&m, top.max_altitude_m - 1e-3, 0.0)
            .unwrap()
            .grounded()
            .unwrap();
        assert!(below.vertical_force_ground_n < 0.05 * m.tether_weight_n_per_m * 100.0);
        assert!(march_continuous(&m, top.max_altitude_m + 1e-3, 0.0)
            .unwrap()
            .grounded()
            .is_none());
        assert_relative_eq!(top.max_altitude_m, 1052.2, epsilon = 0.5);
    }

    #[test]
    fn profile_root_reproduces_the_requested_length() {
        let m = Model::new(&Config::default()).unwrap();
        let s = profile(&m, Method::Continuous, 1000.0, Lookup::Root, 10.0).unwrap();
        assert_relative_eq!(s.released_length_m, 1000.0, epsilon = 1e-6);
    }

    #[test]
    fn a_hint_changes_the_cost_of_the_maximum_not_its_value() {
        let m = Model::new(&Config::default()).unwrap();
        let cold = reach(&m, Method::Continuous, None).unwrap();
        let h = cold.top.max_altitude_m;
        // a good hint (as the database gives), a poor one, and nonsense
        for (hint, fewer) in [(h + 0.003, true), (h - 40.0, false), (f64::NAN, false)] {
            let warm = reach(&m, Method::Continuous, Some(hint)).unwrap();
            assert_relative_eq!(warm.top.max_altitude_m, h, epsilon = 1e-8);
            assert_relative_eq!(warm.top.max_length_m, cold.top.max_length_m, epsilon = 0.01);
            if fewer {
                assert!(
                    warm.top.marches < cold.top.marches,
                    "{} vs {}",
                    warm.top.marches,
                    cold.top.marches
                );
            }
        }
    }
}

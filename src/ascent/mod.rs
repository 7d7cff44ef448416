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

mod lengths;
mod path;
mod summary;
mod top;
mod wind;

pub use lengths::at_lengths;
pub use summary::{node_rows, NodeRow, ProfileDoc, ProfileSummary};
pub use wind::{Hang, InWind};

use path::{continuous_ascent, path_altitude, stepped_ascent};
use top::top_by_root;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::root;
use crate::tether::march_continuous;
use crate::tether::{march_segments, Infeasible, March, Method, TetherSolution};

/// One equilibrium of the ascent path (CSV/JSON row).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathPoint {
    /// Released (unstretched) tether length L [m].
    pub tether_length_m: f64,
    /// Balloon centre height H above ground [m].
    pub altitude_m: f64,
    /// Drift X: the balloon's horizontal distance from the anchor [m].
    pub drift_m: f64,
    /// The balloon east of the anchor [m] (the ground track as tether is paid out).
    pub east_m: f64,
    /// The balloon north of the anchor [m].
    pub north_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Largest stress along the tether, T_max / A_tet [Pa].
    pub stress_max_pa: f64,
    /// Deformed tether length [m].
    pub deformed_length_m: f64,
    /// A lifting body's trim angle of attack [deg] (absent for the sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_alpha_deg: Option<f64>,
    /// A lifting body's aerodynamic lift [N] (absent for the sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lift_n: Option<f64>,
    /// A lifting body's aerodynamic drag [N] (absent for the sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drag_n: Option<f64>,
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
    /// A lifting body reached the height above which it has no statically stable trim
    /// ([`crate::model::Model::trim_ceiling_m`]): paying out more tether, it would dive.
    NoStableTrim,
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
    /// Maximum altitude with no wind (vertical tether) [m above ground]; `None` (absent from
    /// JSON) when that root lies above the tropopause, the top of the model's atmosphere
    /// (then the ascent's limit is [`AscentLimit::Tropopause`] or the tether's own).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub no_wind_max_altitude_m: Option<f64>,
    /// What stopped the ascent.
    pub limit: AscentLimit,
    /// Solver method.
    pub method: Method,
    /// The model: its profile, and the switches that differ from it
    /// ([`crate::config::ModelOptions::label`]).
    pub model: String,
    /// Tether marches run.
    pub marches: usize,
    /// Segment or right-hand-side evaluations.
    pub evaluations: usize,
    /// A measured wind's points (absent for the power law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<crate::config::WindRecord>,
    /// A lifting body's table (file, checksum; absent for the sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body: Option<crate::body::BodyRecord>,
    /// The released lengths [m] at which the ascent path has several equilibria: each
    /// `[from, to]` where a jet folds the path (L falls back from a local maximum `to` to a
    /// local minimum `from` as H rises), found from the path's rows. Absent when none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub multiple_equilibria_m: Vec<[f64; 2]>,
}

/// The length ranges of the folds of a path in ascending altitude: where L falls from a local
/// maximum to the next local minimum, [minimum, maximum].
fn folds(path: &[PathPoint]) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    let mut k = 1;
    while k < path.len() {
        if path[k].tether_length_m < path[k - 1].tether_length_m {
            let peak = path[k - 1].tether_length_m;
            while k + 1 < path.len() && path[k + 1].tether_length_m < path[k].tether_length_m {
                k += 1;
            }
            out.push([path[k].tether_length_m, peak]);
        }
        k += 1;
    }
    out
}

/// An ascent: summary and path (in ascending altitude; in released length too unless a jet
/// folds it, see [`AscentSummary::multiple_equilibria_m`]).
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

/// [`march`] at an altitude below a maximum altitude already found, where an equilibrium
/// exists: a continuous march that ends with the vertical force gone just above the ground is
/// the integrator's error near tangency (module [`top`]'s `highest_feasible`), so it is marched
/// again with the tightened tolerance, a tether whose force vanishes within 1 mm of the ground
/// taken as landed there. Elsewhere the march as it is.
pub(crate) fn march_below_top(
    model: &Model,
    method: Method,
    altitude_m: f64,
    nodes: bool,
    node_spacing_m: f64,
) -> Result<March> {
    let m = march(model, method, altitude_m, nodes, node_spacing_m)?;
    if method == Method::Continuous
        && matches!(m, March::Infeasible(Infeasible::TetherOnGround { .. }))
    {
        let spacing = if nodes { node_spacing_m } else { 0.0 };
        return crate::tether::march_landing(&top::tightened(model), altitude_m, spacing, 1e-3);
    }
    Ok(m)
}

fn path_point(model: &Model, s: &TetherSolution) -> PathPoint {
    PathPoint {
        tether_length_m: s.released_length_m,
        altitude_m: s.altitude_m,
        drift_m: s.drift_m,
        east_m: s.east_m,
        north_m: s.north_m,
        tension_top_n: s.tension_top_n,
        tension_ground_n: s.tension_ground_n,
        stress_max_pa: model.stress_pa(s.tension_max_n),
        deformed_length_m: s.deformed_length_m,
        trim_alpha_deg: s.trim_alpha_deg,
        lift_n: s.trim_alpha_deg.map(|_| s.balloon_lift_n),
        drag_n: s.trim_alpha_deg.map(|_| s.balloon_drag_n),
    }
}

/// Highest centre height the ascent can reach [m above ground], and what stops it there: the
/// top of the atmosphere model, or for a lifting body the height where it loses its stable
/// trim.
///
/// # Errors
/// [`Error::NoStableTrim`] for a body with no stable trim at the ground.
fn ceiling(model: &Model) -> Result<(f64, AscentLimit)> {
    let top = crate::units::TROPOPAUSE_ALTITUDE_M - model.config.site.ground_altitude_m;
    Ok(match model.trim_ceiling_m(top)? {
        Some(h) => (h, AscentLimit::NoStableTrim),
        None => (top, AscentLimit::Tropopause),
    })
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
            min_safety_factor: model.safety_factor(max_stress),
            no_wind_max_altitude_m: match model.no_wind_max_altitude_m() {
                Ok(h) => Some(h),
                Err(Error::NoConvergence { .. }) => None,
                Err(e) => return Err(e),
            },
            limit: top.limit,
            method,
            model: model.options.label(),
            marches,
            evaluations,
            wind_profile: model.config.wind.record(),
            body: model.config.body.record(),
            multiple_equilibria_m: folds(&path),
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
    /// For a measured profile, the released length along the path, for the length lookups'
    /// first crossings (a jet can fold the path).
    pub(crate) samples: Option<PathSamples>,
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
    let (top, top_solution, samples) = top_by_root(model, method, max_altitude_hint_m)?;
    Ok(Reach {
        method,
        reach_m: top_solution.continuous_length_m,
        top,
        top_solution,
        samples,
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
    let mut other_equilibria = false;
    let u = if length_m == 0.0 {
        0.0
    } else if length_m >= reach.reach_m {
        1.0
    } else {
        let f = |u: f64| -> Result<f64> {
            let h = path_altitude(lo, top.max_altitude_m, u);
            Ok(match march_below_top(model, reach.method, h, false, 0.0)? {
                March::Grounded(s) => s.continuous_length_m - length_m,
                March::Infeasible(_) => top.max_length_m - length_m,
            })
        };
        let (mut a, mut b) = (u_lo.clamp(0.0, 1.0), 1.0);
        let found = match &reach.samples {
            Some(s) if a == 0.0 => s.bracket(length_m),
            Some(_) => PathSamples::scan(&|u| f(u).map(|r| r + length_m), a)?.bracket(length_m),
            None => None,
        };
        if let Some(found) = found {
            (a, b, other_equilibria) = found;
        }
        root::brent(f, a, b, 1e-13, 200)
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
    let mut s = march_below_top(model, reach.method, altitude_m, true, node_spacing_m)?
        .grounded()
        .ok_or_else(|| Error::NoConvergence {
            what: format!("profile at tether_length_m = {length_m}"),
            detail: format!("no equilibrium at H = {altitude_m:.3} m"),
        })?;
    s.other_equilibria = other_equilibria;
    Ok((s, u))
}

/// Path samples a measured profile's length lookups start from.
const FOLD_SAMPLES: usize = 32;

/// The released length along the ascent path, sampled for a measured profile's lookups: a jet
/// can fold the path (L falling back as H rises), and the equilibrium that paying out tether
/// from the ground reaches is the *first* root of L(u) = l. `FOLD_SAMPLES` + 1 even steps of u,
/// and where L falls between two samples the peak before the fall (which can rise above a
/// length between samples: a narrow fold), found by a 1-D maximiser.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PathSamples(Vec<(f64, f64)>);

impl PathSamples {
    /// Sample `length_at` (L(u), the reach's L_max where a march has no equilibrium) on
    /// [`u_lo`, 1].
    pub(crate) fn scan(length_at: &impl Fn(f64) -> Result<f64>, u_lo: f64) -> Result<Self> {
        let points = (0..=FOLD_SAMPLES)
            .map(|k| {
                let u = u_lo + (1.0 - u_lo) * k as f64 / FOLD_SAMPLES as f64;
                Ok((u, length_at(u)?))
            })
            .collect::<Result<Vec<_>>>()?;
        Self::refine(points, length_at)
    }

    /// The samples `points` ((u, L), ascending in u) with the peak inside every fall of L
    /// between them added, found on `length_at`.
    pub(crate) fn refine(
        mut points: Vec<(f64, f64)>,
        length_at: &impl Fn(f64) -> Result<f64>,
    ) -> Result<Self> {
        let mut k = 2;
        while k < points.len() {
            let (a, b, c) = (points[k - 2], points[k - 1], points[k]);
            if c.1 < b.1 && b.1 >= a.1 {
                // L fell between b and c after rising: its peak is in (a, c)
                // (a maximiser that does not converge leaves the samples as they are: the
                // sample b is then the peak; a march's own error, e.g. a stop, is passed on)
                match crate::numerics::minimise::brent(
                    |u| length_at(u).map(|v| -v),
                    a.0,
                    c.0,
                    1e-9,
                    100,
                ) {
                    Ok(peak) => {
                        let i = points.partition_point(|p| p.0 < peak.x);
                        if points.get(i).is_none_or(|p| p.0 != peak.x) && -peak.value > b.1 {
                            points.insert(i, (peak.x, -peak.value));
                            k += 1;
                        }
                    }
                    Err(crate::numerics::SolveError::Function(e)) => return Err(e),
                    Err(_) => {}
                }
            }
            k += 1;
        }
        Ok(Self(points))
    }

    /// The samples (u, L), ascending in u.
    pub(crate) fn points(&self) -> &[(f64, f64)] {
        &self.0
    }

    /// The bracket [a, b] in u of the first root of L(u) = `length_m` (None if the samples
    /// never reach it), and whether L falls below the length again above it (other equilibria).
    pub(crate) fn bracket(&self, length_m: f64) -> Option<(f64, f64, bool)> {
        let p = &self.0;
        let i = (1..p.len()).find(|&i| p[i - 1].1 < length_m && p[i].1 >= length_m)?;
        let others = p[i..].iter().any(|q| q.1 < length_m);
        Some((p[i - 1].0, p[i].0, others))
    }
}

/// The state of a balloon on more tether than it can lift (L > L_max): the **grounded**
/// state. The balloon stands at H_max; the free part is the L_max configuration, meeting the
/// ground tangentially; the other L − L_max of tether lies straight on the ground downwind of
/// the anchor under the horizontal tension at touchdown, T_h (friction neglected), stretched
/// by T_h/(E A). So the drift is X(L_max) + (L − L_max)(1 + T_h/(E A)), continuous at
/// L = L_max, and the released length adds up to L. With no horizontal tension (no wind)
/// the ground part lies slack at the anchor and the drift stays X(L_max). Tensions, stress
/// and angles at the balloon are those at L_max; the tension at the anchor is T_h.
///
/// The nodes (when the top solution has them) are the free part's, moved downwind by the
/// ground part, then the anchor.
pub fn grounded_at(model: &Model, reach: &Reach, length_m: f64) -> TetherSolution {
    let top = &reach.top_solution;
    let ground_m = (length_m - top.released_length_m).max(0.0);
    let horizontal_n = (top.tension_ground_n * top.angle_ground_rad.sin()).abs();
    let laid_m = if horizontal_n > 0.0 {
        ground_m * (1.0 + horizontal_n / model.axial_stiffness_n)
    } else {
        0.0
    };
    let mut s = top.clone();
    s.released_length_m = top.released_length_m + ground_m;
    s.deformed_length_m = top.deformed_length_m + laid_m;
    // the ground part lies along the horizontal force at touchdown: downwind in the plane
    let [ge, gn] = top.ground_direction;
    let turns = model.tether_wind.turns();
    let moved = |drift_m: &mut f64, east_m: &mut f64, north_m: &mut f64| {
        *east_m += laid_m * ge;
        *north_m += laid_m * gn;
        *drift_m = if turns {
            crate::tether::norm(*east_m, *north_m)
        } else {
            *drift_m + laid_m
        };
    };
    moved(&mut s.drift_m, &mut s.east_m, &mut s.north_m);
    s.tension_ground_n = horizontal_n;
    s.angle_ground_rad = std::f64::consts::FRAC_PI_2;
    s.vertical_force_ground_n = 0.0;
    if !s.nodes.is_empty() {
        for n in &mut s.nodes {
            moved(&mut n.drift_m, &mut n.east_m, &mut n.north_m);
        }
        s.nodes.push(crate::tether::Node {
            arc_length_m: s.released_length_m,
            drift_m: 0.0,
            east_m: 0.0,
            north_m: 0.0,
            altitude_m: 0.0,
            tension_n: horizontal_n,
            angle_rad: std::f64::consts::FRAC_PI_2,
        });
    }
    s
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
    fn the_first_crossing_of_a_folded_path_is_found_even_between_samples() {
        // L(u) = 10 u plus a narrow bump (peak 10 + 20 at u = 0.2, width 0.01) that no sample
        // of 1/32 steps lands on: L = 15 is first reached on the bump's rising side.
        let length =
            |u: f64| -> Result<f64> { Ok(10.0 * u + 20.0 * (-((u - 0.2) / 0.01).powi(2)).exp()) };
        let s = PathSamples::scan(&length, 0.0).unwrap();
        let (a, b, others) = s.bracket(15.0).unwrap();
        assert!(a > 0.15 && a < 0.2 && b < 0.201, "[{a}, {b}]");
        assert!(others, "L is below 15 again after the bump");
        let root = root::brent(|u| length(u).map(|v| v - 15.0), a, b, 1e-12, 200)
            .unwrap()
            .x;
        assert_relative_eq!(length(root).unwrap(), 15.0, epsilon = 1e-9);
        assert!(root < 0.2);
        // above the bump's top (22) no length is reached; below the bump's foot only once
        assert_eq!(s.bracket(25.0), None);
        let (a, b, others) = s.bracket(1.5).unwrap();
        assert!(!others && a >= 0.125 && b <= 0.15625, "[{a}, {b}] {others}");
    }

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

//! Finite-element check of the tether: two-node elastic catenary cable elements
//! (Peyrot & Goulois 1979; paper §4.1, Eqs 27–37) assembled from the anchor to the balloon and
//! solved by Newton–Raphson.
//!
//! # Element
//! An element of unstretched length L, axial stiffness EA and weight w per unstretched length,
//! from its lower node I to its upper node J. With the tension at I taken along the cable
//! towards J, (H, V₀), the vertical component grows by the weight, V(s) = V₀ + w s, H is
//! constant (the drag is lumped to the nodes), T(s) = √(H² + V(s)²), and the chord from I to J
//! is (Eqs 27–28 with F₁ = −H, F₂ = −V₀, F₃ = H, F₄ = V₀ + wL, Eq 30):
//!
//! - l_x = H L/EA + (H/w) [asinh(V_J/|H|) − asinh(V₀/|H|)]
//! - l_z = (T_J² − T_I²)/(2 EA w) + (T_J − T_I)/w
//!
//! and the deformed length is L + (V_J T_J − V₀ T_I + H² A)/(2 EA w) (Eq 29), A the asinh
//! difference. The flexibility matrix (Eq 32), derived by hand and checked against finite
//! differences in the tests:
//!
//! - ∂l_x/∂H = L/EA + A/w − (V_J/T_J − V₀/T_I)/w
//! - ∂l_x/∂V₀ = ∂l_z/∂H = (H/w)(1/T_J − 1/T_I)
//! - ∂l_z/∂V₀ = L/EA + (V_J/T_J − V₀/T_I)/w
//!
//! Its inverse is the tangent stiffness (Eq 33); the 4×4 pattern of Eq 34 follows from the end
//! forces on the nodes, (H, V₀) on I and −(H, V_J) on J. Given the chord, the element's end
//! forces come from a 2×2 Newton iteration on the flexibility, started from the previous
//! solution or, the first time, from the catenary estimate (Eqs 35–36) with λ the root of
//! Eq 37, L² = l_z² + l_x² sinh²λ/λ² (HATASIM takes a small-sag closed form instead).
//!
//! # Global model
//! n elements of equal unstretched length, the anchor node fixed at the origin (x downwind,
//! z up). External nodal loads: the balloon's F_D and F_B − W_bal at the top node, evaluated at
//! the balloon altitude z_top + D/2, and the tether's normal drag, integrated along each
//! element's catenary by Gauss–Legendre quadrature (same drag law, air and wind floor as the
//! other methods) and split to its two nodes with linear shape functions. The loads follow the
//! shape; their derivatives enter the Jacobian by finite differences (per element, and the
//! balloon's with respect to its height), so Newton keeps its quadratic convergence.
//!
//! Layout: [`element`] (one element), [`assembly`] (the mesh, loads, residual and Jacobian),
//! this module (options and the driver); quadrature and Newton live in [`crate::numerics`].
//!
//! Start: Newton–Raphson with a backtracking line search, to ‖R‖/‖P‖ below the tolerance, from
//! [`Start::Continuous`] (the continuous method's nodes at the element ends) or from
//! [`Start::Vertical`] (the vertical hanging tether, the wind applied in load steps that halve
//! on failure). The converged equilibrium is the FE model's own and does not depend on the
//! start (tested); the vertical start is slow, because a displacement Newton step on a cable
//! whose axial stiffness (EA/L_e ≈ 10⁵ N/m) dwarfs its geometric stiffness (T/L_e ≈ 20 N/m)
//! must be cut back by the line search while the tether swings through large rotations.
//! A failed continuous start falls back to the vertical one.

mod assembly;
pub mod element;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::linear;
use crate::numerics::newton::{self, NewtonOptions, NewtonOutcome};
use crate::tether::{norm, Node};

use assembly::{Loaded, Problem, State};
pub use element::{Element, EndForces};

/// Where Newton starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Start {
    /// The continuous method's tether at the same length (few iterations).
    #[default]
    Continuous,
    /// The vertical hanging tether, wind applied in load steps (independent, slow).
    Vertical,
}

/// Options of the FE solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FemOptions {
    /// Starting configuration.
    pub start: Start,
    /// Number of elements (equal unstretched lengths).
    pub elements: usize,
    /// Newton iterations allowed per load step.
    pub max_iterations: usize,
    /// Convergence: ‖R‖/‖P‖ below this (or below 1e-7 when the line search stalls on
    /// rounding noise, which grows with the number of elements).
    pub tolerance: f64,
    /// Gauss–Legendre points per element for the drag loads.
    pub gauss_points: usize,
    /// Points per element in the output shape.
    pub samples_per_element: usize,
    /// Force-march (Picard) relaxation before Newton stops once nodes move less than this [m];
    /// ∞ skips it.
    pub relax_tolerance_m: f64,
}

impl Default for FemOptions {
    fn default() -> Self {
        Self {
            start: Start::Continuous,
            elements: 40,
            max_iterations: 50,
            tolerance: 1e-9,
            gauss_points: 8,
            samples_per_element: 8,
            relax_tolerance_m: 1e-3,
        }
    }
}

/// The FE equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FemSolution {
    /// Released (unstretched) length [m].
    pub tether_length_m: f64,
    /// Balloon centre height above ground [m].
    pub altitude_m: f64,
    /// Drift of the balloon [m].
    pub drift_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Deformed length (Eq 29 summed) [m].
    pub deformed_length_m: f64,
    /// Elements.
    pub elements: usize,
    /// Force-march (Picard) iterations before Newton.
    pub relaxation_iterations: usize,
    /// Newton iterations over all load steps.
    pub iterations: usize,
    /// Load steps taken.
    pub load_steps: usize,
    /// Final ‖R‖ [N].
    pub residual_n: f64,
    /// ‖R‖ at each Newton iteration of the last load step [N].
    pub residual_history_n: Vec<f64>,
    /// Shape, balloon to anchor, anchor frame (arc length from the balloon).
    #[serde(skip)]
    pub nodes: Vec<Node>,
}

/// Solve the FE tether of released length `length_m` under the design's balloon and wind,
/// from `start_shape` (another method's nodes at this length, balloon → anchor, one at each
/// element end; see [`crate::verify::start_shape`]) when the options start from it and it
/// fits, else from the vertical hanging tether. The caller checks that the balloon flies
/// ([`crate::verify::solve_fem`] does both).
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-positive length or fewer than one element;
/// [`Error::NoConvergence`] with the residual history when Newton fails even with small load
/// steps (never a hang: every loop is bounded).
pub fn solve(
    model: &Model,
    length_m: f64,
    options: &FemOptions,
    start_shape: Option<&[Node]>,
) -> Result<FemSolution> {
    validate(length_m, options)?;
    if model.tether_wind.turns() {
        let w = &model.config.wind;
        let (field, value) = if w.veer_deg_per_km != 0.0 {
            ("wind.veer_deg_per_km", w.veer_deg_per_km)
        } else {
            ("wind.directions_deg", f64::NAN)
        };
        return Err(Error::InvalidParameter {
            field: field.into(),
            value,
            expected: "a wind of one direction for the finite-element check, which is planar: \
                       this wind turns with height (the segment and continuum marches solve it \
                       in three dimensions; compare those with `profile --method segments`)"
                .into(),
        });
    }
    let n = options.elements;
    let problem = Problem::new(model, length_m, n, options.gauss_points);
    let element = problem.element;
    // Start, relax by force marches (cheap, robust), then Newton to quadratic convergence.
    let start = match options.start {
        Start::Continuous => start_shape.and_then(|nodes| element_ends(nodes, n)),
        Start::Vertical => None,
    };
    let u0 = match start {
        Some(u) => u,
        None => vertical_shape(model, element, length_m, n)?,
    };
    let forces = problem.solve_elements(&u0, &[])?;
    // An infinite relaxation tolerance skips the force marches (Newton from the start itself).
    let relaxed = if options.relax_tolerance_m.is_finite() {
        problem.relax(
            model,
            State { u: u0, forces },
            options.relax_tolerance_m,
            200,
        )
    } else {
        Ok((State { u: u0, forces }, 0))
    };
    let newton_result = relaxed
        .as_ref()
        .ok()
        .map(|(st, _)| newton(&problem, model, st.clone(), options));
    let (state, iterations, load_steps, history, picard) = match (relaxed, newton_result) {
        (Ok((_, picard)), Some(Ok((st, its, hist)))) => (st, its, 1, hist, picard),
        _ => {
            let (st, its, steps, hist) = vertical_start(&problem, model, length_m, options)?;
            (st, its, steps, hist, 0)
        }
    };
    let (r, _, _) = problem.residual(model, &state, false)?;
    let (x_top, z_top) = problem.position(&state.u, n);
    let top = state.forces[n - 1];
    let mut nodes = Vec::new();
    let samples = options.samples_per_element.max(1);
    for e in (0..n).rev() {
        let (xi, zi) = problem.position(&state.u, e);
        for k in (0..=samples).rev() {
            if e != n - 1 && k == samples {
                continue; // shared with the element above
            }
            let s = element.length_m * k as f64 / samples as f64;
            let (x, z, t, theta) = element.point(state.forces[e], s);
            let [de, dn] = model.tether_wind.planar_downwind();
            nodes.push(Node {
                arc_length_m: length_m - (e as f64 * element.length_m + s),
                drift_m: xi + x,
                east_m: (xi + x) * de,
                north_m: (xi + x) * dn,
                altitude_m: zi + z,
                tension_n: t,
                angle_rad: theta,
            });
        }
    }
    let wl = element.weight_n_per_m * element.length_m;
    Ok(FemSolution {
        tether_length_m: length_m,
        altitude_m: z_top + 0.5 * model.diameter_m(),
        drift_m: x_top,
        tension_top_n: norm(top.horizontal_n, top.vertical_n + wl),
        tension_ground_n: norm(state.forces[0].horizontal_n, state.forces[0].vertical_n),
        deformed_length_m: state
            .forces
            .iter()
            .map(|f| element.deformed_length_m(*f))
            .sum(),
        elements: n,
        relaxation_iterations: picard,
        iterations,
        load_steps,
        residual_n: linear::norm(&r),
        residual_history_n: history,
        nodes,
    })
}

/// Check the length and the element count.
///
/// # Errors
/// [`Error::InvalidParameter`] for a non-positive length or an element count outside
/// [1, 2000].
pub fn validate(length_m: f64, options: &FemOptions) -> Result<()> {
    crate::error::positive("tether_length_m", length_m)?;
    if options.elements == 0 || options.elements > 2000 {
        return Err(Error::InvalidParameter {
            field: "elements".into(),
            value: options.elements as f64,
            expected: "an integer within [1, 2000]".into(),
        });
    }
    // an element of a millimetre or less is below what the catenary element resolves
    let shortest_m = 1e-3 * options.elements as f64;
    if length_m < shortest_m {
        return Err(Error::InvalidParameter {
            field: "tether_length_m".into(),
            value: length_m,
            expected: format!(
                "≥ {shortest_m} m for {} elements (1 mm each) in the finite-element check",
                options.elements
            ),
        });
    }
    Ok(())
}

/// The free-node positions of a shape with one node at each of `n` element ends (balloon →
/// anchor), anchor first; None if it has another number of nodes.
fn element_ends(nodes: &[Node], n: usize) -> Option<Vec<f64>> {
    if nodes.len() != n + 1 {
        return None;
    }
    // nodes run balloon → anchor; FE free nodes are 1..=n from the anchor up
    Some(
        nodes
            .iter()
            .rev()
            .skip(1)
            .flat_map(|p| [p.drift_m, p.altitude_m])
            .collect(),
    )
}

/// The vertical hanging tether under the net lift at the balloon altitude ≈ L + D/2.
fn vertical_shape(model: &Model, element: Element, length_m: f64, n: usize) -> Result<Vec<f64>> {
    let w = model.tether_weight_n_per_m;
    let lift = model
        .balloon_at(length_m + 0.5 * model.diameter_m())
        .map(|b| b.forces.net_lift_n)
        .unwrap_or(0.0);
    if lift - w * length_m <= 0.0 {
        return Err(Error::NoConvergence {
            what: "finite-element tether".into(),
            detail: format!(
                "no vertical start: net lift {lift:.1} N cannot hold {length_m} m of tether"
            ),
        });
    }
    let mut u = vec![0.0; 2 * n];
    let mut z = 0.0;
    for k in 1..=n {
        // tension at the element's middle, from the ground up: T = lift − w (L − s)
        let s_mid = (k as f64 - 0.5) * element.length_m;
        let t = lift - w * (length_m - s_mid);
        z += element.length_m * (1.0 + t / element.axial_stiffness_n);
        u[2 * (k - 1) + 1] = z;
    }
    Ok(u)
}

/// Fallback: from the vertical hanging tether, the wind in load steps halved on failure, each
/// solved by Newton with line search.
fn vertical_start(
    problem: &Problem,
    model: &Model,
    length_m: f64,
    options: &FemOptions,
) -> Result<(State, usize, usize, Vec<f64>)> {
    let n = problem.n;
    let element = problem.element;
    let scaled = |lambda: f64| -> Result<Model> {
        let mut c = model.config.clone();
        c.wind.reference_speed_m_per_s *= lambda;
        Model::new(&c)
    };
    let u = vertical_shape(model, element, length_m, n)?;
    let forces = problem.solve_elements(&u, &[])?;
    let mut state = State { u, forces };
    let (mut done, mut step) = (0.0f64, 1.0f64);
    let (mut iterations, mut load_steps) = (0usize, 0usize);
    let mut history = Vec::new();
    let mut failures = Vec::new();
    while done < 1.0 {
        crate::cancel::check()?;
        let target = (done + step).min(1.0);
        let m = scaled(target)?;
        match newton(problem, &m, state.clone(), options) {
            Ok((st, its, hist)) => {
                state = st;
                iterations += its;
                load_steps += 1;
                history = hist;
                done = target;
                step = (2.0 * step).min(1.0);
            }
            Err(hist) => {
                failures.push(format!(
                    "wind factor {target:.4}: ‖R‖ {}",
                    hist.iter()
                        .map(|r| format!("{r:.2e}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                ));
                step *= 0.5;
                if step < 1.0 / 256.0 {
                    return Err(Error::NoConvergence {
                        what: format!("finite-element tether ({n} elements, L = {length_m} m)"),
                        detail: failures.join("; "),
                    });
                }
            }
        }
    }
    Ok((state, iterations, load_steps, history))
}

/// Relative residual at which the line search may stall on rounding noise.
const ROUND_OFF_FLOOR: f64 = 1e-7;

/// Newton–Raphson with backtracking line search at one load level; Err carries the history.
fn newton(
    p: &Problem,
    model: &Model,
    st: State,
    opt: &FemOptions,
) -> std::result::Result<(State, usize, Vec<f64>), Vec<f64>> {
    let options = NewtonOptions {
        max_iterations: opt.max_iterations,
        tolerance: opt.tolerance,
        round_off_floor: ROUND_OFF_FLOOR,
    };
    match newton::solve(&Loaded { problem: p, model }, st, &options) {
        NewtonOutcome::Converged {
            state,
            iterations,
            history,
        } => Ok((state, iterations, history)),
        NewtonOutcome::Failed { history, .. } => Err(history),
    }
}

/// The continuous method's start (as [`crate::verify::start_shape`]), for the tests.
#[cfg(test)]
fn test_start(model: &Model, length_m: f64, n: usize) -> Vec<f64> {
    let nodes = crate::verify::start_shape(model, length_m, n)
        .unwrap()
        .unwrap();
    element_ends(&nodes, n).unwrap()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use approx::assert_relative_eq;

    #[test]
    fn single_element_without_tether_drag_is_the_closed_form_elastic_catenary() {
        // Wind on the balloon only: the top force (F_D, F_B − W_bal) at the converged altitude,
        // the chord must equal Eqs 27–28 for H = F_D, V₀ = lift − wL.
        let mut c = Config::default();
        c.model.tether_drag = Some(false);
        let m = Model::new(&c).unwrap();
        let l = 900.0;
        let s = crate::verify::solve_fem(
            &m,
            l,
            &FemOptions {
                elements: 1,
                ..FemOptions::default()
            },
        )
        .unwrap();
        let b = m.balloon_at(s.altitude_m).unwrap().forces;
        let el = Element {
            length_m: l,
            axial_stiffness_n: m.axial_stiffness_n,
            weight_n_per_m: m.tether_weight_n_per_m,
        };
        let (lx, lz) = el.projections(EndForces {
            horizontal_n: b.drag_n,
            vertical_n: b.net_lift_n - m.tether_weight_n_per_m * l,
        });
        assert_relative_eq!(s.drift_m, lx, max_relative = 1e-8);
        assert_relative_eq!(s.altitude_m - 2.5, lz, max_relative = 1e-8);
        assert_relative_eq!(s.tension_top_n, b.tension_n, max_relative = 1e-8);
    }

    #[test]
    fn no_wind_single_element_is_the_elastic_hanging_tether() {
        let mut c = Config::default();
        c.wind.reference_speed_m_per_s = 0.0;
        let m = Model::new(&c).unwrap();
        let s = crate::verify::solve_fem(
            &m,
            800.0,
            &FemOptions {
                elements: 1,
                ..FemOptions::default()
            },
        )
        .unwrap();
        // Closed form: top height z = L + (T_g L + w L²/2)/EA with T_g = lift(H) − w L.
        let w = m.tether_weight_n_per_m;
        let top = s.altitude_m - 2.5;
        let lift = m.balloon_at(s.altitude_m).unwrap().forces.net_lift_n;
        let tg = lift - w * 800.0;
        let z = 800.0 + (tg * 800.0 + 0.5 * w * 800.0 * 800.0) / m.axial_stiffness_n;
        assert_relative_eq!(top, z, max_relative = 1e-10);
        assert_eq!(s.drift_m, 0.0);
        assert_relative_eq!(s.tension_ground_n, tg, max_relative = 1e-8);
    }
}

//! The continuum (K → 0) form of the tether equations, integrated adaptively.
//!
//! # Derivation
//! Divide the segment balance (paper Eq 15 with D_τ = 0) by the unstretched segment length K
//! and let K → 0. With s the unstretched arc length from the attachment point, F_x = T sin θ
//! and F_z = T cos θ:
//!
//! - dF_x/ds = q cos θ, dF_z/ds = −w − q sin θ (Eq 15; Eq 14's D_n cos θ and −m g − D_n sin θ
//!   per unit K),
//! - dx/ds = (1 + ε) sin θ, dh/ds = −(1 + ε) cos θ (Eqs 23, 25 per unit K),
//!
//! where ε = T/(E A) is the strain (Eq 20 per unit K), w = ρ_tet A g the weight per unstretched
//! length (Eq 17) and q the normal drag per unstretched length,
//! q = ½ ρ (v cos θ)² d_def (1 + ε) C_dn(Re), d_def = d/√(1 + ε), Re = ρ v cos θ d_def/μ
//! (Eqs 18, 19, 21, 22 divided by K: the stretched length (1 + ε) and the thinned diameter
//! enter exactly as in the segments). In terms of (T, θ) this reads dT/ds = −w cos θ and
//! T dθ/ds = q + w sin θ: drag turns the tether but does no work on its tension. The
//! Cartesian form (F_x, F_z) is used because it has no division by T in the force equations
//! and F_z = 0 is the physical limit (the tether meeting the ground tangentially).
//!
//! Initial values at s = 0: F_x = F_D, F_z = F_B − W_bal (Eq 7), x = 0, h = H − D/2.
//! Terminal events: h = 0 (the anchor: L = s there, exactly, with no segment stop rule) and
//! F_z = 0 above the ground (infeasible altitude). The segment method's stop rules approximate
//! the first event to within one segment (HATASIM: whole segments, the last node up to K cos θ
//! below ground; Eq 24: the last centre below ε), which is one of its two O(K) errors; the other
//! is its explicit use of the upper-node angle and tension over each segment.
//!
//! The model profile applies as for segments: air density and viscosity at the balloon or
//! local, g, the atmosphere exponents, the wind height floor and the cylinder exponent.
//! The right-hand side is piecewise: C_dn jumps at Re = 1, 100 and 2·10⁵ (Eq 21), and a
//! measured wind profile's slope jumps at every level. The march integrates one piece at a
//! time — the wind of one profile piece and one formula of Eq 21, each extended smoothly past
//! its ends — and switches where the tether leaves it (height at a level, Re at a break; see
//! [`crate::numerics::ode`]), so no step straddles a kink or a jump: a 40-level sounding
//! costs about as many evaluations as the power law, where stepping across the kinks cost 3×
//! and left errors that made near-tangent landings fail.

use crate::error::Result;
use std::cell::Cell;

use crate::drag::{cylinder_piece, cylinder_piece_bounds};
use crate::error::Error;
use crate::model::{FlowPieces, Model};
use crate::numerics::ode::{self, Termination};
use crate::tether::types::{norm, Infeasible, March, Method, Node, TetherSolution};

/// [`crate::tether::march_landing`] in the vertical plane of a wind that does not turn (drift
/// downwind).
pub(crate) fn march_planar(
    model: &Model,
    altitude_m: f64,
    node_spacing_m: f64,
    land_within_m: f64,
) -> Result<March> {
    crate::cancel::check()?;
    let b = model.balloon_at(altitude_m)?;
    let f = b.forces;
    if f.net_lift_n <= 0.0 {
        return Ok(March::Infeasible(Infeasible::NoNetLift {
            net_lift_n: f.net_lift_n,
        }));
    }
    let top = altitude_m - 0.5 * model.diameter_m();
    let ea = model.axial_stiffness_n;
    let w = model.tether_weight_n_per_m;
    let d = model.config.tether.diameter_m;
    let balloon_air = (b.air.density_kg_per_m3, b.air.viscosity_pa_s);
    // The regime the right-hand side is evaluated in: one piece of the wind profile and one
    // of the drag curve, switched where the tether leaves them (`switching` below), so that no
    // step straddles a measured profile's level (a kink) or a jump of C_dn (Eq 21).
    let local = |y: &[f64; 4]| {
        let t = norm(y[0], y[1]);
        let stretch = 1.0 + t / ea;
        // per unstretched metre: a stretched length `stretch`, diameter d/√stretch
        (t, stretch, d / stretch.sqrt())
    };
    let reynolds = |wind_piece: usize, y: &[f64; 4]| {
        let (t, _, dd) = local(y);
        model.tether_reynolds_on(wind_piece, y[3], (y[1] / t).max(0.0), dd, balloon_air)
    };
    let pieces = Cell::new(FlowPieces {
        wind: model.tether_wind.piece(top),
        drag: 0,
    });
    let rhs = |_s: f64, y: &[f64; 4]| -> [f64; 4] {
        let (fx, fz, _, h) = (y[0], y[1], y[2], y[3]);
        let (t, stretch, dd) = local(y);
        let (sn, cs) = (fx / t, fz / t);
        let q =
            model.tether_normal_drag_on_n(pieces.get(), h, cs.max(0.0), dd, stretch, balloon_air);
        [q * cs, -w - q * sn, stretch * sn, -stretch * cs]
    };
    // No tether can be longer than the one whose weight equals the net lift.
    let s_max = 1.0001 * f.net_lift_n / w + 1.0;
    let events = |_s: f64, y: &[f64; 4], g: &mut Vec<f64>| {
        g.clear();
        g.push(y[3]); // ground reached
        g.push(y[1]); // vertical force gone
        let p = pieces.get();
        push_switches(model, p, y[3], || reynolds(p.wind, y), g);
    };
    let switch = |k: usize| pieces.set(switched(pieces.get(), k));
    let opts = march_options(model, top, &[]);
    let mut nodes: Vec<Node> = Vec::new();
    let mut deformed = 0.0;
    let mut tmax = f.tension_n;
    let node = |s: f64, y: &[f64; 4]| Node {
        arc_length_m: s,
        drift_m: y[2],
        east_m: 0.0,
        north_m: 0.0,
        altitude_m: y[3],
        tension_n: norm(y[0], y[1]),
        angle_rad: y[0].atan2(y[1]),
    };
    let y0 = [f.drag_n, f.net_lift_n, 0.0, top];
    pieces.set(FlowPieces {
        drag: cylinder_piece(reynolds(pieces.get().wind, &y0)),
        ..pieces.get()
    });
    if node_spacing_m > 0.0 {
        nodes.push(node(0.0, &y0));
    }
    let mut next_node = node_spacing_m;
    let out = if top <= 0.0 {
        ode::Outcome {
            t: 0.0,
            y: y0,
            termination: Termination::Event(0),
            accepted: 0,
            rejected: 0,
            evaluations: 0,
            next_step: 0.0,
        }
    } else {
        let on_step = |step: &ode::DenseStep<4>, switched: Option<usize>| {
            if let Some(k) = switched {
                switch(k);
            }
            let a = step.at(step.t0);
            let e = step.at(step.t1);
            // Deformed length: integral of (1 + T/EA) ds by Simpson on the dense output.
            let m = step.at(0.5 * (step.t0 + step.t1));
            let ten = |y: &[f64; 4]| norm(y[0], y[1]);
            deformed +=
                (step.t1 - step.t0) / 6.0 * (6.0 + (ten(&a) + 4.0 * ten(&m) + ten(&e)) / ea);
            tmax = tmax.max(ten(&e));
            if node_spacing_m > 0.0 {
                while next_node < step.t1 {
                    nodes.push(node(next_node, &step.at(next_node)));
                    next_node += node_spacing_m;
                }
            }
        };
        ode::integrate(rhs, 0.0, y0, s_max, events, &opts, on_step)
    };
    match out.termination {
        Termination::Event(0) => {}
        Termination::Event(_) if out.y[3] <= land_within_m => {}
        Termination::Event(_) => {
            return Ok(March::Infeasible(Infeasible::TetherOnGround {
                height_m: out.y[3].max(0.0),
                arc_length_m: out.t,
                drift_m: out.y[2],
                horizontal_force_n: out.y[0],
            }))
        }
        other => {
            return Err(Error::NoConvergence {
                what: format!("continuous tether march at H = {altitude_m:.3} m"),
                detail: format!(
                    "{other} after {} steps ({} rejected)",
                    out.accepted, out.rejected
                ),
            })
        }
    }
    let released = out.t;
    if node_spacing_m > 0.0 {
        // The anchor is always the last node; a spaced node within a hair of it is replaced.
        if nodes.len() > 1
            && nodes
                .last()
                .is_some_and(|n| released - n.arc_length_m < 1e-6 * node_spacing_m)
        {
            nodes.pop();
        }
        nodes.push(node(released, &out.y));
        crate::tether::to_anchor_frame(&mut nodes, out.y[2]);
    }
    let margin = f.net_lift_n - released * w;
    if margin <= 0.0 {
        return Ok(March::Infeasible(Infeasible::Overweight {
            margin_n: margin,
        }));
    }
    let t_ground = norm(out.y[0], out.y[1]);
    Ok(March::Grounded(TetherSolution {
        method: Method::Continuous,
        altitude_m,
        released_length_m: released,
        continuous_length_m: released,
        deformed_length_m: deformed,
        drift_m: out.y[2],
        east_m: 0.0,
        north_m: 0.0,
        ground_direction: [1.0, 0.0],
        tension_top_n: f.tension_n,
        angle_top_rad: f.angle_rad,
        tension_ground_n: t_ground,
        angle_ground_rad: out.y[0].atan2(out.y[1]),
        vertical_force_ground_n: out.y[1],
        tension_max_n: tmax,
        net_lift_n: f.net_lift_n,
        balloon_drag_n: f.drag_n,
        balloon_lift_n: f.lift_n,
        trim_alpha_deg: f.trim_alpha_deg,
        evaluations: out.evaluations,
        nodes,
        other_equilibria: false,
    }))
}

/// The switching functions of regime `p` after a march's two terminal events, positive inside
/// it: the height `height_m` within the wind piece's levels, and (with tether drag) the
/// Reynolds number, `reynolds()`, within the drag piece's (Eq 21).
pub(crate) fn push_switches(
    model: &Model,
    p: FlowPieces,
    height_m: f64,
    reynolds: impl FnOnce() -> f64,
    g: &mut Vec<f64>,
) {
    let inside = |x: f64, (lo, hi): (f64, f64)| -> [f64; 2] {
        [
            if lo.is_finite() { x - lo } else { 1.0 },
            if hi.is_finite() { hi - x } else { 1.0 },
        ]
    };
    g.extend(inside(height_m, model.tether_wind.piece_bounds_m(p.wind)));
    if model.options.tether_drag {
        g.extend(inside(reynolds(), cylinder_piece_bounds(p.drag)));
    }
}

/// The regime after event `k` (one of [`push_switches`]' functions, after the two terminal
/// events) reached zero: the neighbouring wind or drag piece.
pub(crate) fn switched(mut p: FlowPieces, k: usize) -> FlowPieces {
    match k {
        2 => p.wind = p.wind.saturating_sub(1),
        3 => p.wind += 1,
        4 => p.drag = p.drag.saturating_sub(1),
        _ => p.drag += 1,
    }
    p
}

/// The integrator's options for a march from the attachment point at height `top`, the
/// state's `vectors` measured by their lengths ([`ode::Options::vectors`]).
pub(crate) fn march_options(
    model: &Model,
    top: f64,
    vectors: &'static [(usize, usize)],
) -> ode::Options {
    ode::Options {
        rtol: model.config.numerics.ode_relative_tolerance,
        atol: model.config.numerics.ode_relative_tolerance * 1e-2,
        first_step: top.clamp(1e-6, 10.0),
        max_step: f64::INFINITY,
        max_steps: 200_000,
        event_tol: 1e-9,
        terminal_events: 2,
        vectors,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::tether::march_continuous;
    use crate::tether::march_segments;
    use approx::assert_relative_eq;

    fn model(f: impl FnOnce(&mut Config)) -> Model {
        let mut c = Config::default();
        f(&mut c);
        Model::new(&c).unwrap()
    }

    #[test]
    fn no_wind_vertical_tether_with_linear_tension() {
        let m = model(|c| c.wind.reference_speed_m_per_s = 0.0);
        let s = march_continuous(&m, 500.0, 10.0)
            .unwrap()
            .grounded()
            .unwrap();
        assert_eq!(s.drift_m, 0.0);
        let w = m.tether_weight_n_per_m;
        for n in &s.nodes {
            assert_relative_eq!(
                n.tension_n,
                s.tension_top_n - w * n.arc_length_m,
                max_relative = 1e-9
            );
        }
        // Exact elastic hanging chain: drop = L + (T0 L − w L²/2)/EA.
        let l = s.released_length_m;
        let drop = l + (s.tension_top_n * l - 0.5 * w * l * l) / m.axial_stiffness_n;
        assert_relative_eq!(drop, 500.0 - 2.5, max_relative = 1e-9);
        assert_relative_eq!(s.deformed_length_m, drop, max_relative = 1e-9);
    }

    #[test]
    fn agrees_with_the_segment_method_to_its_order() {
        let m = model(|_| {});
        let c = march_continuous(&m, 863.5, 0.0)
            .unwrap()
            .grounded()
            .unwrap();
        let s = march_segments(&m, 863.5, false)
            .unwrap()
            .grounded()
            .unwrap();
        assert_relative_eq!(
            c.released_length_m,
            s.continuous_length_m,
            max_relative = 5e-4
        );
        assert_relative_eq!(c.drift_m, s.drift_m, max_relative = 5e-4);
        assert!(c.evaluations < 2000, "{}", c.evaluations);
    }
}

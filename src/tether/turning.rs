//! The tether in a wind that turns with height: the continuum equations and the segment march
//! of [`crate::tether::continuum`] and [`crate::tether`] written for vectors, in three dimensions.
//!
//! # Equations
//! Frame: east, north, up; r(s) the position of the tether at unstretched arc length s from
//! the attachment point, relative to it; F(s) the force the tether below s must hold, i.e.
//! the balloon's force plus every load between the balloon and s (so the tether pulls the
//! part above with −F). With f the drag per unstretched length and w the weight per
//! unstretched length (Eq 17):
//!
//! - dF/ds = f − w ẑ, F(0) = (F_D ŵ_b, F_B − W_bal) — the balloon's drag (Eq 11) along the
//!   wind at the balloon ŵ_b, its net lift up (Eq 7);
//! - dr/ds = (1 + ε) t, t = −F/|F| the tether's direction towards the anchor, ε = |F|/(E A)
//!   (Eq 20 per unit K);
//! - f = q ŵ_n: the cylinder law of Eq 21 on the **normal component** of the wind,
//!   w_n = w − (w·t) t, q = ½ ρ |w_n|² d_def (1 + ε) C_dn(Re), Re = ρ |w_n| d_def/μ
//!   (Eqs 18, 19, 21, 22 per unit K), tangential drag neglected as in the paper.
//!
//! In a wind of one direction the tether stays in the vertical plane along it, |w_n| = v cos θ
//! and ŵ_n = (cos θ, −sin θ) in (downwind, up): these are the planar equations of
//! [`crate::tether::continuum`] (dF_x/ds = q cos θ, dF_z/ds = −w − q sin θ) and of the segment march
//! (Eq 15). That is why a wind that does not turn is still solved by the planar marches (the
//! same numbers as before, placed along the wind's direction); these marches answer a wind
//! that turns (a veer, or a profile whose levels' directions differ), and the tests check
//! them against the planar ones on a wind that does not.
//!
//! Events and switches as in the plane: the ground (h = 0, L = s there), the vertical force
//! gone above the ground (F_z = 0: the rest of the tether would lie on the ground; the maximum
//! altitude is where it happens at the anchor), and the regime — one piece of the wind
//! profile, one formula of Eq 21 — switched where the tether leaves it.

use std::cell::Cell;

use crate::config::StopRule;
use crate::drag::cylinder_piece;
use crate::error::Error;
use crate::error::Result;
use crate::model::{FlowPieces, Model};
use crate::numerics::ode::{self, Termination};
use crate::tether::continuum::{march_options, push_switches, switched};
use crate::tether::types::{norm, Infeasible, March, Method, Node, TetherSolution};

/// The state's vectors for the integrator's error: the force, and the position (the offset
/// east and north with the height), each measured against its length, so that the error
/// control does not depend on the frame (rotating the wind rotates the solution) and a
/// component crossing zero is not held to the absolute tolerance. (The position as one
/// vector, rather than its horizontal part alone, took a march on the OUN sounding from 198 to
/// 155 evaluations; the planar reduction stays within 4e-9 at the default tolerance.)
const VECTORS: &[(usize, usize)] = &[(0, 3), (3, 6)];

/// |(a, b, c)|.
#[inline]
fn norm3(a: f64, b: f64, c: f64) -> f64 {
    (a * a + b * b + c * c).sqrt()
}

/// The normal component of the wind `(u, v)` on a tether whose force is `f` (its direction
/// t = −f/|f|): w_n = w − (w·t) t, and its length [m/s].
#[inline]
fn normal_wind(u: f64, v: f64, f: [f64; 3], tension_n: f64) -> ([f64; 3], f64) {
    let inv = -1.0 / tension_n;
    let t = [f[0] * inv, f[1] * inv, f[2] * inv];
    let along = u * t[0] + v * t[1];
    let wn = [u - along * t[0], v - along * t[1], -along * t[2]];
    (wn, norm3(wn[0], wn[1], wn[2]))
}

/// A node of the tether at offset `r` (east, north, up relative to the attachment point)
/// under force `f`; placed relative to the anchor by [`place_nodes`].
fn node(s: f64, f: [f64; 3], r: [f64; 3]) -> Node {
    let horizontal = norm(f[0], f[1]);
    Node {
        arc_length_m: s,
        drift_m: 0.0,
        east_m: r[0],
        north_m: r[1],
        altitude_m: r[2],
        tension_n: norm3(f[0], f[1], f[2]),
        angle_rad: horizontal.atan2(f[2]),
    }
}

/// Nodes hold their offset from the attachment point; the anchor is at offset `anchor`, so the
/// balloon is at −anchor from it and a node at its offset minus the anchor's.
fn place_nodes(nodes: &mut [Node], anchor: [f64; 2]) {
    for n in nodes {
        n.east_m -= anchor[0];
        n.north_m -= anchor[1];
        n.drift_m = norm(n.east_m, n.north_m);
    }
}

/// The balloon's force on the tether's top (F_D along the wind at the balloon, the net lift
/// up) and the air there, or why it does not fly.
type Top = ([f64; 3], crate::model::BalloonState);

fn top_force(model: &Model, altitude_m: f64) -> Result<std::result::Result<Top, Infeasible>> {
    let b = model.balloon_at(altitude_m)?;
    let f = b.forces;
    if f.net_lift_n <= 0.0 {
        return Ok(Err(Infeasible::NoNetLift {
            net_lift_n: f.net_lift_n,
        }));
    }
    let [e, n] = model.balloon_wind.downwind_at(altitude_m);
    Ok(Ok(([f.drag_n * e, f.drag_n * n, f.net_lift_n], b)))
}

/// The solution once the tether has reached the ground at arc length `released` with force
/// `fg` (its vertical part > 0) and anchor offset `rg`.
#[allow(clippy::too_many_arguments)]
fn solution(
    model: &Model,
    method: Method,
    altitude_m: f64,
    b: &crate::model::BalloonState,
    released: f64,
    continuous: f64,
    deformed: f64,
    tension_max_n: f64,
    fg: [f64; 3],
    rg: [f64; 3],
    mut nodes: Vec<Node>,
    evaluations: usize,
) -> March {
    // No Eq 26 check: in the plane the drag only pulls the tether down, so a tether that
    // reached the ground with F_z > 0 weighs less than the net lift; in a turning wind the
    // drag may lift parts of it, and the anchor's vertical force (> 0 here) is the test.
    let f = b.forces;
    place_nodes(&mut nodes, [rg[0], rg[1]]);
    let (east, north) = (-rg[0], -rg[1]);
    March::Grounded(TetherSolution {
        method,
        altitude_m,
        released_length_m: released,
        continuous_length_m: continuous,
        deformed_length_m: deformed,
        drift_m: norm(east, north),
        east_m: east,
        north_m: north,
        ground_direction: {
            let h = norm(fg[0], fg[1]);
            if h > 0.0 {
                [fg[0] / h, fg[1] / h]
            } else {
                model.balloon_wind.downwind_at(altitude_m)
            }
        },
        tension_top_n: f.tension_n,
        angle_top_rad: f.angle_rad,
        tension_ground_n: norm3(fg[0], fg[1], fg[2]),
        angle_ground_rad: norm(fg[0], fg[1]).atan2(fg[2]),
        vertical_force_ground_n: fg[2],
        tension_max_n,
        net_lift_n: f.net_lift_n,
        balloon_drag_n: f.drag_n,
        balloon_lift_n: f.lift_n,
        trim_alpha_deg: f.trim_alpha_deg,
        evaluations,
        nodes,
        other_equilibria: false,
    })
}

/// The continuum march of [`crate::tether::march_continuous`] in three dimensions, for a
/// wind that turns; `land_within_m` as [`crate::tether::continuum`]'s landing tolerance.
///
/// # Errors
/// [`Error::AltitudeOutOfRange`] outside the troposphere; [`Error::NoConvergence`] if the
/// integrator fails.
pub(crate) fn march_continuous(
    model: &Model,
    altitude_m: f64,
    node_spacing_m: f64,
    land_within_m: f64,
) -> Result<March> {
    crate::cancel::check()?;
    let (f0, b) = match top_force(model, altitude_m)? {
        Ok(t) => t,
        Err(why) => return Ok(March::Infeasible(why)),
    };
    let f = b.forces;
    let top = altitude_m - 0.5 * model.diameter_m();
    let ea = model.axial_stiffness_n;
    let w = model.tether_weight_n_per_m;
    let d = model.config.tether.diameter_m;
    let air = (b.air.density_kg_per_m3, b.air.viscosity_pa_s);
    let wind = &model.tether_wind;
    // y = [F_e, F_n, F_z, e, n, h]
    let local = |y: &[f64; 6]| {
        let t = norm3(y[0], y[1], y[2]);
        let stretch = 1.0 + t / ea;
        (t, stretch, d / stretch.sqrt())
    };
    let normal = |wind_piece: usize, y: &[f64; 6], t: f64| {
        let [u, v] = wind.velocity_on_piece_m_per_s(wind_piece, y[5]);
        normal_wind(u, v, [y[0], y[1], y[2]], t)
    };
    let reynolds = |wind_piece: usize, y: &[f64; 6]| {
        let (t, _, dd) = local(y);
        let (_, vn) = normal(wind_piece, y, t);
        model.tether_reynolds_of_normal_speed(y[5], vn, dd, air)
    };
    let pieces = Cell::new(FlowPieces {
        wind: wind.piece(top),
        drag: 0,
    });
    let drag_on = model.options.tether_drag;
    let rhs = |_s: f64, y: &[f64; 6]| -> [f64; 6] {
        let (t, stretch, dd) = local(y);
        let p = pieces.get();
        let (mut fe, mut fn_, mut fz) = (0.0, 0.0, -w);
        if drag_on {
            let (wn, vn) = normal(p.wind, y, t);
            if vn > 0.0 {
                let q =
                    model.tether_drag_of_normal_speed_n(Some(p.drag), y[5], vn, dd, stretch, air)
                        / vn;
                fe += q * wn[0];
                fn_ += q * wn[1];
                fz += q * wn[2];
            }
        }
        let k = -stretch / t;
        [fe, fn_, fz, k * y[0], k * y[1], k * y[2]]
    };
    // The planar bound (the tether whose weight is the net lift) does not hold here: where the
    // wind blows along the tether towards the anchor, its normal drag lifts the tether.
    let s_max = 10.0 * (f.net_lift_n / w + 1.0);
    let events = |_s: f64, y: &[f64; 6], g: &mut Vec<f64>| {
        g.clear();
        g.push(y[5]); // ground reached
        g.push(y[2]); // vertical force gone
        let p = pieces.get();
        push_switches(model, p, y[5], || reynolds(p.wind, y), g);
    };
    let switch = |k: usize| pieces.set(switched(pieces.get(), k));
    let opts = march_options(model, top, VECTORS);
    let y0 = [f0[0], f0[1], f0[2], 0.0, 0.0, top];
    pieces.set(FlowPieces {
        drag: cylinder_piece(reynolds(pieces.get().wind, &y0)),
        ..pieces.get()
    });
    let mut nodes: Vec<Node> = Vec::new();
    let as_node = |s: f64, y: &[f64; 6]| node(s, [y[0], y[1], y[2]], [y[3], y[4], y[5]]);
    if node_spacing_m > 0.0 {
        nodes.push(as_node(0.0, &y0));
    }
    let mut next_node = node_spacing_m;
    let mut deformed = 0.0;
    let mut tmax = f.tension_n;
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
        let on_step = |step: &ode::DenseStep<6>, switched: Option<usize>| {
            if let Some(k) = switched {
                switch(k);
            }
            let ten = |y: &[f64; 6]| norm3(y[0], y[1], y[2]);
            let (a, e) = (step.at(step.t0), step.at(step.t1));
            let m = step.at(0.5 * (step.t0 + step.t1));
            deformed +=
                (step.t1 - step.t0) / 6.0 * (6.0 + (ten(&a) + 4.0 * ten(&m) + ten(&e)) / ea);
            tmax = tmax.max(ten(&e));
            if node_spacing_m > 0.0 {
                while next_node < step.t1 {
                    nodes.push(as_node(next_node, &step.at(next_node)));
                    next_node += node_spacing_m;
                }
            }
        };
        ode::integrate(rhs, 0.0, y0, s_max, events, &opts, on_step)
    };
    let y = out.y;
    match out.termination {
        Termination::Event(0) => {}
        Termination::Event(_) if y[5] <= land_within_m => {}
        Termination::Event(_) => {
            return Ok(March::Infeasible(Infeasible::TetherOnGround {
                height_m: y[5].max(0.0),
                arc_length_m: out.t,
                drift_m: norm(y[3], y[4]),
                horizontal_force_n: norm(y[0], y[1]),
            }))
        }
        other => {
            return Err(Error::NoConvergence {
                what: format!("continuous tether march (3-D) at H = {altitude_m:.3} m"),
                detail: format!(
                    "{other} after {} steps ({} rejected)",
                    out.accepted, out.rejected
                ),
            })
        }
    }
    let released = out.t;
    if node_spacing_m > 0.0 {
        if nodes.len() > 1
            && nodes
                .last()
                .is_some_and(|n| released - n.arc_length_m < 1e-6 * node_spacing_m)
        {
            nodes.pop();
        }
        nodes.push(as_node(released, &y));
    }
    Ok(solution(
        model,
        Method::Continuous,
        altitude_m,
        &b,
        released,
        released,
        deformed,
        tmax,
        [y[0], y[1], y[2]],
        [y[3], y[4], y[5]],
        nodes,
        out.evaluations,
    ))
}

/// The paper's segment march (Eqs 14–25, Algorithm 1) node by node with the tension vector:
/// each segment takes its upper node's force and direction, its elongation (Eq 20), centre
/// height (Eq 23) and thinned diameter (Eq 19); the drag of the wind's normal component at the
/// centre (Eqs 18, 21, 22) along that component; the force balance (Eq 15) and the position
/// (Eq 25) as vectors; the same stop rules as [`crate::tether::march_segments`].
///
/// # Errors
/// [`Error::AltitudeOutOfRange`] when the balloon is outside the troposphere.
pub(crate) fn march_segments(model: &Model, altitude_m: f64, record_nodes: bool) -> Result<March> {
    let (mut fv, b) = match top_force(model, altitude_m)? {
        Ok(t) => t,
        Err(why) => return Ok(March::Infeasible(why)),
    };
    let f = b.forces;
    let k = model.config.numerics.segment_length_m;
    let ea = model.axial_stiffness_n;
    let d = model.config.tether.diameter_m;
    let seg_weight = model.tether_weight_n_per_m * k;
    let air = (b.air.density_kg_per_m3, b.air.viscosity_pa_s);
    let top = altitude_m - 0.5 * model.diameter_m();
    let mut stop = crate::tether::types::StopCheck::new(
        model.options.stop_rule,
        model.config.numerics.ground_tolerance_m,
        top,
    );
    let mut r = [0.0, 0.0, top];
    let mut t = f.tension_n;
    let (mut deformed, mut tmax, mut n) = (0.0, t, 0usize);
    let mut nodes = Vec::new();
    if record_nodes {
        nodes.push(node(0.0, fv, r));
    }
    let fraction = 'march: loop {
        for _ in 0..crate::cancel::MARCH_CHECK_EVERY {
            let dir = [-fv[0] / t, -fv[1] / t, -fv[2] / t];
            let ell = k * (1.0 + t / ea);
            let h_mid = r[2] + 0.5 * ell * dir[2];
            let di = d * (k / ell).sqrt();
            if model.options.tether_drag {
                let [u, v] = model.tether_wind.velocity_m_per_s(h_mid);
                let (wn, vn) = normal_wind(u, v, fv, t);
                if vn > 0.0 {
                    let dn = model.tether_drag_of_normal_speed_n(None, h_mid, vn, di, ell, air);
                    for (c, wc) in fv.iter_mut().zip(wn) {
                        *c += dn * wc / vn;
                    }
                }
            }
            fv[2] -= seg_weight;
            let z_upper = r[2];
            for (c, dc) in r.iter_mut().zip(dir) {
                *c += ell * dc;
            }
            deformed += ell;
            n += 1;
            if fv[2] <= 0.0 {
                return Ok(March::Infeasible(Infeasible::TetherOnGround {
                    height_m: z_upper.max(0.0),
                    arc_length_m: n as f64 * k,
                    drift_m: norm(r[0], r[1]),
                    horizontal_force_n: norm(fv[0], fv[1]),
                }));
            }
            t = norm3(fv[0], fv[1], fv[2]);
            tmax = tmax.max(t);
            if record_nodes {
                nodes.push(node(n as f64 * k, fv, r));
            }
            let at = match model.options.stop_rule {
                StopRule::LowerNode => r[2],
                StopRule::SegmentCentre => h_mid,
            };
            if let Some(fraction) = stop.reached(at) {
                break 'march fraction;
            }
        }
        crate::cancel::check()?;
    };
    let released = n as f64 * k;
    Ok(solution(
        model,
        Method::Segments,
        altitude_m,
        &b,
        released,
        (n as f64 - 1.0 + fraction) * k,
        deformed,
        tmax,
        fv,
        r,
        nodes,
        n,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{Config, WindProfileKind};
    use approx::assert_relative_eq;

    fn model(f: impl FnOnce(&mut Config)) -> Model {
        let mut c = Config::default();
        f(&mut c);
        Model::new(&c).expect("a valid test design")
    }

    fn grounded(m: March) -> TetherSolution {
        match m {
            March::Grounded(s) => s,
            other => panic!("not grounded: {other:?}"),
        }
    }

    /// A measured profile of `levels` (height, speed, from-direction).
    fn table(c: &mut Config, levels: &[(f64, f64, f64)]) {
        c.wind.profile = WindProfileKind::Table;
        c.wind.heights_m = levels.iter().map(|l| l.0).collect();
        c.wind.speeds_m_per_s = levels.iter().map(|l| l.1).collect();
        c.wind.directions_deg = levels.iter().map(|l| l.2).collect();
    }

    fn assert_same(a: &TetherSolution, b: &TetherSolution, rel: f64) {
        for (x, y, what) in [
            (a.released_length_m, b.released_length_m, "L"),
            (a.drift_m, b.drift_m, "X"),
            (a.tension_ground_n, b.tension_ground_n, "T_ground"),
            (a.tension_max_n, b.tension_max_n, "T_max"),
            (a.deformed_length_m, b.deformed_length_m, "deformed"),
            (
                a.angle_ground_rad,
                b.angle_ground_rad,
                "angle at the anchor",
            ),
        ] {
            assert_relative_eq!(x, y, max_relative = rel);
            assert!(
                (x - y).abs() <= rel * x.abs().max(y.abs()),
                "{what}: {x} vs {y}"
            );
        }
        let scale = a.drift_m.max(1.0);
        assert!(
            (a.east_m - b.east_m).abs() <= rel * scale,
            "east {} vs {}",
            a.east_m,
            b.east_m
        );
        assert!(
            (a.north_m - b.north_m).abs() <= rel * scale,
            "north {} vs {}",
            a.north_m,
            b.north_m
        );
    }

    /// The planar reduction: in a wind of one direction the 3-D equations are the planar ones
    /// (the march here is forced on a wind that `turns()` says is planar).
    #[test]
    fn a_wind_of_one_direction_gives_the_planar_tether_in_3d() {
        for direction in [270.0, 30.0, 135.0] {
            let m = model(|c| {
                c.wind.direction_deg = direction;
                c.numerics.ode_relative_tolerance = 1e-12;
            });
            assert!(!m.tether_wind.turns());
            for h in [300.0, 863.5, 1040.0] {
                let planar = grounded(crate::tether::march_continuous(&m, h, 0.0).unwrap());
                let spatial = grounded(march_continuous(&m, h, 0.0, 0.0).unwrap());
                assert_same(&planar, &spatial, 1e-9);
                let planar = grounded(crate::tether::march_segments(&m, h, false).unwrap());
                let spatial = grounded(march_segments(&m, h, false).unwrap());
                assert_eq!(planar.released_length_m, spatial.released_length_m);
                assert_same(&planar, &spatial, 1e-11);
            }
            // the drift points where the wind blows: from `direction` towards its opposite
            let s = grounded(crate::tether::march_continuous(&m, 863.5, 0.0).unwrap());
            let bearing = s.bearing_deg();
            let towards = (direction + 180.0) % 360.0;
            assert!((bearing - towards).abs() < 1e-9, "{bearing} vs {towards}");
        }
    }

    /// A measured profile whose levels all blow from one direction is planar, and the 3-D
    /// march on it agrees with the planar one (the pieces and their switches included).
    #[test]
    fn a_profile_of_one_direction_is_planar() {
        let m = model(|c| {
            table(
                c,
                &[
                    (0.0, 2.0, 200.0),
                    (150.0, 9.0, 200.0),
                    (600.0, 4.0, 200.0),
                    (2000.0, 12.0, 200.0),
                ],
            );
            c.numerics.ode_relative_tolerance = 1e-12;
        });
        assert!(!m.tether_wind.turns());
        let planar = grounded(crate::tether::march_continuous(&m, 700.0, 0.0).unwrap());
        let spatial = grounded(march_continuous(&m, 700.0, 0.0, 0.0).unwrap());
        assert_same(&planar, &spatial, 1e-9);
        assert!((planar.bearing_deg() - 20.0).abs() < 1e-9);
    }

    /// Exact symmetries of the equations: a wind rotated by α everywhere rotates the tether
    /// by α; a mirrored wind (east ↔ west) mirrors it. H, L and the tensions do not change.
    #[test]
    fn a_rotated_or_mirrored_turning_wind_rotates_or_mirrors_the_tether() {
        let at = |direction: f64, veer: f64| {
            let m = model(|c| {
                c.wind.direction_deg = direction;
                c.wind.veer_deg_per_km = veer;
                c.numerics.ode_relative_tolerance = 1e-12;
            });
            assert!(m.tether_wind.turns());
            grounded(crate::tether::march_continuous(&m, 800.0, 0.0).unwrap())
        };
        let base = at(270.0, 60.0);
        // veering from the west towards the north-west, the wind aloft blows to the south-east
        assert!(
            base.north_m < -1.0,
            "a veer moves the balloon south of east: {}",
            base.north_m
        );
        let alpha: f64 = 75.0;
        let rotated = at((270.0 + alpha) % 360.0, 60.0);
        let (s, c) = alpha.to_radians().sin_cos();
        // clockwise by α: (e, n) → (e cos α − n sin α, e sin α + n cos α) with bearing + α
        let expect = (
            base.east_m * c + base.north_m * s,
            -base.east_m * s + base.north_m * c,
        );
        assert_relative_eq!(
            rotated.released_length_m,
            base.released_length_m,
            max_relative = 1e-9
        );
        assert_relative_eq!(
            rotated.tension_ground_n,
            base.tension_ground_n,
            max_relative = 1e-9
        );
        assert!((rotated.east_m - expect.0).abs() < 1e-9 * base.drift_m);
        assert!((rotated.north_m - expect.1).abs() < 1e-9 * base.drift_m);
        assert!((rotated.bearing_deg() - (base.bearing_deg() + alpha)).abs() < 1e-7);
        let mirrored = at(90.0, -60.0);
        assert_relative_eq!(
            mirrored.released_length_m,
            base.released_length_m,
            max_relative = 1e-12
        );
        assert!((mirrored.east_m + base.east_m).abs() < 1e-9 * base.drift_m);
        assert!((mirrored.north_m - base.north_m).abs() < 1e-9 * base.drift_m);
    }

    /// An independent, fixed-step RK4 of the vector equations, with the normal component
    /// written as (t × w) × t: the tether from centre height `h`, ending where it crosses the
    /// ground (linear in the last step). Returns (L, east, north, T_ground).
    fn rk4(m: &Model, h: f64, ds: f64) -> (f64, f64, f64, f64) {
        let b = m.balloon_at(h).unwrap();
        let air = (b.air.density_kg_per_m3, b.air.viscosity_pa_s);
        let [de, dn] = m.balloon_wind.downwind_at(h);
        let f = b.forces;
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let d = m.config.tether.diameter_m;
        let ea = m.axial_stiffness_n;
        let rhs = |y: &[f64; 6]| -> [f64; 6] {
            let t = (y[0] * y[0] + y[1] * y[1] + y[2] * y[2]).sqrt();
            let dir = [-y[0] / t, -y[1] / t, -y[2] / t];
            let stretch = 1.0 + t / ea;
            let [u, v] = m.tether_wind.velocity_m_per_s(y[5]);
            let wn = cross(cross(dir, [u, v, 0.0]), dir);
            let vn = (wn[0] * wn[0] + wn[1] * wn[1] + wn[2] * wn[2]).sqrt();
            let q = if vn > 0.0 {
                m.tether_drag_of_normal_speed_n(None, y[5], vn, d / stretch.sqrt(), stretch, air)
                    / vn
            } else {
                0.0
            };
            [
                q * wn[0],
                q * wn[1],
                q * wn[2] - m.tether_weight_n_per_m,
                stretch * dir[0],
                stretch * dir[1],
                stretch * dir[2],
            ]
        };
        let mut y = [
            f.drag_n * de,
            f.drag_n * dn,
            f.net_lift_n,
            0.0,
            0.0,
            h - 0.5 * m.diameter_m(),
        ];
        let mut s = 0.0;
        loop {
            let step = |y: &[f64; 6], k: &[f64; 6], a: f64| {
                let mut o = *y;
                for i in 0..6 {
                    o[i] += a * k[i];
                }
                o
            };
            let k1 = rhs(&y);
            let k2 = rhs(&step(&y, &k1, 0.5 * ds));
            let k3 = rhs(&step(&y, &k2, 0.5 * ds));
            let k4 = rhs(&step(&y, &k3, ds));
            let mut next = y;
            for i in 0..6 {
                next[i] += ds / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if next[5] <= 0.0 {
                let w = y[5] / (y[5] - next[5]);
                let at = |i: usize| y[i] + w * (next[i] - y[i]);
                let tg = (at(0).powi(2) + at(1).powi(2) + at(2).powi(2)).sqrt();
                return (s + w * ds, -at(3), -at(4), tg);
            }
            y = next;
            s += ds;
            assert!(s < 1e5, "the RK4 tether never reached the ground");
        }
    }

    /// Three profiles shaped like real soundings (written for this test, not measured): a
    /// boundary layer veering 40° to its top, a low-level jet backing above it, and light air
    /// swinging through 180° below 1.5 km.
    fn shaped_profiles() -> [Vec<(f64, f64, f64)>; 3] {
        [
            vec![
                (0.0, 3.0, 250.0),
                (100.0, 6.0, 262.0),
                (400.0, 8.5, 278.0),
                (900.0, 10.0, 290.0),
                (3000.0, 14.0, 295.0),
            ],
            vec![
                (0.0, 2.0, 170.0),
                (150.0, 9.0, 190.0),
                (400.0, 15.0, 200.0),
                (800.0, 8.0, 160.0),
                (2000.0, 6.0, 120.0),
            ],
            vec![
                (0.0, 1.0, 55.0),
                (200.0, 6.0, 137.0),
                (560.0, 4.6, 230.0),
                (870.0, 4.6, 350.0),
                (1200.0, 4.6, 80.0),
                (1800.0, 3.0, 205.0),
            ],
        ]
    }

    #[test]
    fn the_3d_march_agrees_with_an_independent_rk4_on_turning_profiles() {
        for levels in shaped_profiles() {
            let m = model(|c| table(c, &levels));
            assert!(m.tether_wind.turns());
            for h in [300.0, 600.0] {
                let s = grounded(crate::tether::march_continuous(&m, h, 0.0).unwrap());
                let (l, e, n, tg) = rk4(&m, h, 0.05);
                assert_relative_eq!(s.released_length_m, l, max_relative = 2e-6);
                assert_relative_eq!(s.tension_ground_n, tg, max_relative = 2e-6);
                let miss = ((s.east_m - e).powi(2) + (s.north_m - n).powi(2)).sqrt();
                assert!(miss < 2e-6 * l, "{levels:?} at {h} m: misses by {miss} m");
            }
        }
    }

    /// The segment march converges to the continuum at first order in K in three dimensions,
    /// as it does in the plane: the tether's point 600 m below the balloon (away from the
    /// stop rule, whose whole last segment and ground threshold ε add an error of their own).
    #[test]
    fn the_3d_segment_march_converges_to_the_continuum_at_first_order() {
        let levels = &shaped_profiles()[2];
        let offset = |s: &TetherSolution, at_m: f64| {
            let n = s
                .nodes
                .iter()
                .find(|n| (n.arc_length_m - at_m).abs() < 1e-6)
                .expect("a node at the arc length");
            [n.east_m - s.east_m, n.north_m - s.north_m, n.altitude_m]
        };
        let m = model(|c| table(c, levels));
        let exact = grounded(crate::tether::march_continuous(&m, 900.0, 100.0).unwrap());
        let reference = offset(&exact, 600.0);
        let miss = |k: f64| {
            let mk = model(|c| {
                table(c, levels);
                c.numerics.segment_length_m = k;
            });
            let s = grounded(march_segments(&mk, 900.0, true).unwrap());
            let p = offset(&s, 600.0);
            ((p[0] - reference[0]).powi(2)
                + (p[1] - reference[1]).powi(2)
                + (p[2] - reference[2]).powi(2))
            .sqrt()
        };
        let errors: Vec<f64> = [1.6, 0.8, 0.4, 0.2, 0.1].into_iter().map(miss).collect();
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!((0.9..1.1).contains(&order), "{errors:?}: order {order}");
        }
    }

    /// A wind that reverses (from the west below 300 m, from the east above 400 m, u linear
    /// between) keeps the tether in the east–west plane, which the speed-only planar model
    /// cannot express (its wind has no sign); the independent fixed-step RK4 of the 3-D
    /// equations (`rk4` above) gives the same tether.
    #[test]
    fn a_reversing_wind_stays_in_its_plane_and_matches_the_fixed_step_integration() {
        let m = model(|c| {
            table(
                c,
                &[
                    (0.0, 4.0, 270.0),
                    (300.0, 6.0, 270.0),
                    (400.0, 6.0, 90.0),
                    (3000.0, 6.0, 90.0),
                ],
            )
        });
        let s = grounded(crate::tether::march_continuous(&m, 700.0, 0.0).unwrap());
        assert!(s.north_m.abs() < 1e-9 * s.drift_m.max(1.0), "{}", s.north_m);
        // the balloon flies in the easterly above: west of its anchor
        assert!(s.east_m < 0.0, "{}", s.east_m);
        let (l, e, _, tg) = rk4(&m, 700.0, 0.05);
        assert_relative_eq!(s.released_length_m, l, max_relative = 2e-6);
        assert_relative_eq!(s.east_m, e, max_relative = 2e-6);
        assert_relative_eq!(s.tension_ground_n, tg, max_relative = 2e-6);
    }
}

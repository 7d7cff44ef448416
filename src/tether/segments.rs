//! The tether below a balloon at a given altitude: the segment method of the paper
//! (Eqs 14–25, Algorithm 1) and the result types shared with the continuous method
//! ([`crate::tether::continuum`]).
//!
//! Frame: h up from the ground anchor, x downwind, unstretched arc length s measured from the
//! balloon attachment point (at H − D/2) down to the anchor. θ is the tether's angle from the
//! vertical, tension components F_x = T sin θ (horizontal) and F_z = T cos θ (vertical, the
//! part of the tether's pull that holds the balloon down).
//!
//! Segment method, for segment i with tension T_i and angle θ_i at its upper node:
//! 1. elongation from the upper-node tension ΔL_i = T_i K/(E A) (Eq 20), stretched length
//!    ℓ_i = K + ΔL_i;
//! 2. centre height h_i = h_upper − ½ ℓ_i cos θ_i (Eq 23);
//! 3. deformed diameter d_i = d √(K/ℓ_i) (volume conservation, Eq 19);
//! 4. normal drag D_n = ½ ρ v(h_i)² cos²θ_i d_i ℓ_i C_dn(Re_i), Re_i = ρ v cos θ_i d_i/μ
//!    (Eqs 18, 21, 22), with ρ, μ at the balloon or at h_i as the profile says; tangential
//!    drag neglected (as the paper does);
//! 5. force balance (Eq 15 without D_τ): F_x' = F_x + D_n cos θ_i,
//!    F_z' = F_z − ρ_tet A K g − D_n sin θ_i. F_z' ≤ 0 means the tether would have to lie on
//!    the ground: the altitude is infeasible;
//! 6. accumulate X += ℓ_i sin θ_i (Eq 25), h_lower = h_upper − ℓ_i cos θ_i.
//!
//! Stop: HATASIM stops when the lower node is at or below ε (whole segments, so L = nK
//! overshoots the ground by up to one segment); the printed Eq 24 stops when the segment
//! centre is below ε.

use crate::config::StopRule;
use crate::error::Result;
use crate::model::Model;
use crate::tether::types::{
    norm, to_anchor_frame, Infeasible, March, Method, Node, StopCheck, TetherSolution,
};

/// [`crate::tether::march_segments`] in the vertical plane of a wind that does not turn (drift
/// downwind).
pub(crate) fn march_planar_segments(
    model: &Model,
    altitude_m: f64,
    record_nodes: bool,
) -> Result<March> {
    let b = model.balloon_at(altitude_m)?;
    let f = b.forces;
    if f.net_lift_n <= 0.0 {
        return Ok(March::Infeasible(Infeasible::NoNetLift {
            net_lift_n: f.net_lift_n,
        }));
    }
    let k = model.config.numerics.segment_length_m;
    let ea = model.axial_stiffness_n;
    let d = model.config.tether.diameter_m;
    let seg_weight = model.tether_weight_n_per_m * k;
    let rule = model.options.stop_rule;
    let mut stop_check = StopCheck::new(
        rule,
        model.config.numerics.ground_tolerance_m,
        altitude_m - 0.5 * model.diameter_m(),
    );
    let balloon_air = (b.air.density_kg_per_m3, b.air.viscosity_pa_s);
    let top = altitude_m - 0.5 * model.diameter_m();

    let (mut fx, mut fz) = (f.drag_n, f.net_lift_n);
    let mut t = f.tension_n;
    let (mut x, mut z, mut deformed) = (0.0, top, 0.0);
    let mut n = 0usize;
    let mut tmax = t;
    let mut nodes = Vec::new();
    if record_nodes {
        nodes.push(Node {
            arc_length_m: 0.0,
            drift_m: 0.0,
            east_m: 0.0,
            north_m: 0.0,
            altitude_m: top,
            tension_n: t,
            angle_rad: f.angle_rad,
        });
    }
    let continuous_fraction;
    // whole blocks of segments between two cancellation checks: the check stays out of the
    // inner loop (inside it, it cost 4 % of a march)
    'march: loop {
        for _ in 0..crate::cancel::MARCH_CHECK_EVERY {
            let (s, c) = (fx / t, fz / t);
            let ell = k * (1.0 + t / ea);
            let h_mid = z - 0.5 * ell * c;
            let di = d * (k / ell).sqrt();
            let dn = model.tether_normal_drag_n(h_mid, c, di, ell, balloon_air);
            fx += dn * c;
            fz -= seg_weight + dn * s;
            x += ell * s;
            let z_upper = z;
            z -= ell * c;
            deformed += ell;
            n += 1;
            if fz <= 0.0 {
                return Ok(March::Infeasible(Infeasible::TetherOnGround {
                    height_m: z_upper.max(0.0),
                    arc_length_m: n as f64 * k,
                    drift_m: x,
                    horizontal_force_n: fx,
                }));
            }
            t = norm(fx, fz);
            tmax = tmax.max(t);
            if record_nodes {
                nodes.push(Node {
                    arc_length_m: n as f64 * k,
                    drift_m: x,
                    east_m: 0.0,
                    north_m: 0.0,
                    altitude_m: z,
                    tension_n: t,
                    angle_rad: fx.atan2(fz),
                });
            }
            let stop = match rule {
                StopRule::LowerNode => z,
                StopRule::SegmentCentre => h_mid,
            };
            if let Some(fraction) = stop_check.reached(stop) {
                continuous_fraction = fraction;
                break 'march;
            }
        }
        crate::cancel::check()?;
    }
    let released = n as f64 * k;
    to_anchor_frame(&mut nodes, x);
    // Eq 26. F_z fell by seg_weight = K w plus a non-negative drag term per segment and is
    // still > 0 here, so the margin (≥ F_z) is too: the check cannot fail after a march that
    // reached the ground, and is kept as the paper writes it (no test can reach it).
    let margin = f.net_lift_n - released * model.tether_weight_n_per_m;
    if margin <= 0.0 {
        return Ok(March::Infeasible(Infeasible::Overweight {
            margin_n: margin,
        }));
    }
    Ok(March::Grounded(TetherSolution {
        method: Method::Segments,
        altitude_m,
        released_length_m: released,
        continuous_length_m: (n as f64 - 1.0 + continuous_fraction) * k,
        deformed_length_m: deformed,
        drift_m: x,
        east_m: 0.0,
        north_m: 0.0,
        ground_direction: [1.0, 0.0],
        tension_top_n: f.tension_n,
        angle_top_rad: f.angle_rad,
        tension_ground_n: t,
        angle_ground_rad: fx.atan2(fz),
        vertical_force_ground_n: fz,
        tension_max_n: tmax,
        net_lift_n: f.net_lift_n,
        balloon_drag_n: f.drag_n,
        balloon_lift_n: f.lift_n,
        trim_alpha_deg: f.trim_alpha_deg,
        evaluations: n,
        nodes,
        other_equilibria: false,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::tether::march_segments;
    use approx::assert_relative_eq;

    fn model(f: impl FnOnce(&mut Config)) -> Model {
        let mut c = Config::default();
        f(&mut c);
        Model::new(&c).unwrap()
    }

    #[test]
    fn no_wind_hangs_vertical_with_linear_tension() {
        let m = model(|c| c.wind.reference_speed_m_per_s = 0.0);
        let s = march_segments(&m, 500.0, true).unwrap().grounded().unwrap();
        assert_eq!(s.drift_m, 0.0);
        let w = m.tether_weight_n_per_m;
        for node in &s.nodes {
            // tension falls by w per unstretched metre
            assert_relative_eq!(
                node.tension_n,
                s.tension_top_n - w * node.arc_length_m,
                max_relative = 1e-12
            );
            assert_eq!(node.angle_rad, 0.0);
        }
        // L = H − D/2 up to the elongation and the whole last segment
        let top = 500.0 - 2.5;
        let stretch: f64 = s.deformed_length_m - s.released_length_m;
        assert!(
            s.released_length_m >= top - stretch - 1e-9
                && s.released_length_m <= top - stretch + 0.1 + 1e-9
        );
        assert_relative_eq!(s.deformed_length_m, top, epsilon = 0.1);
    }

    #[test]
    fn hatasim_stop_puts_the_last_node_at_most_one_segment_below_ground() {
        let m = model(|_| {});
        let s = march_segments(&m, 863.5, true).unwrap().grounded().unwrap();
        let last = s.nodes.last().unwrap();
        assert!(
            last.altitude_m <= 0.001 && last.altitude_m > -0.1,
            "{}",
            last.altitude_m
        );
        let above = s.nodes[s.nodes.len() - 2].altitude_m;
        assert!(above > 0.001);
        assert_relative_eq!(
            s.released_length_m,
            (s.nodes.len() - 1) as f64 * 0.1,
            max_relative = 1e-12
        );
        assert!(
            s.continuous_length_m <= s.released_length_m
                && s.continuous_length_m > s.released_length_m - 0.1
        );
    }

    #[test]
    fn tension_increases_towards_the_balloon() {
        let m = model(|_| {});
        let s = march_segments(&m, 1000.0, true)
            .unwrap()
            .grounded()
            .unwrap();
        for pair in s.nodes.windows(2) {
            assert!(pair[0].tension_n > pair[1].tension_n);
        }
    }

    #[test]
    fn above_the_maximum_altitude_the_tether_lies_on_the_ground() {
        let m = model(|_| {});
        match march_segments(&m, 1053.0, false).unwrap() {
            March::Infeasible(Infeasible::TetherOnGround { arc_length_m, .. }) => {
                assert!(arc_length_m > 1600.0)
            }
            other => panic!("{other:?}"),
        }
    }
}

//! The tether below a balloon at a given altitude: the segment method of the paper
//! (Eqs 14–25, Algorithm 1) and the result types shared with the continuous method
//! ([`crate::continuum`]).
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

use serde::Serialize;

use crate::config::StopRule;
use crate::error::Result;
use crate::model::Model;

/// How the tether equations are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The continuum (K → 0) ODE, adaptive Dormand–Prince ([`crate::continuum`]).
    #[default]
    Continuous,
    /// The paper's segment march with segment length K.
    Segments,
}

impl Method {
    /// Name used on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Method::Continuous => "continuous",
            Method::Segments => "segments",
        }
    }
}

/// One point of the tether.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Node {
    /// Unstretched arc length from the balloon attachment point [m].
    pub arc_length_m: f64,
    /// Horizontal position downwind of the anchor [m] (the attachment point is at X); in a
    /// wind that turns, the horizontal distance from the anchor.
    pub drift_m: f64,
    /// Position east of the anchor [m].
    pub east_m: f64,
    /// Position north of the anchor [m].
    pub north_m: f64,
    /// Height above ground [m].
    pub altitude_m: f64,
    /// Tension [N].
    pub tension_n: f64,
    /// Angle from the vertical [rad].
    pub angle_rad: f64,
}

/// A tether that reaches the ground with the balloon at `altitude_m`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TetherSolution {
    /// Method that produced it.
    pub method: Method,
    /// Balloon centre height H above ground [m].
    pub altitude_m: f64,
    /// Released (unstretched) tether length L (Eq 25; nK for segments) [m].
    pub released_length_m: f64,
    /// Released length as a continuous function of H (segments: interpolated inside the last
    /// segment to where the stop rule is met exactly; continuous: = L) [m].
    pub continuous_length_m: f64,
    /// Deformed (stretched) length [m].
    pub deformed_length_m: f64,
    /// Horizontal drift X of the balloon: anchor to attachment point (Eq 25), the horizontal
    /// distance in a wind that turns [m].
    pub drift_m: f64,
    /// The attachment point east of the anchor [m].
    pub east_m: f64,
    /// The attachment point north of the anchor [m].
    pub north_m: f64,
    /// The unit vector (east, north) of the tether's horizontal force at the anchor: where
    /// tether paid out beyond the maximum length lies on the ground, from the touchdown point
    /// away from the anchor's side (the wind's direction in a wind that does not turn).
    #[serde(skip)]
    pub ground_direction: [f64; 2],
    /// Tension at the balloon, Eq 8 [N].
    pub tension_top_n: f64,
    /// Tether angle at the balloon [rad].
    pub angle_top_rad: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Tether angle at the anchor [rad].
    pub angle_ground_rad: f64,
    /// Vertical tension component at the anchor; → 0 at the maximum altitude [N].
    pub vertical_force_ground_n: f64,
    /// Largest tension along the tether [N].
    pub tension_max_n: f64,
    /// Balloon net lift F_B − W_bal [N].
    pub net_lift_n: f64,
    /// Balloon drag F_D [N].
    pub balloon_drag_n: f64,
    /// A lifting body's aerodynamic lift (0 for the sphere) [N].
    pub balloon_lift_n: f64,
    /// A lifting body's trim angle of attack; `None` for the sphere [deg].
    pub trim_alpha_deg: Option<f64>,
    /// Segment or right-hand-side evaluations spent.
    pub evaluations: usize,
    /// The tether shape, top to bottom (empty unless asked for), in the anchor frame.
    pub nodes: Vec<Node>,
    /// Whether other equilibria exist at this released length: a jet in a measured profile
    /// can fold the ascent path (L not increasing with H), and this one is then the branch
    /// that paying out tether from the ground reaches ([`crate::ascent::at_length`]). Set only
    /// by a lookup at a length; a march knows nothing of the path.
    #[serde(skip_serializing_if = "is_false")]
    pub other_equilibria: bool,
}

fn is_false(b: &bool) -> bool {
    !*b
}

impl TetherSolution {
    /// A planar solution placed on the ground: its drift (and its nodes') along the unit
    /// vector `downwind` (east, north), the direction of a wind that does not turn.
    pub(crate) fn placed_along(mut self, downwind: [f64; 2]) -> Self {
        self.east_m = self.drift_m * downwind[0];
        self.north_m = self.drift_m * downwind[1];
        self.ground_direction = downwind;
        for n in &mut self.nodes {
            n.east_m = n.drift_m * downwind[0];
            n.north_m = n.drift_m * downwind[1];
        }
        self
    }

    /// The bearing from the anchor to the balloon, clockwise from north [deg, within [0, 360)].
    pub fn bearing_deg(&self) -> f64 {
        crate::atmosphere::bearing_deg(self.east_m, self.north_m)
    }
}

impl March {
    /// A planar march's solution placed along `downwind` ([`TetherSolution::placed_along`]).
    pub(crate) fn placed_along(self, downwind: [f64; 2]) -> Self {
        match self {
            March::Grounded(s) => March::Grounded(s.placed_along(downwind)),
            other => other,
        }
    }
}

/// The segment march's stop rule (HATASIM: the lower node at or below ε; the printed Eq 24:
/// the segment centre below ε) and where inside the last segment it was met exactly, for the
/// continuous length.
pub(crate) struct StopCheck {
    rule: StopRule,
    eps: f64,
    /// The stop quantity before the current segment.
    prev: f64,
}

impl StopCheck {
    /// The check of a march from the attachment point at height `top`.
    pub(crate) fn new(rule: StopRule, eps: f64, top: f64) -> Self {
        Self {
            rule,
            eps,
            prev: top,
        }
    }

    /// After a segment whose stop quantity (lower node or centre height) is `stop`: the
    /// fraction of it at which the rule is met exactly, if the march stops here.
    pub(crate) fn reached(&mut self, stop: f64) -> Option<f64> {
        let eps = self.eps;
        if stop <= eps && (self.rule == StopRule::LowerNode || stop < eps) {
            let span = self.prev - stop;
            return Some(if span > 0.0 {
                ((self.prev - eps) / span).clamp(0.0, 1.0)
            } else {
                1.0
            });
        }
        self.prev = stop;
        None
    }
}

/// Nodes are accumulated as the offset from the attachment point towards the anchor; turn
/// that into positions downwind of the anchor.
pub(crate) fn to_anchor_frame(nodes: &mut [Node], drift_m: f64) {
    for n in nodes {
        n.drift_m = drift_m - n.drift_m;
    }
}

/// Why no tether reaches the ground at this altitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Infeasible {
    /// F_B ≤ W_bal: the balloon sinks.
    NoNetLift {
        /// F_B − W_bal [N].
        net_lift_n: f64,
    },
    /// The vertical force reached zero above the ground: the rest would lie on the ground.
    TetherOnGround {
        /// Where F_z reached zero [m above ground].
        height_m: f64,
        /// Unstretched length deployed there [m].
        arc_length_m: f64,
        /// Drift of that point from the balloon attachment [m].
        drift_m: f64,
        /// Horizontal tension component there [N].
        horizontal_force_n: f64,
    },
    /// Eq 26: buoyancy no longer carries balloon + deployed tether.
    Overweight {
        /// F_B − W_bal − W_tet [N].
        margin_n: f64,
    },
}

impl std::fmt::Display for Infeasible {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Infeasible::NoNetLift { net_lift_n } => {
                write!(f, "the balloon has no net lift ({net_lift_n:.1} N)")
            }
            Infeasible::TetherOnGround {
                height_m,
                arc_length_m,
                ..
            } => write!(
                f,
                "the tether's vertical force vanished {} above the ground, {arc_length_m:.1} m \
                 of tether below the balloon",
                if height_m < 0.001 {
                    "less than 1 mm".to_owned()
                } else {
                    format!("{height_m:.3} m")
                }
            ),
            Infeasible::Overweight { margin_n } => write!(
                f,
                "the buoyancy does not carry balloon and tether ({margin_n:.1} N short)"
            ),
        }
    }
}

/// Outcome of one march.
#[derive(Debug, Clone, PartialEq)]
pub enum March {
    /// The tether reached the ground.
    Grounded(TetherSolution),
    /// No equilibrium at this altitude.
    Infeasible(Infeasible),
}

impl March {
    /// The solution, if the tether reached the ground.
    pub fn grounded(self) -> Option<TetherSolution> {
        match self {
            March::Grounded(s) => Some(s),
            March::Infeasible(_) => None,
        }
    }
}

/// √(a² + b²) for the tension from its components: forces here are far from overflow, and
/// glibc's `hypot` (overflow-safe) costs a quarter of a march.
#[inline]
pub(crate) fn norm(a: f64, b: f64) -> f64 {
    (a * a + b * b).sqrt()
}

/// March the paper's segments from the balloon at centre height `altitude_m` to the ground.
///
/// # Errors
/// [`crate::Error::AltitudeOutOfRange`] when the balloon is outside the troposphere.
pub fn march_segments(model: &Model, altitude_m: f64, record_nodes: bool) -> Result<March> {
    if model.tether_wind.turns() {
        return crate::turning::march_segments(model, altitude_m, record_nodes);
    }
    Ok(march_planar_segments(model, altitude_m, record_nodes)?
        .placed_along(model.tether_wind.planar_downwind()))
}

/// [`march_segments`] in the vertical plane of a wind that does not turn (drift downwind).
fn march_planar_segments(model: &Model, altitude_m: f64, record_nodes: bool) -> Result<March> {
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

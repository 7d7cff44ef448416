//! The results every tether march shares: the method, the nodes, a solution, why an altitude
//! is infeasible, and a march's outcome.

use serde::Serialize;

use crate::config::StopRule;

/// How the tether equations are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The continuum (K → 0) ODE, adaptive Dormand–Prince ([`crate::tether::continuum`]).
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

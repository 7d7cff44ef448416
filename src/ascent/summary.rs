//! The equilibrium at one released length as `aerostat profile` reports it (and the Python
//! API returns it): a summary of the design there and the tether's node table.

use serde::Serialize;

use crate::config::{Config, WindRecord};
use crate::model::Model;
use crate::tether::{Method, TetherSolution};

/// Summary of a profile (the JSON `summary`; Eqs 14–25 at one length, stress and safety factor
/// from the largest tension).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileSummary {
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// Released (unstretched) tether length L [m].
    pub tether_length_m: f64,
    /// Balloon centre height H above ground [m].
    pub altitude_m: f64,
    /// Drift X: the balloon's horizontal distance from the anchor [m].
    pub drift_m: f64,
    /// The balloon east of the anchor [m].
    pub east_m: f64,
    /// The balloon north of the anchor [m].
    pub north_m: f64,
    /// The bearing from the anchor to the balloon, clockwise from north [deg, within [0, 360)].
    pub bearing_deg: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Tether angle from the vertical at the balloon [rad].
    pub angle_top_rad: f64,
    /// Tether angle from the vertical at the anchor [rad].
    pub angle_ground_rad: f64,
    /// Largest tether stress [Pa].
    pub stress_max_pa: f64,
    /// Failure strength over the largest stress [-].
    pub safety_factor: f64,
    /// Deformed tether length [m].
    pub deformed_length_m: f64,
    /// Buoyancy minus weights of the balloon, plus a lifting body's lift [N].
    pub net_lift_n: f64,
    /// Drag on the balloon [N].
    pub balloon_drag_n: f64,
    /// A lifting body's trim angle of attack to the wind [deg] (absent for the sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_alpha_deg: Option<f64>,
    /// A lifting body's pitch attitude, its reference axis above the horizontal [deg]: the
    /// trim angle in the model's horizontal wind (absent for the sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_deg: Option<f64>,
    /// A lifting body's aerodynamic lift, included in `net_lift_n` [N] (absent for the
    /// sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lift_n: Option<f64>,
    /// A lifting body's table (absent for the sphere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub body: Option<crate::body::BodyRecord>,
    /// The tether solver.
    pub method: Method,
    /// The model: `hatasim` or `paper`, and the switches that differ from it
    /// ([`crate::config::ModelOptions::label`]).
    pub model: String,
    /// The measured wind profile, when the wind is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<WindRecord>,
    /// Other equilibria exist at this length (a jet folds the ascent path); this is the one
    /// reached by paying out tether from the ground. Absent when false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub multiple_equilibria: bool,
}

/// One tether node of a profile (the CSV/JSON `nodes` row).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NodeRow {
    /// Unstretched arc length s from the balloon [m].
    pub arc_length_m: f64,
    /// Horizontal position x: distance from the anchor [m].
    pub drift_m: f64,
    /// Position east of the anchor [m].
    pub east_m: f64,
    /// Position north of the anchor [m].
    pub north_m: f64,
    /// Height h above ground [m].
    pub altitude_m: f64,
    /// Tension T [N].
    pub tension_n: f64,
    /// Angle from the vertical θ [rad].
    pub angle_rad: f64,
    /// Stress T / A_tet [Pa].
    pub stress_pa: f64,
}

impl ProfileSummary {
    /// The summary of `solution`, an equilibrium of `model` (built from `config`) by `method`.
    pub fn new(config: &Config, model: &Model, method: Method, solution: &TetherSolution) -> Self {
        let d = model.design(solution);
        Self {
            diameter_m: d.diameter_m,
            tether_length_m: d.tether_length_m,
            altitude_m: d.altitude_m,
            drift_m: d.drift_m,
            east_m: d.east_m,
            north_m: d.north_m,
            bearing_deg: solution.bearing_deg(),
            tension_top_n: d.tension_top_n,
            tension_ground_n: d.tension_ground_n,
            angle_top_rad: d.angle_top_rad,
            angle_ground_rad: d.angle_ground_rad,
            stress_max_pa: d.stress_max_pa,
            safety_factor: d.safety_factor,
            deformed_length_m: d.deformed_length_m,
            net_lift_n: d.net_lift_n,
            balloon_drag_n: d.balloon_drag_n,
            trim_alpha_deg: solution.trim_alpha_deg,
            pitch_deg: solution.trim_alpha_deg,
            lift_n: solution.trim_alpha_deg.map(|_| solution.balloon_lift_n),
            body: config.body.record(),
            method,
            model: model.options.label(),
            wind_profile: config.wind.record(),
            multiple_equilibria: solution.other_equilibria,
        }
    }
}

/// A profile as `aerostat profile --json` prints it: the summary and the node table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileDoc {
    /// The design at this length.
    pub summary: ProfileSummary,
    /// The tether's nodes, from the balloon down to the anchor.
    pub nodes: Vec<NodeRow>,
}

impl ProfileDoc {
    /// The document of `solution`, an equilibrium of `model` (built from `config`) by `method`.
    pub fn new(config: &Config, model: &Model, method: Method, solution: &TetherSolution) -> Self {
        Self {
            summary: ProfileSummary::new(config, model, method, solution),
            nodes: node_rows(model, solution),
        }
    }
}

/// The node table of `solution`, with each node's stress.
pub fn node_rows(model: &Model, solution: &TetherSolution) -> Vec<NodeRow> {
    solution
        .nodes
        .iter()
        .map(|n| NodeRow {
            arc_length_m: n.arc_length_m,
            drift_m: n.drift_m,
            east_m: n.east_m,
            north_m: n.north_m,
            altitude_m: n.altitude_m,
            tension_n: n.tension_n,
            angle_rad: n.angle_rad,
            stress_pa: model.stress_pa(n.tension_n),
        })
        .collect()
}

//! A design's wind envelope: one balloon (D) on one released length (L) across a range of
//! reference wind speeds — its altitude, drift, tensions and stress at each, and the worst of
//! each over the speeds.
//!
//! A wind speed here is always the reference speed at `wind.reference_height_m` (see
//! [`crate::config::Wind::at_reference_speed`]: the power law's v_ref, or a measured profile
//! scaled to it). At each speed the balloon's reach (H_max, L_max) is found first; where
//! L ≤ L_max the tether hangs free (status `free`, the equilibrium at L), beyond it the
//! balloon is **grounded** ([`crate::ascent::grounded_at`]: at H_max, the rest of the tether
//! on the ground).

use rayon::prelude::*;
use serde::Serialize;

pub use crate::ascent::Hang;
use crate::ascent::{self, InWind};
use crate::config::{Config, WindRecord};
use crate::design::Design;
use crate::error::{non_negative, Error, Result};
use crate::model::Model;
use crate::tether::TetherSolution;

/// One design in one wind: how it hangs, its state, and the reach of the balloon there.
#[derive(Debug, Clone, PartialEq)]
pub struct WindState {
    /// Reference wind speed [m/s].
    pub wind_speed_m_per_s: f64,
    /// Free or grounded.
    pub hang: Hang,
    /// The state (the modelled grounded state beyond L_max).
    pub solution: TetherSolution,
    /// The design record of the state.
    pub design: Design,
    /// L_max of the balloon in this wind [m].
    pub max_length_m: f64,
    /// H_max of the balloon in this wind [m above ground].
    pub max_altitude_m: f64,
}

/// The design (D = `config.balloon.diameter_m`, L = `length_m`) at reference wind speed
/// `wind_speed_m_per_s`, with the tether's nodes when `node_spacing_m` > 0.
///
/// # Errors
/// [`crate::error::Error::InvalidParameter`] for a bad length or speed, the balloon's own errors
/// (too small to lift itself, tether too heavy), or a solver failure.
pub fn state(
    config: &Config,
    length_m: f64,
    wind_speed_m_per_s: f64,
    node_spacing_m: f64,
) -> Result<WindState> {
    crate::cancel::check()?;
    non_negative("tether_length_m", length_m)?;
    let balloon = InWind::new(config, wind_speed_m_per_s)?;
    let (hang, solution) = balloon.at(length_m, node_spacing_m)?;
    Ok(WindState {
        wind_speed_m_per_s,
        hang,
        design: balloon.model.design(&solution),
        solution,
        max_length_m: balloon.reach.top.max_length_m,
        max_altitude_m: balloon.reach.top.max_altitude_m,
    })
}

/// How the design stands at one wind speed (an envelope row's `status`: the hang's name, or
/// why the speed failed).
#[derive(Debug, Clone, PartialEq)]
pub enum SpeedStatus {
    /// Flown: free or grounded.
    Flown(Hang),
    /// A lifting body without a stable trim at this speed (`no_stable_trim`).
    NoStableTrim,
    /// The speed failed, and why.
    Failed(String),
}

impl SpeedStatus {
    /// The status of a speed that failed with `e`.
    pub fn of_error(e: &Error) -> Self {
        match e {
            Error::NoStableTrim { .. } => SpeedStatus::NoStableTrim,
            other => SpeedStatus::Failed(other.to_string()),
        }
    }

    /// As the outputs write it: `free`, `grounded`, `no_stable_trim`, or the message.
    pub fn text(&self) -> &str {
        match self {
            SpeedStatus::Flown(h) => h.name(),
            SpeedStatus::NoStableTrim => "no_stable_trim",
            SpeedStatus::Failed(why) => why,
        }
    }

    /// Whether the design was not flown at this speed.
    pub fn failed(&self) -> bool {
        !matches!(self, SpeedStatus::Flown(_))
    }
}

impl Serialize for SpeedStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.text())
    }
}

/// One row of an envelope (CSV/JSON): the design's state at one wind speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeRow {
    /// Reference wind speed [m/s].
    pub wind_speed_m_per_s: f64,
    /// `free`, `grounded`, `no_stable_trim`, or why this speed failed.
    pub status: SpeedStatus,
    /// Balloon altitude H [m above ground].
    pub altitude_m: Option<f64>,
    /// Drift X: the balloon's horizontal distance from the anchor [m].
    pub drift_m: Option<f64>,
    /// The balloon east of the anchor [m].
    pub east_m: Option<f64>,
    /// The balloon north of the anchor [m].
    pub north_m: Option<f64>,
    /// Tension at the balloon [N].
    pub tension_top_n: Option<f64>,
    /// Tension at the anchor [N].
    pub tension_ground_n: Option<f64>,
    /// Largest stress along the tether [Pa].
    pub stress_max_pa: Option<f64>,
    /// Failure strength over the largest stress [-].
    pub safety_factor: Option<f64>,
    /// L_max of the balloon at this speed [m].
    pub max_length_m: Option<f64>,
    /// H_max of the balloon at this speed [m above ground].
    pub max_altitude_m: Option<f64>,
    /// Other equilibria exist at this length and speed (a jet folds the ascent path); the
    /// row is the one reached by paying out tether from the ground. Absent from JSON when
    /// false.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub multiple_equilibria: bool,
    /// A lifting body's trim angle of attack [deg]; the column is absent for the sphere, empty
    /// where the speed failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_alpha_deg: Option<Option<f64>>,
    /// A lifting body's aerodynamic lift [N] (as `trim_alpha_deg`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lift_n: Option<Option<f64>>,
    /// A lifting body's aerodynamic drag [N] (as `trim_alpha_deg`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drag_n: Option<Option<f64>>,
}

impl EnvelopeRow {
    /// The row of a state, or of a speed that failed; `body` adds the trim's columns.
    pub fn of(wind_speed_m_per_s: f64, state: &Result<WindState>, body: bool) -> Self {
        let trim = |v: Option<f64>| body.then_some(v);
        match state {
            Ok(s) => Self {
                trim_alpha_deg: trim(s.solution.trim_alpha_deg),
                lift_n: trim(Some(s.solution.balloon_lift_n)),
                drag_n: trim(Some(s.solution.balloon_drag_n)),
                wind_speed_m_per_s,
                status: SpeedStatus::Flown(s.hang),
                altitude_m: Some(s.design.altitude_m),
                drift_m: Some(s.design.drift_m),
                east_m: Some(s.design.east_m),
                north_m: Some(s.design.north_m),
                tension_top_n: Some(s.design.tension_top_n),
                tension_ground_n: Some(s.design.tension_ground_n),
                stress_max_pa: Some(s.design.stress_max_pa),
                safety_factor: Some(s.design.safety_factor),
                max_length_m: Some(s.max_length_m),
                max_altitude_m: Some(s.max_altitude_m),
                multiple_equilibria: s.solution.other_equilibria,
            },
            Err(e) => Self {
                wind_speed_m_per_s,
                status: SpeedStatus::of_error(e),
                altitude_m: None,
                drift_m: None,
                east_m: None,
                north_m: None,
                tension_top_n: None,
                tension_ground_n: None,
                stress_max_pa: None,
                safety_factor: None,
                max_length_m: None,
                max_altitude_m: None,
                multiple_equilibria: false,
                trim_alpha_deg: trim(None),
                lift_n: trim(None),
                drag_n: trim(None),
            },
        }
    }
}

/// An extreme of one quantity over the wind speeds: its value and where.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extreme {
    /// The value (in the quantity's unit).
    pub value: f64,
    /// The reference wind speed where it occurs [m/s].
    pub wind_speed_m_per_s: f64,
}

/// The worst case of each quantity over an envelope's speeds (those that solved).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Worst {
    /// Lowest altitude [m].
    pub min_altitude_m: Extreme,
    /// Highest altitude [m].
    pub max_altitude_m: Extreme,
    /// Smallest drift [m].
    pub min_drift_m: Extreme,
    /// Largest drift [m].
    pub max_drift_m: Extreme,
    /// Largest tension at the balloon [N].
    pub max_tension_top_n: Extreme,
    /// Largest stress [Pa].
    pub max_stress_pa: Extreme,
    /// Smallest safety factor [-].
    pub min_safety_factor: Extreme,
    /// Speeds where the design grounds [m/s] (empty: free at every speed).
    pub grounded_at_m_per_s: Vec<f64>,
    /// Speeds that failed to solve [m/s].
    pub failed_at_m_per_s: Vec<f64>,
}

impl Worst {
    /// The worst case over `states` (None when no speed solved).
    pub fn of(speeds: &[f64], states: &[Result<WindState>]) -> Option<Self> {
        let solved: Vec<&WindState> = states.iter().filter_map(|s| s.as_ref().ok()).collect();
        let pick = |value: fn(&WindState) -> f64, largest: bool| -> Option<Extreme> {
            solved
                .iter()
                .map(|s| Extreme {
                    value: value(s),
                    wind_speed_m_per_s: s.wind_speed_m_per_s,
                })
                .reduce(|a, b| {
                    let better = if largest {
                        b.value > a.value
                    } else {
                        b.value < a.value
                    };
                    if better {
                        b
                    } else {
                        a
                    }
                })
        };
        Some(Self {
            min_altitude_m: pick(|s| s.design.altitude_m, false)?,
            max_altitude_m: pick(|s| s.design.altitude_m, true)?,
            min_drift_m: pick(|s| s.design.drift_m, false)?,
            max_drift_m: pick(|s| s.design.drift_m, true)?,
            max_tension_top_n: pick(|s| s.design.tension_top_n, true)?,
            max_stress_pa: pick(|s| s.design.stress_max_pa, true)?,
            min_safety_factor: pick(|s| s.design.safety_factor, false)?,
            grounded_at_m_per_s: solved
                .iter()
                .filter(|s| s.hang == Hang::Grounded)
                .map(|s| s.wind_speed_m_per_s)
                .collect(),
            failed_at_m_per_s: speeds
                .iter()
                .zip(states)
                .filter(|(_, s)| s.is_err())
                .map(|(&v, _)| v)
                .collect(),
        })
    }
}

/// The design of an envelope (the JSON `design`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeDesign {
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// Released tether length L [m].
    pub tether_length_m: f64,
    /// Height of the reference wind speeds [m above ground].
    pub reference_height_m: f64,
    /// The model: `hatasim` or `paper`, and the switches that differ from it
    /// ([`crate::config::ModelOptions::label`]).
    pub model: String,
    /// The measured wind profile, when the wind is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<WindRecord>,
}

/// An envelope as `aerostat envelope --json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeDoc {
    /// The design.
    pub design: EnvelopeDesign,
    /// One row per wind speed.
    pub rows: Vec<EnvelopeRow>,
    /// Each quantity's worst case over the speeds (None when no speed was solved).
    pub worst: Option<Worst>,
}

impl EnvelopeDoc {
    /// The document of envelope `e`, computed with `config`.
    pub fn of(config: &Config, e: &Envelope) -> Self {
        Self {
            design: EnvelopeDesign::of(config, e),
            rows: e.rows(),
            worst: e.worst(),
        }
    }
}

impl EnvelopeDesign {
    /// The design of envelope `e`, computed with `config`.
    pub fn of(config: &Config, e: &Envelope) -> Self {
        Self {
            diameter_m: e.diameter_m,
            tether_length_m: e.tether_length_m,
            reference_height_m: config.wind.reference_height_m,
            model: config.model.resolve().label(),
            wind_profile: config.wind.record(),
        }
    }
}

/// A design's envelope over wind speeds.
#[derive(Debug, Clone)]
pub struct Envelope {
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// Released tether length L [m].
    pub tether_length_m: f64,
    /// The reference wind speeds, ascending [m/s].
    pub speeds_m_per_s: Vec<f64>,
    /// The state at each speed, or why it failed.
    pub states: Vec<Result<WindState>>,
}

impl Envelope {
    /// Check that at least one speed was solved.
    ///
    /// # Errors
    /// [`Error::NoConvergence`] with the first speed's reason when none was.
    pub fn check_solved(&self) -> Result<()> {
        if self.states.iter().any(|s| s.is_ok()) {
            return Ok(());
        }
        let first = self
            .speeds_m_per_s
            .iter()
            .zip(&self.states)
            .find_map(|(v, s)| s.as_ref().err().map(|e| format!("at {v} m/s: {e}")))
            .unwrap_or_default();
        Err(Error::NoConvergence {
            what: "wind envelope".into(),
            detail: format!("no wind speed could be solved ({first})"),
        })
    }

    /// Rows for output, one per speed.
    pub fn rows(&self) -> Vec<EnvelopeRow> {
        let body = self.states.iter().any(|s| match s {
            Ok(w) => w.solution.trim_alpha_deg.is_some(),
            Err(e) => matches!(e, Error::NoStableTrim { .. }),
        });
        self.speeds_m_per_s
            .iter()
            .zip(&self.states)
            .map(|(&v, s)| EnvelopeRow::of(v, s, body))
            .collect()
    }

    /// The worst case over the speeds that solved.
    pub fn worst(&self) -> Option<Worst> {
        Worst::of(&self.speeds_m_per_s, &self.states)
    }
}

/// The envelope of the design (D = `config.balloon.diameter_m`, L = `length_m`) over
/// `speeds_m_per_s`, the speeds in parallel on the current rayon pool; a speed that fails is
/// a row saying why, not an abort. `node_spacing_m` > 0 keeps each state's nodes.
///
/// # Errors
/// [`crate::error::Error::InvalidParameter`] for a bad config, length or speed list, and the
/// balloon's own errors (it cannot lift itself) — those fail every speed alike.
pub fn envelope(
    config: &Config,
    length_m: f64,
    speeds_m_per_s: &[f64],
    node_spacing_m: f64,
) -> Result<Envelope> {
    config.validate()?;
    non_negative("tether_length_m", length_m)?;
    for &v in speeds_m_per_s {
        non_negative("wind_speed_m_per_s", v)?;
    }
    ascent::check_flies(&Model::new(config)?)?;
    let states = speeds_m_per_s
        .par_iter()
        .map(crate::cancel::carry(|&v| {
            state(config, length_m, v, node_spacing_m)
        }))
        .collect();
    crate::cancel::check()?;
    Ok(Envelope {
        diameter_m: config.balloon.diameter_m,
        tether_length_m: length_m,
        speeds_m_per_s: speeds_m_per_s.to_vec(),
        states,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tether::Method;
    use approx::assert_relative_eq;

    #[test]
    fn the_grounded_state_is_continuous_at_the_maximum_length_and_adds_up() {
        let config = Config::default();
        let balloon = InWind::new(&config, config.wind.reference_speed_m_per_s).unwrap();
        let reach = &balloon.reach;
        let l_max = reach.top.max_length_m;
        let (below_hang, below) = balloon.at(l_max - 1e-6, 0.0).unwrap();
        let (at_hang, at) = balloon.at(l_max + 1e-6, 0.0).unwrap();
        assert_eq!((below_hang, at_hang), (Hang::Free, Hang::Grounded));
        assert_relative_eq!(below.drift_m, at.drift_m, epsilon = 1e-3);
        assert_relative_eq!(below.altitude_m, at.altitude_m, epsilon = 1e-3);
        let (_, far) = balloon.at(l_max + 500.0, 5.0).unwrap();
        assert_relative_eq!(far.released_length_m, l_max + 500.0, epsilon = 1e-9);
        assert_eq!(far.altitude_m, reach.top.max_altitude_m);
        // 500 m on the ground, stretched a little by the horizontal tension
        let laid = far.drift_m - reach.top.drift_at_max_length_m;
        assert!(laid > 500.0 && laid < 500.1, "{laid}");
        let last = far.nodes.last().unwrap();
        assert_eq!((last.drift_m, last.altitude_m), (0.0, 0.0));
        let touchdown = &far.nodes[far.nodes.len() - 2];
        assert_relative_eq!(touchdown.drift_m, laid, epsilon = 0.05);
        assert!(touchdown.altitude_m.abs() < 0.05);
    }

    #[test]
    fn more_wind_pushes_the_balloon_down_and_away() {
        let config = Config::default();
        let e = envelope(&config, 1000.0, &[1.0, 3.0, 6.0], 0.0).unwrap();
        let at = |k: usize| &e.states[k].as_ref().unwrap().design;
        assert!(at(0).altitude_m > at(1).altitude_m && at(1).altitude_m > at(2).altitude_m);
        assert!(at(0).drift_m < at(1).drift_m && at(1).drift_m < at(2).drift_m);
        let w = e.worst().unwrap();
        assert_eq!(w.min_altitude_m.wind_speed_m_per_s, 6.0);
        assert_eq!(w.max_drift_m.wind_speed_m_per_s, 6.0);
        assert!(w.failed_at_m_per_s.is_empty());
        // at the default 3 m/s it is the single-wind profile
        let single = ascent::profile(
            &Model::new(&config).unwrap(),
            Method::Continuous,
            1000.0,
            Default::default(),
            0.0,
        )
        .unwrap();
        assert_eq!(at(1).altitude_m, single.altitude_m);
        assert_eq!(at(1).drift_m, single.drift_m);
    }
}

//! A robust design as `aerostat design --json` reports it (and the Python API returns it): the
//! answer, what binds, every requirement's worst case, and the design's envelope over the range.

use serde::Serialize;

use super::search::{Feasibility, RobustDesign};
use super::Binding;
use crate::config::{Config, WindRecord};
use crate::envelope::{self, EnvelopeRow};

/// Wind speeds of the envelope in a design report.
pub const ENVELOPE_SPEEDS: usize = 21;

/// D and L of an answer.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DesignPoint {
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// Released tether length L [m].
    pub tether_length_m: f64,
}

/// The report of a robust design (the JSON document of `aerostat design`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignDoc {
    /// Feasible or not.
    pub status: Feasibility,
    /// The answer.
    pub design: DesignPoint,
    /// The requirements that bind.
    pub binding: Vec<Binding>,
    /// Every requirement's worst case over the range, smallest margin first.
    pub worst: Vec<Binding>,
    /// The answer at [`ENVELOPE_SPEEDS`] speeds over the range (empty if it cannot be solved).
    pub envelope: Vec<EnvelopeRow>,
    /// The winds the search held the design to [m/s].
    pub winds_m_per_s: Vec<f64>,
    /// The measured wind profile, when the wind is one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<WindRecord>,
}

impl DesignDoc {
    /// The report of `answer`, found with `config`; its envelope at `speeds_m_per_s`.
    pub fn new(config: &Config, answer: &RobustDesign, speeds_m_per_s: &[f64]) -> Self {
        let envelope = envelope::envelope(
            &config.with_diameter_m(answer.diameter_m),
            answer.tether_length_m,
            speeds_m_per_s,
            0.0,
        )
        .map(|e| e.rows())
        .unwrap_or_default();
        Self {
            status: answer.status,
            design: DesignPoint {
                diameter_m: answer.diameter_m,
                tether_length_m: answer.tether_length_m,
            },
            binding: answer.binding(),
            worst: answer.requirements.clone(),
            envelope,
            winds_m_per_s: answer.winds_m_per_s.clone(),
            wind_profile: config.wind.record(),
        }
    }
}

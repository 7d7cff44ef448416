//! Cross-check of one design at one released length by all three tether models: the segment
//! march, the continuous ODE and the finite-element catenary cable (paper §4: the FE model
//! validates the segment method). Shapes are compared at equal unstretched arc length.

use serde::Serialize;

use crate::ascent::{self, Lookup};
use crate::error::{Error, Result};
use crate::fem::{self, FemOptions, FemSolution};
use crate::model::Model;
use crate::tether::Method;
use crate::tether::{Node, TetherSolution};

/// One method's answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodResult {
    /// Balloon altitude [m above ground].
    pub altitude_m: f64,
    /// Drift [m].
    pub drift_m: f64,
    /// Tension at the balloon [N].
    pub tension_top_n: f64,
    /// Tension at the anchor [N].
    pub tension_ground_n: f64,
    /// Released length actually modelled [m] (segments: whole segments).
    pub tether_length_m: f64,
    /// FE only: elements.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub elements: Option<usize>,
    /// FE only: Newton iterations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
    /// FE only: final residual ‖R‖ [N].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_n: Option<f64>,
}

/// Largest gaps between two methods.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gap {
    /// Largest distance between the shapes at equal arc length [m].
    pub shape_m: f64,
    /// Largest tension difference relative to the local tension [%].
    pub tension_percent: f64,
}

/// The three methods side by side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verification {
    /// Released length asked for [m].
    pub tether_length_m: f64,
    /// Each method's answer.
    pub methods: Methods,
    /// Pairwise gaps: fem vs continuous, fem vs segments, segments vs continuous.
    pub gaps: Gaps,
    /// Largest shape gap of all pairs [m].
    pub max_shape_gap_m: f64,
    /// Largest tension gap of all pairs [%].
    pub max_tension_gap_percent: f64,
    /// A measured wind's points (absent for the power law).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_profile: Option<crate::config::WindRecord>,
}

/// Per-method results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Methods {
    /// Segment method.
    pub segments: MethodResult,
    /// Continuous method.
    pub continuous: MethodResult,
    /// Finite elements.
    pub fem: MethodResult,
}

/// Pairwise gaps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gaps {
    /// FE vs continuous.
    pub fem_vs_continuous: Gap,
    /// FE vs segments.
    pub fem_vs_segments: Gap,
    /// Segments vs continuous.
    pub segments_vs_continuous: Gap,
}

/// The full outcome, with the shapes (for plots).
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// Summary.
    pub verification: Verification,
    /// Segment solution with its nodes.
    pub segments: TetherSolution,
    /// Continuous solution with its nodes.
    pub continuous: TetherSolution,
    /// FE solution with its sampled shape.
    pub fem: FemSolution,
}

fn of(s: &TetherSolution) -> MethodResult {
    MethodResult {
        altitude_m: s.altitude_m,
        drift_m: s.drift_m,
        tension_top_n: s.tension_top_n,
        tension_ground_n: s.tension_ground_n,
        tether_length_m: s.released_length_m,
        elements: None,
        iterations: None,
        residual_n: None,
    }
}

/// Linear interpolation of a node table (ascending arc length) at `s`.
fn at(nodes: &[Node], s: f64) -> Option<(f64, f64, f64)> {
    let k = nodes.partition_point(|n| n.arc_length_m < s);
    let (a, b) = match k {
        0 => (nodes.first()?, nodes.get(1)?),
        k if k >= nodes.len() => (nodes.get(nodes.len().checked_sub(2)?)?, nodes.last()?),
        k => (&nodes[k - 1], &nodes[k]),
    };
    let span = b.arc_length_m - a.arc_length_m;
    let t = if span > 0.0 {
        (s - a.arc_length_m) / span
    } else {
        0.0
    };
    let lerp = |p: f64, q: f64| p + t * (q - p);
    Some((
        lerp(a.drift_m, b.drift_m),
        lerp(a.altitude_m, b.altitude_m),
        lerp(a.tension_n, b.tension_n),
    ))
}

/// Gap of `probe` against the reference table `reference`, at the probe's arc lengths within
/// the common length.
fn gap(probe: &[Node], reference: &[Node], length_m: f64) -> Gap {
    let mut g = Gap {
        shape_m: 0.0,
        tension_percent: 0.0,
    };
    for p in probe.iter().filter(|p| p.arc_length_m <= length_m) {
        if let Some((x, z, t)) = at(reference, p.arc_length_m) {
            g.shape_m = g.shape_m.max((p.drift_m - x).hypot(p.altitude_m - z));
            g.tension_percent = g.tension_percent.max(100.0 * (p.tension_n - t).abs() / t);
        }
    }
    g
}

/// The continuous method's tether at released length `length_m` with a node at each of `n`
/// element ends, balloon → anchor: the FE model's start shape (None beyond L_max).
///
/// # Errors
/// As [`ascent::profile`], but for a length beyond L_max.
pub fn start_shape(model: &Model, length_m: f64, n: usize) -> Result<Option<Vec<Node>>> {
    let spacing = length_m / n as f64;
    match ascent::profile(model, Method::Continuous, length_m, Lookup::Root, spacing) {
        Ok(s) => Ok(Some(s.nodes)),
        Err(Error::LengthBeyondMax { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

/// The FE tether at released length `length_m` ([`fem::solve`]) after checking that the
/// balloon flies, started as `options.start` says (from [`start_shape`] for
/// [`fem::Start::Continuous`]).
///
/// # Errors
/// As [`fem::solve`], and [`Error::BalloonTooSmall`] or [`Error::TetherTooHeavy`].
pub fn solve_fem(model: &Model, length_m: f64, options: &FemOptions) -> Result<FemSolution> {
    fem::validate(length_m, options)?;
    ascent::check_flies(model)?;
    let shape = match options.start {
        fem::Start::Continuous => start_shape(model, length_m, options.elements)?,
        fem::Start::Vertical => None,
    };
    fem::solve(model, length_m, options, shape.as_deref())
}

/// Run the segment method, the continuous method and the FE model at released length
/// `length_m` and compare them.
///
/// # Errors
/// As [`ascent::profile`] and [`solve_fem`].
pub fn compare(model: &Model, length_m: f64, options: &FemOptions) -> Result<Comparison> {
    let continuous = ascent::profile(model, Method::Continuous, length_m, Lookup::Root, 0.5)?;
    let segments = ascent::profile(model, Method::Segments, length_m, Lookup::Root, 0.0)?;
    let fem = solve_fem(model, length_m, options)?;
    // All node tables run balloon → anchor, ascending in arc length.
    let gaps = Gaps {
        fem_vs_continuous: gap(&fem.nodes, &continuous.nodes, length_m),
        fem_vs_segments: gap(&fem.nodes, &segments.nodes, length_m),
        segments_vs_continuous: gap(&segments.nodes, &continuous.nodes, length_m),
    };
    let all = [
        gaps.fem_vs_continuous,
        gaps.fem_vs_segments,
        gaps.segments_vs_continuous,
    ];
    let verification = Verification {
        tether_length_m: length_m,
        methods: Methods {
            segments: of(&segments),
            continuous: of(&continuous),
            fem: MethodResult {
                altitude_m: fem.altitude_m,
                drift_m: fem.drift_m,
                tension_top_n: fem.tension_top_n,
                tension_ground_n: fem.tension_ground_n,
                tether_length_m: fem.tether_length_m,
                elements: Some(fem.elements),
                iterations: Some(fem.iterations),
                residual_n: Some(fem.residual_n),
            },
        },
        gaps,
        max_shape_gap_m: largest(all.iter().map(|g| g.shape_m)),
        max_tension_gap_percent: largest(all.iter().map(|g| g.tension_percent)),
        wind_profile: model.config.wind.record(),
    };
    if verification.max_shape_gap_m.is_nan() || verification.max_tension_gap_percent.is_nan() {
        return Err(Error::NoConvergence {
            what: format!("verification at tether_length_m = {length_m}"),
            detail: "a gap between the methods is not a number".into(),
        });
    }
    Ok(Comparison {
        verification,
        segments,
        continuous,
        fem,
    })
}

/// The largest of `values` (0 for none), NaN if any is NaN — `f64::max` would drop it and let
/// a broken comparison pass.
fn largest(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |a, b| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nan_gap_is_not_dropped() {
        assert_eq!(largest([0.5, 2.0, 1.0].into_iter()), 2.0);
        assert!(largest([0.5, f64::NAN, 1.0].into_iter()).is_nan());
        assert!(largest([f64::NAN].into_iter()).is_nan());
        assert_eq!(largest(std::iter::empty()), 0.0);
    }
}

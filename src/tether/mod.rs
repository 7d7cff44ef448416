//! The tether below a balloon at a given altitude, marched from the balloon to the ground:
//! the paper's segments ([`segments`], Eqs 14–25), the continuum (K → 0) ODE ([`continuum`]),
//! and both in three dimensions for a wind that turns with height ([`turning`]). This module
//! picks the planar march or the 3-D one; the results all share are in `types`.

pub mod continuum;
pub mod segments;
pub mod turning;
pub(crate) mod types;

pub(crate) use types::{norm, to_anchor_frame};
pub use types::{Infeasible, March, Method, Node, TetherSolution};

use crate::error::Result;
use crate::model::Model;

/// March the paper's segments from the balloon at centre height `altitude_m` to the ground.
///
/// # Errors
/// [`crate::error::Error::AltitudeOutOfRange`] when the balloon is outside the troposphere.
pub fn march_segments(model: &Model, altitude_m: f64, record_nodes: bool) -> Result<March> {
    if model.tether_wind.turns() {
        return turning::march_segments(model, altitude_m, record_nodes);
    }
    Ok(
        segments::march_planar_segments(model, altitude_m, record_nodes)?
            .placed_along(model.tether_wind.planar_downwind()),
    )
}

/// Integrate the tether below a balloon at centre height `altitude_m`.
///
/// `node_spacing_m` > 0 records nodes every that many metres of unstretched length (from the
/// dense output, plus both ends); 0 records none.
///
/// # Errors
/// [`Error::AltitudeOutOfRange`] outside the troposphere; [`Error::NoConvergence`] if the
/// integrator fails (step underflow, step limit).
pub fn march_continuous(model: &Model, altitude_m: f64, node_spacing_m: f64) -> Result<March> {
    march_landing(model, altitude_m, node_spacing_m, 0.0)
}

/// [`march_continuous`], with a tether whose vertical force vanishes within `land_within_m`
/// of the ground taken as landed there tangentially (a grounded solution with F_z ≈ 0 at the
/// anchor) rather than infeasible. Below H_max that is the integrator's error, not physics: a
/// light, stiff tether lands within micrometres of tangency over the ascent's last millimetres.
///
/// # Errors
/// As [`march_continuous`].
pub(crate) fn march_landing(
    model: &Model,
    altitude_m: f64,
    node_spacing_m: f64,
    land_within_m: f64,
) -> Result<March> {
    if model.tether_wind.turns() {
        return turning::march_continuous(model, altitude_m, node_spacing_m, land_within_m);
    }
    Ok(
        continuum::march_planar(model, altitude_m, node_spacing_m, land_within_m)?
            .placed_along(model.tether_wind.planar_downwind()),
    )
}

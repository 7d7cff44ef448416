//! The limits an inverse design respects whatever it is asked — the tether's largest stress
//! or smallest safety factor, the largest balloon, the longest tether — shared by the query
//! engine, its batches, the robust design and the Python API.

use serde::Serialize;

use crate::error::Result;

/// Limits a design must respect (each `None` when not given).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Limits {
    /// Largest tether stress [Pa].
    pub max_stress_pa: Option<f64>,
    /// Smallest safety factor [-].
    pub min_safety_factor: Option<f64>,
    /// Largest balloon diameter [m].
    pub max_diameter_m: Option<f64>,
    /// Largest released length [m].
    pub max_length_m: Option<f64>,
}

impl Limits {
    /// Check that each limit given is finite and positive.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the limit.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("max_stress_pa", self.max_stress_pa),
            ("min_safety_factor", self.min_safety_factor),
            ("max_diameter_m", self.max_diameter_m),
            ("max_length_m", self.max_length_m),
        ] {
            if let Some(v) = v {
                crate::error::positive(name, v)?;
            }
        }
        Ok(())
    }
}

//! A design given the way a user gives one: the defaults (Table 1), then a TOML file, then
//! single values over it. The command line's design flags and the Python API's keywords are
//! both this struct, so both resolve a design the same way and refuse it with the same message.

use std::path::PathBuf;

use super::{Config, ModelProfile};
use crate::error::Result;

/// Values that override the defaults or a config file; `None` keeps what is there. Each field is
/// named as its CLI flag (`diameter_m` ↔ `--diameter-m`), with its SI unit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// TOML file with any of `[balloon]`, `[tether]`, `[wind]`, `[site]`, `[numerics]`, `[model]`.
    pub config_file: Option<PathBuf>,
    /// Model profile (the file's, or `hatasim`).
    pub model: Option<ModelProfile>,
    /// Balloon diameter D [m].
    pub diameter_m: Option<f64>,
    /// Envelope mass [kg].
    pub envelope_mass_kg: Option<f64>,
    /// Payload mass [kg].
    pub payload_mass_kg: Option<f64>,
    /// Tether diameter d [m].
    pub tether_diameter_m: Option<f64>,
    /// Tether density [kg/m³].
    pub tether_density_kg_per_m3: Option<f64>,
    /// Tether Young's modulus [Pa].
    pub elastic_modulus_pa: Option<f64>,
    /// Tether failure strength [Pa].
    pub failure_strength_pa: Option<f64>,
    /// Reference wind speed v_ref [m/s].
    pub wind_speed_m_per_s: Option<f64>,
    /// Reference height of the wind [m above ground].
    pub reference_height_m: Option<f64>,
    /// Wind shear exponent α [-].
    pub shear_exponent: Option<f64>,
    /// A measured wind profile (CSV `height_m,speed_m_per_s`), replacing the power law.
    pub wind_profile: Option<PathBuf>,
    /// Ground altitude above sea level [m].
    pub ground_altitude_m: Option<f64>,
    /// Segment length K of the segment method [m].
    pub segment_length_m: Option<f64>,
    /// Initial altitude step of the stepped ascent [m].
    pub initial_step_m: Option<f64>,
    /// Step factor after an infeasible altitude [-].
    pub step_factor: Option<f64>,
    /// Smallest altitude step of the stepped ascent [m].
    pub min_step_m: Option<f64>,
    /// Ground threshold ε of the segment stop rule [m].
    pub ground_tolerance_m: Option<f64>,
    /// Relative tolerance of the ODE integrator [-].
    pub ode_relative_tolerance: Option<f64>,
    /// Interpolation tolerance of the continuous ascent path [m].
    pub path_tolerance_m: Option<f64>,
}

impl Overrides {
    /// The configuration: defaults, then the file, then the values; validated.
    ///
    /// # Errors
    /// [`crate::Error::Config`] for a file or wind profile that cannot be read,
    /// [`crate::Error::InvalidParameter`] for a value out of its range ([`Config::validate`]).
    pub fn resolve(&self) -> Result<Config> {
        let mut c = match &self.config_file {
            Some(path) => Config::from_toml_file(path)?,
            None => Config::default(),
        };
        if let Some(m) = self.model {
            c.model.profile = m;
        }
        let set = |dst: &mut f64, src: Option<f64>| {
            if let Some(v) = src {
                *dst = v;
            }
        };
        set(&mut c.balloon.diameter_m, self.diameter_m);
        set(&mut c.balloon.envelope_mass_kg, self.envelope_mass_kg);
        set(&mut c.balloon.payload_mass_kg, self.payload_mass_kg);
        set(&mut c.tether.diameter_m, self.tether_diameter_m);
        set(
            &mut c.tether.density_kg_per_m3,
            self.tether_density_kg_per_m3,
        );
        set(&mut c.tether.elastic_modulus_pa, self.elastic_modulus_pa);
        set(&mut c.tether.failure_strength_pa, self.failure_strength_pa);
        set(&mut c.wind.reference_speed_m_per_s, self.wind_speed_m_per_s);
        set(&mut c.wind.reference_height_m, self.reference_height_m);
        set(&mut c.wind.shear_exponent, self.shear_exponent);
        if let Some(path) = &self.wind_profile {
            c.wind.load_profile_file(path)?;
        }
        set(&mut c.site.ground_altitude_m, self.ground_altitude_m);
        set(&mut c.numerics.segment_length_m, self.segment_length_m);
        set(&mut c.numerics.initial_step_m, self.initial_step_m);
        set(&mut c.numerics.step_factor, self.step_factor);
        set(&mut c.numerics.min_step_m, self.min_step_m);
        set(&mut c.numerics.ground_tolerance_m, self.ground_tolerance_m);
        set(
            &mut c.numerics.ode_relative_tolerance,
            self.ode_relative_tolerance,
        );
        set(&mut c.numerics.path_tolerance_m, self.path_tolerance_m);
        c.validate()?;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_override_the_defaults_and_are_validated() {
        let c = Overrides {
            diameter_m: Some(6.0),
            wind_speed_m_per_s: Some(4.0),
            model: Some(ModelProfile::Paper),
            ..Default::default()
        }
        .resolve()
        .unwrap();
        assert_eq!(c.balloon.diameter_m, 6.0);
        assert_eq!(c.wind.reference_speed_m_per_s, 4.0);
        assert_eq!(c.model.profile, ModelProfile::Paper);
        assert_eq!(c.tether, Config::default().tether);
        let bad = Overrides {
            tether_density_kg_per_m3: Some(-1.0),
            ..Default::default()
        };
        assert!(bad
            .resolve()
            .unwrap_err()
            .to_string()
            .contains("tether.density_kg_per_m3 = -1"));
    }
}

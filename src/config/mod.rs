//! Parameters of one design: one struct per physical object, `Default` = the paper's Table 1.
//!
//! Every struct deserialises from TOML with every field optional (missing fields take the
//! Table 1 value) and unknown fields rejected, so a misspelt key is an error, not a silent
//! default. [`Config::validate`] checks every range before any physics runs.
//!
//! Model profiles: the paper's published numbers follow the authors' MATLAB tool (HATASIM),
//! which differs from the printed equations in a few places
//! (`shared/paper/hatasim-code-notes.md` §7). [`ModelProfile::Hatasim`] reproduces the tool,
//! [`ModelProfile::Paper`] the equations as printed; every switch that separates them is also
//! a field of [`ModelSettings`], so a user can mix them.

use serde::{Deserialize, Serialize};
use std::path::Path;

use crate::error::{non_negative, within, Error, Result};

mod body;
mod model;
mod overrides;
pub mod parameters;
mod wind;

pub use model::{
    AtmosphereExponents, ModelOptions, ModelProfile, ModelSettings, StopRule, TetherAir,
};
pub use overrides::Overrides;
pub use parameters::{Parameter, PARAMETERS};
// the types of a measured profile's fields ([`crate::measured`])
pub use crate::measured::sounding::{ProfileSource, WindFormat};

pub use wind::{
    Wind, WindProfileKind, WindRecord, WindSpec, MAX_WIND_SPEEDS, MAX_WIND_SPEED_M_PER_S,
};

/// The spherical balloon (paper section 3.1, Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Balloon {
    /// Envelope diameter D [m]. Default 5.
    pub diameter_m: f64,
    /// Envelope mass m_env [kg]. Default 5.
    pub envelope_mass_kg: f64,
    /// Payload mass m_load [kg]. Default 5.
    pub payload_mass_kg: f64,
}

impl Default for Balloon {
    fn default() -> Self {
        Self {
            diameter_m: 5.0,
            envelope_mass_kg: 5.0,
            payload_mass_kg: 5.0,
        }
    }
}

/// The tether (paper section 3.2, Table 1: UHMWPE).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tether {
    /// Cross-section diameter d, unstretched [m]. Default 0.006.
    pub diameter_m: f64,
    /// Material density ρ_tet [kg/m³]. Default 970.
    pub density_kg_per_m3: f64,
    /// Young's modulus E [Pa]. Default 95e9.
    pub elastic_modulus_pa: f64,
    /// Failure strength used for the safety factor [Pa]. Default 1.06e9 (UHMWPE, paper §4.2).
    pub failure_strength_pa: f64,
}

impl Default for Tether {
    fn default() -> Self {
        Self {
            diameter_m: 0.006,
            density_kg_per_m3: 970.0,
            elastic_modulus_pa: 95e9,
            failure_strength_pa: 1.06e9,
        }
    }
}

impl Tether {
    /// Unstretched cross-section A_tet = π d²/4 (paper Eq 17) [m²].
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m * self.diameter_m / 4.0
    }
    /// Axial stiffness E·A_tet [N].
    pub fn axial_stiffness_n(&self) -> f64 {
        self.elastic_modulus_pa * self.area_m2()
    }
    /// Weight per unstretched metre w = ρ_tet A_tet g (paper Eq 17 per unit K) [N/m].
    pub fn weight_per_length_n_per_m(&self, gravity_m_per_s2: f64) -> f64 {
        self.density_kg_per_m3 * self.area_m2() * gravity_m_per_s2
    }
}

/// Where the design stands in the atmosphere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Site {
    /// Altitude of the ground anchor above sea level [m]. Default 0.
    ///
    /// All heights aerostat reports (`altitude_m`, node heights) are above this ground; the
    /// atmosphere (Eqs 1–5) is evaluated at ground + height above sea level; the wind (Eq 6) at
    /// the height above ground.
    pub ground_altitude_m: f64,
}

/// Discretisation and solver settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Numerics {
    /// Unstretched segment length K of the segment method (paper Eq 16) [m]. Default 0.1.
    pub segment_length_m: f64,
    /// Initial altitude step ΔH of the stepped ascent (Algorithm 1) [m]. Default 1.
    pub initial_step_m: f64,
    /// Factor applied to the step after an infeasible height [-]. Default 0.01.
    pub step_factor: f64,
    /// The stepped ascent stops once the step falls below this [m]. Default 0.01 (hard-coded
    /// in HATASIM, not its "tolerance" field).
    pub min_step_m: f64,
    /// Ground threshold ε of the stop rule (paper Eq 24) [m]. Default 0.001.
    pub ground_tolerance_m: f64,
    /// Relative error tolerance of the adaptive ODE integrator (continuous method) [-].
    /// Default 1e-8 (relative error of L and X ≈ 1e-9; the K = 0.1 m segment method: 2e-5).
    pub ode_relative_tolerance: f64,
    /// Interpolation error allowed between ascent-path samples of the continuous method, in
    /// each of L, H and X [m]. Default 0.05.
    pub path_tolerance_m: f64,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            segment_length_m: 0.1,
            initial_step_m: 1.0,
            step_factor: 0.01,
            min_step_m: 0.01,
            ground_tolerance_m: 0.001,
            ode_relative_tolerance: 1e-8,
            path_tolerance_m: 0.05,
        }
    }
}

/// Everything that defines one design evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// The balloon.
    pub balloon: Balloon,
    /// The tether.
    pub tether: Tether,
    /// The wind.
    pub wind: Wind,
    /// The site (ground altitude).
    pub site: Site,
    /// Discretisation and solvers.
    pub numerics: Numerics,
    /// Model profile and switches.
    pub model: ModelSettings,
    /// The body flown: the sphere (default, absent from a written configuration) or a
    /// coefficient table ([`crate::body`]).
    #[serde(skip_serializing_if = "crate::body::Body::is_sphere")]
    pub body: crate::body::Body,
}

impl Config {
    /// Parse a TOML document; every field optional, unknown fields rejected.
    ///
    /// # Errors
    /// [`Error::Config`] with the parser's message (line, column, field).
    pub fn from_toml_str(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| Error::config_from(e.to_string(), e))
    }

    /// Read and parse a TOML file.
    ///
    /// # Errors
    /// [`Error::Config`] naming the file when it cannot be read or parsed.
    pub fn from_toml_file(path: &Path) -> Result<Self> {
        Ok(Self::load_toml_file(path, None)?.0)
    }

    /// Read and parse a TOML file; with it the ground altitude the file sets (`[site]
    /// ground_altitude_m`, None when it does not). A sounding the file names
    /// (`[wind] profile_file`) has its heights measured from `ground_m` when given (a flag's),
    /// else from the file's ground, else from its own surface, which becomes the ground.
    ///
    /// # Errors
    /// [`Error::Config`] naming the file when it cannot be read or parsed.
    pub fn load_toml_file(path: &Path, ground_m: Option<f64>) -> Result<(Self, Option<f64>)> {
        let bytes = crate::input::text::read_whole(path, crate::input::text::MAX_WHOLE_FILE_BYTES)
            .map_err(|e| Error::config_from(format!("cannot read {}: {e}", path.display()), e))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            Error::config_from(format!("cannot read {}: not UTF-8 text", path.display()), e)
        })?;
        let mut config: Config = toml::from_str(&text)
            .map_err(|e| Error::config_from(format!("{}: {e}", path.display()), e))?;
        // the ground the file sets, written as a float or an integer
        let file_ground = toml::from_str::<toml::Table>(&text).ok().and_then(|t| {
            let v = t.get("site")?.get("ground_altitude_m")?;
            v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
        });
        // a profile as `aerostat config` writes it: its levels, the file they came from and
        // the record of how it was read ([wind.source]) — the levels are used
        let recorded = config.wind.source.is_some() && !config.wind.heights_m.is_empty();
        if let Some(file) = config.wind.profile_file.clone().filter(|_| !recorded) {
            if !config.wind.heights_m.is_empty() || !config.wind.speeds_m_per_s.is_empty() {
                return Err(Error::config(format!(
                    "{}: [wind] gives both profile_file and heights_m/speeds_m_per_s: give one",
                    path.display()
                )));
            }
            // relative to the config file
            let resolved = path.parent().map_or(file.clone(), |dir| dir.join(&file));
            let elevation = config
                .wind
                .load_profile_file(&resolved, ground_m.or(file_ground))?;
            config.wind.profile_file = Some(file);
            if let Some(e) = elevation {
                config.site.ground_altitude_m = e;
            }
        }
        // a table as `aerostat config` writes it (its rows, its file and the file's checksum):
        // the rows are used
        let recorded = config.body.checksum_fnv1a64.is_some() && !config.body.alpha_deg.is_empty();
        if let Some(file) = config.body.coefficients_file.clone().filter(|_| !recorded) {
            if !config.body.alpha_deg.is_empty() {
                return Err(Error::config(format!(
                    "{}: [body] gives both coefficients_file and alpha_deg: give one",
                    path.display()
                )));
            }
            let resolved = path.parent().map_or(file.clone(), |dir| dir.join(&file));
            config.body.shape = crate::body::Shape::Table;
            config.body.load_coefficients_file(&resolved, &file)?;
        }
        Ok((config, file_ground))
    }

    /// Check every parameter's range (not yet whether the balloon flies: that is physics).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the first field out of range.
    pub fn validate(&self) -> Result<()> {
        // the numeric parameters' ranges (README, "Valid ranges"), then what they do not say
        for p in parameters::PARAMETERS {
            p.check(self)?;
        }
        self.wind.validate_profile()?;
        let m = self.model.resolve();
        within("model.gravity_m_per_s2", m.gravity_m_per_s2, 0.1, 100.0)?;
        non_negative("model.wind_floor_m", m.wind_floor_m)?;
        within("model.cylinder_exponent", m.cylinder_exponent, 0.0, 2.0)?;
        self.body.validate()
    }

    /// The same design with balloon diameter `diameter_m` [m].
    pub fn with_diameter_m(&self, diameter_m: f64) -> Self {
        let mut c = self.clone();
        c.balloon.diameter_m = diameter_m;
        c
    }

    /// The same design in the wind of reference speed `speed_m_per_s` (a point of a wind
    /// axis: see [`Wind::at_reference_speed`]).
    ///
    /// # Errors
    /// As [`Wind::at_reference_speed`].
    pub fn at_wind_speed(&self, speed_m_per_s: f64) -> Result<Self> {
        let mut c = self.clone();
        c.wind = self.wind.at_reference_speed(speed_m_per_s)?;
        Ok(c)
    }

    /// Total balloon mass without helium, m_env + m_load [kg].
    pub fn balloon_mass_kg(&self) -> f64 {
        self.balloon.envelope_mass_kg + self.balloon.payload_mass_kg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_table_1() {
        let c = Config::default();
        assert_eq!(c.balloon.diameter_m, 5.0);
        assert_eq!(c.balloon_mass_kg(), 10.0);
        assert_eq!(c.tether.diameter_m, 0.006);
        assert_eq!(c.numerics.segment_length_m, 0.1);
        assert_eq!(c.model.profile, ModelProfile::Hatasim);
        c.validate().unwrap();
    }

    #[test]
    fn empty_toml_is_the_default() {
        assert_eq!(Config::from_toml_str("").unwrap(), Config::default());
    }

    #[test]
    fn unknown_field_is_rejected_with_its_name() {
        let e = Config::from_toml_str("[balloon]\ndiameter = 5.0\n").unwrap_err();
        assert!(e.to_string().contains("unknown field `diameter`"), "{e}");
    }

    #[test]
    fn mistyped_value_is_rejected() {
        let e = Config::from_toml_str("[balloon]\ndiameter_m = \"five\"\n").unwrap_err();
        assert!(e.to_string().contains("diameter_m"), "{e}");
    }

    #[test]
    fn profile_switches_resolve_and_can_be_mixed() {
        let h = ModelSettings::of(ModelProfile::Hatasim).resolve();
        assert_eq!(h.gravity_m_per_s2, 9.8);
        assert_eq!(h.tether_air, TetherAir::Balloon);
        let p = ModelSettings::of(ModelProfile::Paper).resolve();
        assert_eq!(p.gravity_m_per_s2, 9.80665);
        assert_eq!(p.stop_rule, StopRule::SegmentCentre);
        let mixed = ModelSettings {
            tether_air: Some(TetherAir::Local),
            ..ModelSettings::of(ModelProfile::Hatasim)
        }
        .resolve();
        assert_eq!(mixed.tether_air, TetherAir::Local);
        assert_eq!(mixed.gravity_m_per_s2, 9.8);
    }

    #[test]
    fn negative_and_nan_values_name_the_field() {
        let mut c = Config::default();
        c.balloon.diameter_m = -1.0;
        let e = c.validate().unwrap_err().to_string();
        assert_eq!(
            e,
            "balloon.diameter_m = -1 is invalid: must be finite and within (0, 1000]"
        );
        // the upper ends: beyond any real balloon or tether, where the model's numbers would
        // overflow (a 1e9 m balloon's top is above the atmosphere)
        for (set, says) in [
            (
                (|c: &mut Config| c.balloon.diameter_m = 1e9) as fn(&mut Config),
                "balloon.diameter_m = 1e9 is invalid: must be finite and within (0, 1000]",
            ),
            (
                |c| c.tether.density_kg_per_m3 = 0.5,
                "tether.density_kg_per_m3 = 0.5 is invalid: must be finite and within [1, 25000]",
            ),
            (
                |c| c.wind.reference_speed_m_per_s = 1e300,
                "wind.reference_speed_m_per_s = 1e300 is invalid: must be finite and within [0, 100]",
            ),
            (
                |c| c.numerics.initial_step_m = 0.001,
                "numerics.min_step_m = 0.01 is invalid: must be within [1e-9, numerics.initial_step_m = 0.001] m",
            ),
        ] {
            let mut c = Config::default();
            set(&mut c);
            assert_eq!(c.validate().unwrap_err().to_string(), says);
        }
        let mut c = Config::default();
        c.tether.elastic_modulus_pa = f64::NAN;
        assert!(c
            .validate()
            .unwrap_err()
            .to_string()
            .contains("tether.elastic_modulus_pa = NaN"));
    }
}

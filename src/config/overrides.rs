//! A design given the way a user gives one: the defaults (Table 1), then a TOML file, then
//! single values over it. The command line's design flags and the Python API's keywords are
//! both this struct, so both resolve a design the same way and refuse it with the same message.

use std::path::PathBuf;

use super::{Config, ModelProfile};
use crate::error::{Error, Names, Result};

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
    /// The direction the wind blows from at the ground [deg clockwise from north].
    pub wind_direction_deg: Option<f64>,
    /// The turn of the wind's direction with height, clockwise positive [deg/km].
    pub veer_deg_per_km: Option<f64>,
    /// A measured wind profile (CSV `height_m,speed_m_per_s[,direction_deg]`, a Wyoming or
    /// an SPC sounding), replacing the power law.
    pub wind_profile: Option<PathBuf>,
    /// The format of `wind_profile` (detected from its content when not given).
    pub wind_format: Option<super::WindFormat>,
    /// A lifting body's coefficient table (CSV `alpha_deg, lift_coefficient,
    /// moment_coefficient[, drag_coefficient]`), replacing the sphere ([`crate::body`]).
    pub body: Option<PathBuf>,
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

/// Each numeric override and the configuration field it sets (`diameter_m` →
/// `balloon.diameter_m`): the name a refusal of [`Config::validate`] gives, so a front end that
/// shows the message can put it on the right input.
pub const CONFIG_FIELDS: [(&str, &str); 20] = [
    ("diameter_m", "balloon.diameter_m"),
    ("envelope_mass_kg", "balloon.envelope_mass_kg"),
    ("payload_mass_kg", "balloon.payload_mass_kg"),
    ("tether_diameter_m", "tether.diameter_m"),
    ("tether_density_kg_per_m3", "tether.density_kg_per_m3"),
    ("elastic_modulus_pa", "tether.elastic_modulus_pa"),
    ("failure_strength_pa", "tether.failure_strength_pa"),
    ("wind_speed_m_per_s", "wind.reference_speed_m_per_s"),
    ("reference_height_m", "wind.reference_height_m"),
    ("shear_exponent", "wind.shear_exponent"),
    ("wind_direction_deg", "wind.direction_deg"),
    ("veer_deg_per_km", "wind.veer_deg_per_km"),
    ("ground_altitude_m", "site.ground_altitude_m"),
    ("segment_length_m", "numerics.segment_length_m"),
    ("initial_step_m", "numerics.initial_step_m"),
    ("step_factor", "numerics.step_factor"),
    ("min_step_m", "numerics.min_step_m"),
    ("ground_tolerance_m", "numerics.ground_tolerance_m"),
    ("ode_relative_tolerance", "numerics.ode_relative_tolerance"),
    ("path_tolerance_m", "numerics.path_tolerance_m"),
];

impl Overrides {
    /// Every override's name, in the command line's flag order (a CLI design flag without its
    /// dashes; the Python API's design keywords).
    pub const KEYWORDS: [&'static str; 25] = [
        "config",
        "model",
        "diameter_m",
        "envelope_mass_kg",
        "payload_mass_kg",
        "tether_diameter_m",
        "tether_density_kg_per_m3",
        "elastic_modulus_pa",
        "failure_strength_pa",
        "wind_speed_m_per_s",
        "reference_height_m",
        "shear_exponent",
        "wind_direction_deg",
        "veer_deg_per_km",
        "wind_profile",
        "wind_format",
        "body",
        "ground_altitude_m",
        "segment_length_m",
        "initial_step_m",
        "step_factor",
        "min_step_m",
        "ground_tolerance_m",
        "ode_relative_tolerance",
        "path_tolerance_m",
    ];

    /// The numeric override named `name` (one of [`CONFIG_FIELDS`]), to set by name.
    pub fn number_mut(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "diameter_m" => &mut self.diameter_m,
            "envelope_mass_kg" => &mut self.envelope_mass_kg,
            "payload_mass_kg" => &mut self.payload_mass_kg,
            "tether_diameter_m" => &mut self.tether_diameter_m,
            "tether_density_kg_per_m3" => &mut self.tether_density_kg_per_m3,
            "elastic_modulus_pa" => &mut self.elastic_modulus_pa,
            "failure_strength_pa" => &mut self.failure_strength_pa,
            "wind_speed_m_per_s" => &mut self.wind_speed_m_per_s,
            "reference_height_m" => &mut self.reference_height_m,
            "shear_exponent" => &mut self.shear_exponent,
            "wind_direction_deg" => &mut self.wind_direction_deg,
            "veer_deg_per_km" => &mut self.veer_deg_per_km,
            "ground_altitude_m" => &mut self.ground_altitude_m,
            "segment_length_m" => &mut self.segment_length_m,
            "initial_step_m" => &mut self.initial_step_m,
            "step_factor" => &mut self.step_factor,
            "min_step_m" => &mut self.min_step_m,
            "ground_tolerance_m" => &mut self.ground_tolerance_m,
            "ode_relative_tolerance" => &mut self.ode_relative_tolerance,
            "path_tolerance_m" => &mut self.path_tolerance_m,
            _ => return None,
        })
    }

    /// Check that no diameter is given to `command`, which answers from a database that
    /// sweeps it (the command line points to the question's `--d-m`, Python to the grid).
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] when `diameter_m` is set.
    pub fn check_swept(&self, command: &str, names: Names) -> Result<()> {
        let Some(d) = self.diameter_m else {
            return Ok(());
        };
        Err(Error::InvalidQuestion(match names {
            Names::Flags => format!(
                "--diameter-m = {d} does not apply to `aerostat {command}`: the database sweeps \
                 the diameter; give it to the question as --d-m {d}"
            ),
            Names::Keywords => format!(
                "diameter_m does not apply to {command}: the database sweeps the diameter \
                 (d_min_m, d_max_m, d_step_m)"
            ),
        }))
    }

    /// The configuration: defaults, then the file, then the values; validated.
    ///
    /// # Errors
    /// [`crate::error::Error::Config`] for a file or wind profile that cannot be read,
    /// [`crate::error::Error::InvalidParameter`] for a value out of its range ([`Config::validate`]).
    pub fn resolve(&self) -> Result<Config> {
        Ok(self.resolve_with_ground()?.0)
    }

    /// [`Overrides::resolve`], and the ground altitude given [m above sea level]: the flag's,
    /// else the config file's `[site] ground_altitude_m` when the file sets it (a value equal
    /// to the default is given all the same); None when neither does.
    ///
    /// # Errors
    /// As [`Overrides::resolve`].
    pub fn resolve_with_ground(&self) -> Result<(Config, Option<f64>)> {
        let (mut c, file_ground) = match &self.config_file {
            Some(path) => Config::load_toml_file(path, self.ground_altitude_m)?,
            None => (Config::default(), None),
        };
        let given_ground = self.ground_altitude_m.or(file_ground);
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
        set(&mut c.wind.direction_deg, self.wind_direction_deg);
        set(&mut c.wind.veer_deg_per_km, self.veer_deg_per_km);
        if self.wind_format.is_some() {
            c.wind.profile_format = self.wind_format;
        }
        if let Some(path) = &self.wind_profile {
            // a sounding's heights are above the ground given (here or in the config file),
            // else above its own surface, which becomes the ground
            if let Some(e) = c.wind.load_profile_file(path, given_ground)? {
                c.site.ground_altitude_m = e;
            }
        }
        if let Some(path) = &self.body {
            c.body.shape = crate::body::Shape::Table;
            c.body.load_coefficients_file(path, path)?;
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
        Ok((c, given_ground))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An out-of-range value of each override is refused naming its [`CONFIG_FIELDS`] field.
    #[test]
    fn each_override_is_refused_under_its_config_field() {
        for (name, field) in CONFIG_FIELDS {
            let mut o = Overrides::default();
            *o.number_mut(name)
                .expect("every config field is a numeric override") = Some(-1e30);
            let message = o.resolve().unwrap_err().to_string();
            assert!(
                message.starts_with(&format!("{field} = ")),
                "{name}: {message}"
            );
        }
    }

    /// The numeric overrides are the keywords that are not files or choices, in their order.
    #[test]
    fn the_numeric_overrides_are_the_config_fields() {
        let numbers: Vec<&str> = Overrides::KEYWORDS
            .into_iter()
            .filter(|k| Overrides::default().number_mut(k).is_some())
            .collect();
        let fields: Vec<&str> = CONFIG_FIELDS.iter().map(|(n, _)| *n).collect();
        assert_eq!(numbers, fields);
        assert!(Overrides::default().number_mut("wind_profile").is_none());
    }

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

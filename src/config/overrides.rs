//! A design given the way a user gives one: the defaults (Table 1), then a TOML file, then
//! single values over it. The command line's design flags and the Python API's keywords are
//! both this struct, so both resolve a design the same way and refuse it with the same message.

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::parameters::{self, Parameter, PARAMETERS};
use super::{Config, ModelProfile};
use crate::error::{Error, Names, Result};

/// Values that override the defaults or a config file; unset keeps what is there. The files and
/// choices are fields; the numbers are set by keyword ([`super::PARAMETERS`]: `diameter_m` ↔
/// `--diameter-m` ↔ `balloon.diameter_m`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// TOML file with any of `[balloon]`, `[tether]`, `[wind]`, `[site]`, `[numerics]`, `[model]`.
    pub config_file: Option<PathBuf>,
    /// Model profile (the file's, or `hatasim`).
    pub model: Option<ModelProfile>,
    /// A measured wind profile (CSV `height_m,speed_m_per_s[,direction_deg]`, a Wyoming, SPC
    /// or IGRA 2 sounding), replacing the power law.
    pub wind_profile: Option<PathBuf>,
    /// The format of `wind_profile` (detected from its content when not given).
    pub wind_format: Option<super::WindFormat>,
    /// A lifting body's coefficient table (CSV `alpha_deg, lift_coefficient,
    /// moment_coefficient[, drag_coefficient]`), replacing the sphere ([`crate::body`]).
    pub body: Option<PathBuf>,
    /// The numeric values given ([`Overrides::set`], [`Overrides::number`]).
    pub numbers: Numbers,
}

/// The numeric values given, by their place in [`PARAMETERS`] (set by keyword).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Numbers(BTreeMap<usize, f64>);

impl Overrides {
    /// The overrides that are files or choices, in the command line's flag order; the numeric
    /// ones follow them ([`Overrides::keywords`]).
    pub const FILES_AND_CHOICES: [&'static str; 5] =
        ["config", "model", "wind_profile", "wind_format", "body"];

    /// Every override's name, in the command line's flag order (a CLI design flag without its
    /// dashes; the Python API's design keywords).
    pub fn keywords() -> impl Iterator<Item = &'static str> {
        Self::FILES_AND_CHOICES
            .into_iter()
            .chain(PARAMETERS.iter().map(|p| p.keyword))
    }

    /// Set the numeric parameter `keyword` to `value` (checked with the rest when resolved).
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] for a keyword that is not a numeric parameter.
    pub fn set(&mut self, keyword: &str, value: f64) -> Result<()> {
        let (i, _) = parameters::find(keyword).ok_or_else(|| {
            Error::InvalidQuestion(format!(
                "{keyword:?} is not a numeric design parameter (known: {})",
                PARAMETERS
                    .iter()
                    .map(|p| p.keyword)
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        self.numbers.0.insert(i, value);
        Ok(())
    }

    /// These overrides with `keyword` set to `value`.
    ///
    /// # Errors
    /// As [`Overrides::set`].
    pub fn with(mut self, keyword: &str, value: f64) -> Result<Self> {
        self.set(keyword, value)?;
        Ok(self)
    }

    /// The value given the numeric parameter `keyword`, if any.
    pub fn number(&self, keyword: &str) -> Option<f64> {
        parameters::find(keyword).and_then(|(i, _)| self.numbers.0.get(&i).copied())
    }

    /// Every numeric value given, with its parameter, in the table's order.
    pub fn numbers(&self) -> impl Iterator<Item = (&'static Parameter, f64)> + '_ {
        self.numbers.0.iter().map(|(&i, &v)| (&PARAMETERS[i], v))
    }

    /// Check that no diameter is given to `command`, which answers from a database that
    /// sweeps it (the command line points to the question's `--d-m`, Python to the grid).
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] when `diameter_m` is set.
    pub fn check_swept(&self, command: &str, names: Names) -> Result<()> {
        let Some(d) = self.number("diameter_m") else {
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
            Some(path) => Config::load_toml_file(path, self.number("ground_altitude_m"))?,
            None => (Config::default(), None),
        };
        let given_ground = self.number("ground_altitude_m").or(file_ground);
        if let Some(m) = self.model {
            c.model.profile = m;
        }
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
        for (p, v) in self.numbers() {
            (p.set)(&mut c, v);
        }
        c.validate()?;
        Ok((c, given_ground))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An out-of-range value of each override is refused naming its configuration field.
    #[test]
    fn each_override_is_refused_under_its_config_field() {
        for p in PARAMETERS {
            let o = Overrides::default().with(p.keyword, -1e30).unwrap();
            let message = o.resolve().unwrap_err().to_string();
            assert!(
                message.starts_with(&format!("{} = ", p.field)),
                "{}: {message}",
                p.keyword
            );
        }
        let e = Overrides::default().with("wind_profile", 1.0).unwrap_err();
        assert!(
            e.to_string().contains("not a numeric design parameter"),
            "{e}"
        );
        assert_eq!(Overrides::keywords().count(), 5 + PARAMETERS.len());
    }

    #[test]
    fn values_override_the_defaults_and_are_validated() {
        let c = Overrides {
            model: Some(ModelProfile::Paper),
            ..Default::default()
        }
        .with("diameter_m", 6.0)
        .and_then(|o| o.with("wind_speed_m_per_s", 4.0))
        .and_then(|o| o.resolve())
        .unwrap();
        assert_eq!(c.balloon.diameter_m, 6.0);
        assert_eq!(c.wind.reference_speed_m_per_s, 4.0);
        assert_eq!(c.model.profile, ModelProfile::Paper);
        assert_eq!(c.tether, Config::default().tether);
        let bad = Overrides::default()
            .with("tether_density_kg_per_m3", -1.0)
            .unwrap();
        assert!(bad
            .resolve()
            .unwrap_err()
            .to_string()
            .contains("tether.density_kg_per_m3 = -1"));
    }
}

//! One design, resolved: the validated [`Config`] turned into the objects the solvers use
//! (atmosphere, wind, tether constants, model switches), plus the checks that a balloon can
//! fly at all.

use crate::atmosphere::{AirState, Atmosphere, WindProfile};
use crate::balloon::{self, BalloonForces};
use crate::config::{Config, ModelOptions};
use crate::error::{Error, Result};
use crate::numerics::root;

/// A validated, resolved design.
#[derive(Debug, Clone)]
pub struct Model {
    /// The configuration it was built from.
    pub config: Config,
    /// Resolved model switches.
    pub options: ModelOptions,
    /// The atmosphere above the site.
    pub atmosphere: Atmosphere,
    /// Wind at the balloon (Eq 6, no floor: the balloon is always above 0.1 m).
    pub balloon_wind: WindProfile,
    /// Wind along the tether (Eq 6 with the profile's height floor).
    pub tether_wind: WindProfile,
    /// Tether weight per unstretched metre w [N/m].
    pub tether_weight_n_per_m: f64,
    /// Tether axial stiffness E·A [N].
    pub axial_stiffness_n: f64,
    /// Unstretched tether cross-section A_tet [m²].
    pub tether_area_m2: f64,
}

/// Balloon forces together with the air they were computed in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalloonState {
    /// Air at the balloon centre.
    pub air: AirState,
    /// Forces and the top tension.
    pub forces: BalloonForces,
}

impl Model {
    /// Validate `config` and resolve it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a field out of range.
    pub fn new(config: &Config) -> Result<Self> {
        config.validate()?;
        let options = config.model.resolve();
        let g = options.gravity_m_per_s2;
        let w = &config.wind;
        let balloon_wind = WindProfile {
            reference_speed_m_per_s: w.reference_speed_m_per_s,
            reference_height_m: w.reference_height_m,
            shear_exponent: w.shear_exponent,
            floor_m: 0.0,
        };
        Ok(Self {
            atmosphere: Atmosphere::new(
                config.site.ground_altitude_m,
                options.atmosphere_exponents,
                g,
            ),
            balloon_wind,
            tether_wind: WindProfile {
                floor_m: options.wind_floor_m,
                ..balloon_wind
            },
            tether_weight_n_per_m: config.tether.weight_per_length_n_per_m(g),
            axial_stiffness_n: config.tether.axial_stiffness_n(),
            tether_area_m2: config.tether.area_m2(),
            options,
            config: config.clone(),
        })
    }

    /// Balloon diameter D [m].
    pub fn diameter_m(&self) -> f64 {
        self.config.balloon.diameter_m
    }

    /// Forces on the balloon with its centre at `centre_height_m` above ground (Eqs 7–13).
    ///
    /// # Errors
    /// [`Error::AltitudeOutOfRange`] outside the troposphere.
    pub fn balloon_at(&self, centre_height_m: f64) -> Result<BalloonState> {
        let air = self.atmosphere.at(centre_height_m)?;
        Ok(BalloonState {
            air,
            forces: balloon::forces(
                self.diameter_m(),
                self.config.balloon_mass_kg(),
                self.options.gravity_m_per_s2,
                &air,
                &self.balloon_wind,
                centre_height_m,
            ),
        })
    }

    /// Net lift F_B − W_bal with the balloon resting on the ground (centre at D/2) [N].
    ///
    /// # Errors
    /// [`Error::AltitudeOutOfRange`] for a site outside the troposphere.
    pub fn ground_net_lift_n(&self) -> Result<f64> {
        Ok(self.balloon_at(0.5 * self.diameter_m())?.forces.net_lift_n)
    }

    /// Smallest diameter whose net lift at the ground is positive, for this balloon's masses
    /// and site [m].
    ///
    /// # Errors
    /// [`Error::NoConvergence`] if no diameter up to 1 km lifts (e.g. a site with no air).
    pub fn min_diameter_m(&self) -> Result<f64> {
        let lift = |d: f64| -> Result<f64> {
            let c = self.config.with_diameter_m(d);
            Model::new(&c)?.ground_net_lift_n()
        };
        root::brent(lift, 1e-3, 1000.0, 1e-9, 200)
            .map(|r| r.x)
            .map_err(|e| Error::NoConvergence {
                what: "smallest lifting diameter".into(),
                detail: format!("{e:?}"),
            })
    }

    /// Check that the balloon lifts itself at the ground.
    ///
    /// # Errors
    /// [`Error::BalloonTooSmall`] with the net lift and the smallest diameter that would lift.
    pub fn check_lifts(&self) -> Result<f64> {
        let net = self.ground_net_lift_n()?;
        if net > 0.0 {
            return Ok(net);
        }
        Err(Error::BalloonTooSmall {
            net_lift_n: net,
            diameter_m: self.diameter_m(),
            min_diameter_m: self.min_diameter_m()?,
            mass_kg: self.config.balloon_mass_kg(),
        })
    }

    /// Maximum altitude with no wind: the bracketed root of net lift = weight of a vertical,
    /// inextensible tether from the attachment point to the ground,
    /// F_B(H) − W_bal(H) − w (H − D/2) = 0 (HATASIM's "Max Height (No Wind)") [m above ground].
    ///
    /// # Errors
    /// [`Error::BalloonTooSmall`] if the balloon does not lift; [`Error::NoConvergence`] if the
    /// root lies above the troposphere.
    pub fn no_wind_max_altitude_m(&self) -> Result<f64> {
        self.check_lifts()?;
        let half = 0.5 * self.diameter_m();
        let f = |h: f64| -> Result<f64> {
            Ok(self.balloon_at(h)?.forces.net_lift_n - self.tether_weight_n_per_m * (h - half))
        };
        let top = crate::units::TROPOPAUSE_ALTITUDE_M - self.config.site.ground_altitude_m;
        root::brent(f, half, top, 1e-9, 200)
            .map(|r| r.x)
            .map_err(|e| Error::NoConvergence {
                what: "no-wind maximum altitude".into(),
                detail: match e {
                    root::RootError::NotBracketed { .. } => {
                        "the balloon still lifts its tether at the tropopause (11 km)".into()
                    }
                    other => format!("{other:?}"),
                },
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn table_1_needs_at_least_2_63_m() {
        let m = Model::new(&Config::default()).unwrap();
        let d = m.min_diameter_m().unwrap();
        assert!(d > 2.62 && d < 2.63, "{d}");
    }

    #[test]
    fn too_small_a_balloon_says_how_large_it_must_be() {
        let mut c = Config::default();
        c.balloon.diameter_m = 2.0;
        let e = Model::new(&c)
            .unwrap()
            .check_lifts()
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("net lift -"), "{e}");
        assert!(e.contains("D must be ≥ 2.63 m for 10 kg"), "{e}");
    }

    #[test]
    fn no_wind_maximum_altitude_matches_hatasim() {
        // shared/paper/hatasim-code-notes.md §5: 1758.7273 m (fzero TolX 1e-3)
        let m = Model::new(&Config::default()).unwrap();
        assert_relative_eq!(
            m.no_wind_max_altitude_m().unwrap(),
            1758.7273,
            epsilon = 2e-3
        );
    }
}

//! One design, resolved: the validated [`Config`] turned into the objects the solvers use
//! (atmosphere, wind, tether constants, model switches), plus the checks that a balloon can
//! fly at all.

use crate::atmosphere::{AirState, Atmosphere, WindProfile};
use crate::balloon::{self, BalloonForces};
use crate::config::{Config, ModelOptions, TetherAir};
use crate::error::{Error, Result};
use crate::numerics::{self, root};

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

/// Which piece of the measured wind profile and of the cylinder drag curve (Eq 21) a point of
/// tether is in: the regime in which the continuum march evaluates its right-hand side.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FlowPieces {
    /// [`crate::atmosphere::WindProfile::piece`].
    pub wind: usize,
    /// [`crate::drag::cylinder_piece`].
    pub drag: usize,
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
            table: w.table().map(std::sync::Arc::new),
            heading: w.heading(),
        };
        Ok(Self {
            atmosphere: Atmosphere::new(
                config.site.ground_altitude_m,
                options.atmosphere_exponents,
                g,
            ),
            tether_wind: WindProfile {
                floor_m: options.wind_floor_m,
                ..balloon_wind.clone()
            },
            balloon_wind,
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

    /// Tether stress σ = T / A_tet under tension `tension_n`, A_tet the unstretched
    /// cross-section (paper §5.1) [Pa].
    pub fn stress_pa(&self, tension_n: f64) -> f64 {
        tension_n / self.tether_area_m2
    }

    /// Safety factor σ_f / σ of the tether at stress `stress_pa` (σ_f the failure strength) [-].
    pub fn safety_factor(&self, stress_pa: f64) -> f64 {
        self.config.tether.failure_strength_pa / stress_pa
    }

    /// Air density and viscosity of the tether drag at height `h` above ground.
    #[inline]
    fn tether_air(&self, balloon: (f64, f64), h: f64) -> (f64, f64) {
        match self.options.tether_air {
            TetherAir::Balloon => balloon,
            TetherAir::Local => {
                let a = self.atmosphere.at(h.max(0.0));
                match a {
                    Ok(a) => (a.density_kg_per_m3, a.viscosity_pa_s),
                    // Below the balloon the air is always inside the model once the balloon is.
                    Err(_) => balloon,
                }
            }
        }
    }

    /// Normal drag on a piece of tether of stretched length `stretched_length_m` and deformed
    /// diameter `deformed_diameter_m` at height `height_m`, whose direction makes the wind's
    /// normal component `normal_fraction` of the wind speed (Eqs 21–22, the air of the
    /// profile's `tether_air` switch; zero with tether drag off) [N]. One function for the
    /// segment march, the continuum ODE and the finite elements.
    pub fn tether_normal_drag_n(
        &self,
        height_m: f64,
        normal_fraction: f64,
        deformed_diameter_m: f64,
        stretched_length_m: f64,
        balloon_air: (f64, f64),
    ) -> f64 {
        let vn = self.tether_wind.speed_m_per_s(height_m) * normal_fraction;
        self.tether_drag_of_normal_speed_n(
            None,
            height_m,
            vn,
            deformed_diameter_m,
            stretched_length_m,
            balloon_air,
        )
    }

    /// The Reynolds number of the wind's normal component on the tether (Eq 22) at
    /// `height_m`, the wind taken on piece `wind_piece` of the profile (extended past its ends:
    /// [`crate::atmosphere::WindProfile::speed_on_piece_m_per_s`]) [-].
    pub fn tether_reynolds_on(
        &self,
        wind_piece: usize,
        height_m: f64,
        normal_fraction: f64,
        deformed_diameter_m: f64,
        balloon_air: (f64, f64),
    ) -> f64 {
        let vn = self
            .tether_wind
            .speed_on_piece_m_per_s(wind_piece, height_m)
            * normal_fraction;
        self.tether_reynolds_of_normal_speed(height_m, vn, deformed_diameter_m, balloon_air)
    }

    /// [`Self::tether_normal_drag_n`] with the wind and the cylinder curve each kept to one
    /// piece (`pieces`), extended past its ends: the continuum march integrates one piece at a
    /// time and switches at their ends (see [`crate::numerics::ode`]) [N].
    pub fn tether_normal_drag_on_n(
        &self,
        pieces: FlowPieces,
        height_m: f64,
        normal_fraction: f64,
        deformed_diameter_m: f64,
        stretched_length_m: f64,
        balloon_air: (f64, f64),
    ) -> f64 {
        let vn = self
            .tether_wind
            .speed_on_piece_m_per_s(pieces.wind, height_m)
            * normal_fraction;
        self.tether_drag_of_normal_speed_n(
            Some(pieces.drag),
            height_m,
            vn,
            deformed_diameter_m,
            stretched_length_m,
            balloon_air,
        )
    }

    /// Normal drag on a piece of tether whose wind has normal component `normal_speed_m_per_s`
    /// (the length of w − (w·t) t, t the tether's direction: a tether out of the wind's plane),
    /// per Eq 21 on that speed, kept to the cylinder curve's piece `drag_piece` (extended past
    /// its ends) when given, else the piece its Reynolds number falls in; otherwise as
    /// [`Self::tether_normal_drag_n`] [N]. In the plane the normal speed is v cos θ and the
    /// two agree.
    pub fn tether_drag_of_normal_speed_n(
        &self,
        drag_piece: Option<usize>,
        height_m: f64,
        normal_speed_m_per_s: f64,
        deformed_diameter_m: f64,
        stretched_length_m: f64,
        balloon_air: (f64, f64),
    ) -> f64 {
        if !self.options.tether_drag {
            return 0.0;
        }
        let (rho, mu) = self.tether_air(balloon_air, height_m);
        let n = self.options.cylinder_exponent;
        let d = deformed_diameter_m;
        let v = normal_speed_m_per_s;
        let per_m = match drag_piece {
            Some(p) => crate::drag::cylinder_normal_drag_on_piece_n_per_m(p, rho, v, d, mu, n),
            None => crate::drag::cylinder_normal_drag_n_per_m(rho, v, d, mu, n),
        };
        per_m * stretched_length_m
    }

    /// The Reynolds number (Eq 22) of a normal speed `normal_speed_m_per_s` on the tether at
    /// `height_m` [-].
    pub fn tether_reynolds_of_normal_speed(
        &self,
        height_m: f64,
        normal_speed_m_per_s: f64,
        deformed_diameter_m: f64,
        balloon_air: (f64, f64),
    ) -> f64 {
        let (rho, mu) = self.tether_air(balloon_air, height_m);
        crate::drag::reynolds(rho, normal_speed_m_per_s, deformed_diameter_m, mu)
    }

    /// Forces on the balloon with its centre at `centre_height_m` above ground (Eqs 7–13).
    ///
    /// A lifting body ([`crate::body`]) is trimmed first: its lift joins the vertical force
    /// and its drag replaces the sphere's.
    ///
    /// # Errors
    /// [`Error::AltitudeOutOfRange`] outside the troposphere; [`Error::NoStableTrim`] for a
    /// body with no statically stable trim in this wind.
    pub fn balloon_at(&self, centre_height_m: f64) -> Result<BalloonState> {
        let (air, forces) = self.sphere_at(centre_height_m)?;
        let forces = if self.config.body.is_table() {
            let trim = self.trim_of(&air, &forces, centre_height_m)?;
            forces.trimmed(trim.alpha_deg, trim.lift_n, trim.drag_n)
        } else {
            forces
        };
        Ok(BalloonState { air, forces })
    }

    /// The trim of a lifting body whose sphere-law `forces` at `centre_height_m` in `air` are
    /// given ([`crate::body::Body::trim`]).
    ///
    /// # Errors
    /// [`Error::NoStableTrim`].
    fn trim_of(
        &self,
        air: &AirState,
        forces: &BalloonForces,
        centre_height_m: f64,
    ) -> Result<crate::body::Trim> {
        self.config
            .body
            .trim(&self.trim_input_of(air, forces))
            .map_err(|n| Error::NoStableTrim {
                wind_speed_m_per_s: forces.wind_speed_m_per_s,
                altitude_m: centre_height_m,
                alpha_min_deg: n.alpha_min_deg,
                alpha_max_deg: n.alpha_max_deg,
            })
    }

    /// What the trim of this balloon needs with its centre at `centre_height_m` in a wind of
    /// `wind_speed_m_per_s` there (any speed, not the profile's): for `plot trim`'s curves.
    ///
    /// # Errors
    /// [`Error::AltitudeOutOfRange`] outside the troposphere.
    pub fn trim_input(
        &self,
        centre_height_m: f64,
        wind_speed_m_per_s: f64,
    ) -> Result<crate::body::TrimInput> {
        let air = self.atmosphere.at(centre_height_m)?;
        let forces = balloon::forces_in_wind_of(
            self.diameter_m(),
            self.config.balloon_mass_kg(),
            self.options.gravity_m_per_s2,
            &air,
            wind_speed_m_per_s,
        );
        Ok(self.trim_input_of(&air, &forces))
    }

    /// What the trim needs of the sphere-law `forces` in `air`: the dynamic pressure of their
    /// wind, buoyancy, weight and the sphere's drag.
    fn trim_input_of(&self, air: &AirState, forces: &BalloonForces) -> crate::body::TrimInput {
        let v = forces.wind_speed_m_per_s;
        crate::body::TrimInput {
            dynamic_pressure_pa: 0.5 * air.density_kg_per_m3 * v * v,
            diameter_m: self.diameter_m(),
            buoyancy_n: forces.buoyancy_n,
            weight_n: forces.weight_n,
            sphere_drag_n: forces.drag_n,
        }
    }

    /// The trim of a lifting body with its centre at `centre_height_m`; `None` for the
    /// sphere.
    ///
    /// # Errors
    /// As [`Self::balloon_at`].
    pub fn trim_at(&self, centre_height_m: f64) -> Result<Option<crate::body::Trim>> {
        if !self.config.body.is_table() {
            return Ok(None);
        }
        let (air, forces) = self.sphere_at(centre_height_m)?;
        self.trim_of(&air, &forces, centre_height_m).map(Some)
    }

    /// The lowest centre height above which a lifting body has no stable trim, found on a
    /// 25 m grid (and every level of a measured wind) from the ground to `top_m` and bisected
    /// to 1 mm; `None` for the sphere or a body that trims all the way [m above ground].
    ///
    /// # Errors
    /// [`Error::NoStableTrim`] when it has none at the ground (it cannot be launched);
    /// [`Error::AltitudeOutOfRange`] outside the troposphere.
    pub fn trim_ceiling_m(&self, top_m: f64) -> Result<Option<f64>> {
        if !self.config.body.is_table() {
            return Ok(None);
        }
        let lo = 0.5 * self.diameter_m();
        let trims = |h: f64| -> Result<bool> {
            match self.trim_at(h) {
                Ok(_) => Ok(true),
                Err(Error::NoStableTrim { .. }) => Ok(false),
                Err(e) => Err(e),
            }
        };
        self.trim_at(lo)?;
        let mut heights: Vec<f64> = (1..)
            .map(|k| lo + 25.0 * f64::from(k))
            .take_while(|&h| h < top_m)
            .collect();
        if let Some(t) = &self.balloon_wind.table {
            heights.extend(
                t.heights_m()
                    .iter()
                    .copied()
                    .filter(|&h| h > lo && h < top_m),
            );
        }
        heights.push(top_m);
        heights.sort_by(f64::total_cmp);
        let mut below = lo;
        for h in heights {
            if !trims(h)? {
                let (mut a, mut b) = (below, h);
                while b - a > 1e-3 {
                    let m = 0.5 * (a + b);
                    if trims(m)? {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                return Ok(Some(a));
            }
            below = h;
        }
        Ok(None)
    }

    /// Net lift F_B − W_bal with the balloon resting on the ground (centre at D/2) [N].
    ///
    /// # Errors
    /// [`Error::AltitudeOutOfRange`] for a site outside the troposphere.
    pub fn ground_net_lift_n(&self) -> Result<f64> {
        self.still_air_lift_n(0.5 * self.diameter_m())
    }

    /// F_B − W_bal at centre height `h` above ground, with no trim (a body's lift needs wind)
    /// [N].
    fn still_air_lift_n(&self, h: f64) -> Result<f64> {
        Ok(self.sphere_at(h)?.1.static_lift_n())
    }

    /// The air at centre height `centre_height_m` and the forces of Eqs 7–13 on the balloon
    /// there as the paper's sphere (before a body's trim).
    fn sphere_at(&self, centre_height_m: f64) -> Result<(AirState, BalloonForces)> {
        let air = self.atmosphere.at(centre_height_m)?;
        let forces = balloon::forces(
            self.diameter_m(),
            self.config.balloon_mass_kg(),
            self.options.gravity_m_per_s2,
            &air,
            &self.balloon_wind,
            centre_height_m,
        );
        Ok((air, forces))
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
                detail: e.to_string(),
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
            Ok(self.still_air_lift_n(h)? - self.tether_weight_n_per_m * (h - half))
        };
        let top = crate::units::TROPOPAUSE_ALTITUDE_M - self.config.site.ground_altitude_m;
        root::brent(f, half, top, 1e-9, 200)
            .map(|r| r.x)
            .map_err(|e| Error::NoConvergence {
                what: "no-wind maximum altitude".into(),
                detail: match e {
                    numerics::SolveError::NotBracketed { .. } => {
                        format!(
                            "the balloon still lifts its tether at the tropopause (11 km), the \
                             top of the model's atmosphere: the tether (tether.diameter_m = {}, \
                             tether.density_kg_per_m3 = {}) weighs {:.4} N/m, too little for \
                             this balloon (balloon.diameter_m = {})",
                            crate::error::number(self.config.tether.diameter_m),
                            crate::error::number(self.config.tether.density_kg_per_m3),
                            self.tether_weight_n_per_m,
                            crate::error::number(self.diameter_m())
                        )
                    }
                    other => other.to_string(),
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

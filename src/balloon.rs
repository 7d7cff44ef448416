//! The balloon: volume, buoyancy, weight with helium, drag, and its equilibrium with the
//! tether (paper Eqs 7–11).
//!
//! The balloon centre is at height H above ground; the tether is attached at H − D/2, directly
//! below the centre, so the drift of the attachment point is the drift of the centre.

use crate::atmosphere::{AirState, WindProfile};
use crate::drag;

/// Forces on the balloon at one altitude and the tether tension they imply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BalloonForces {
    /// Buoyancy F_B = ρ g V (Eq 10) [N].
    pub buoyancy_n: f64,
    /// Weight W_bal = (m_env + m_load + ρ_He V) g (Eq 9) [N].
    pub weight_n: f64,
    /// Aerodynamic drag F_D = ½ ρ v² A_bal C_D (Eq 11), or a body's from its table [N].
    pub drag_n: f64,
    /// Aerodynamic lift of a body in its trim, perpendicular to the wind (0 for the sphere)
    /// [N].
    pub lift_n: f64,
    /// Net lift F_B − W_bal, plus a body's aerodynamic lift: the vertical force on the
    /// tether at the attachment point [N].
    pub net_lift_n: f64,
    /// Tether tension at the attachment point, T = (F_B − W_bal)/cos θ (Eq 8) [N].
    pub tension_n: f64,
    /// Tether angle from the vertical at the attachment point, θ = atan(F_D/(F_B − W_bal))
    /// (Eq 8) [rad].
    pub angle_rad: f64,
    /// Wind speed at the centre [m/s].
    pub wind_speed_m_per_s: f64,
    /// A body's trim angle of attack (its pitch attitude in a horizontal wind); `None` for
    /// the sphere [deg].
    pub trim_alpha_deg: Option<f64>,
}

impl BalloonForces {
    /// Buoyancy minus weight, F_B − W_bal: the balloon's lift in still air [N].
    pub fn static_lift_n(&self) -> f64 {
        self.buoyancy_n - self.weight_n
    }

    /// The same balloon as a lifting body trimmed at angle of attack `alpha_deg` with
    /// aerodynamic lift `lift_n` and drag `drag_n` (the model trims it): the lift added to the
    /// vertical force, the drag replacing the sphere's, and the top tension and angle of Eq 8
    /// from those.
    pub fn trimmed(self, alpha_deg: f64, lift_n: f64, drag_n: f64) -> Self {
        let net_lift_n = self.static_lift_n() + lift_n;
        Self {
            drag_n,
            lift_n,
            net_lift_n,
            tension_n: net_lift_n.hypot(drag_n),
            angle_rad: drag_n.atan2(net_lift_n),
            trim_alpha_deg: Some(alpha_deg),
            ..self
        }
    }
}

/// Volume of a sphere V = π D³/6 [m³].
pub fn volume_m3(diameter_m: f64) -> f64 {
    std::f64::consts::PI * diameter_m.powi(3) / 6.0
}

/// The balloon's forces at centre height `centre_height_m` above ground in air `air`.
///
/// Eq 8 only holds with positive net lift; for F_B ≤ W_bal the returned tension and angle are
/// those of a balloon pulled down by its tether, which no caller accepts (they check
/// `net_lift_n > 0` first).
pub fn forces(
    diameter_m: f64,
    mass_kg: f64,
    gravity_m_per_s2: f64,
    air: &AirState,
    wind: &WindProfile,
    centre_height_m: f64,
) -> BalloonForces {
    let v = wind.speed_m_per_s(centre_height_m);
    forces_in_wind_of(diameter_m, mass_kg, gravity_m_per_s2, air, v)
}

/// [`forces`] in a wind of speed `v` at the centre (any speed, not a profile's).
pub fn forces_in_wind_of(
    diameter_m: f64,
    mass_kg: f64,
    gravity_m_per_s2: f64,
    air: &AirState,
    v: f64,
) -> BalloonForces {
    let volume = volume_m3(diameter_m);
    let buoyancy_n = air.density_kg_per_m3 * gravity_m_per_s2 * volume;
    let weight_n = (mass_kg + air.helium_density_kg_per_m3 * volume) * gravity_m_per_s2;
    let drag_n = drag::sphere_drag_n(air.density_kg_per_m3, v, diameter_m, air.viscosity_pa_s);
    let net_lift_n = buoyancy_n - weight_n;
    BalloonForces {
        buoyancy_n,
        weight_n,
        drag_n,
        lift_n: 0.0,
        net_lift_n,
        tension_n: net_lift_n.hypot(drag_n),
        angle_rad: drag_n.atan2(net_lift_n),
        wind_speed_m_per_s: v,
        trim_alpha_deg: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::Atmosphere;
    use crate::config::AtmosphereExponents;
    use approx::assert_relative_eq;

    fn wind(v: f64) -> WindProfile {
        WindProfile {
            reference_speed_m_per_s: v,
            reference_height_m: 10.0,
            shear_exponent: 0.2,
            floor_m: 0.1,
            table: None,
            heading: crate::atmosphere::Heading::default(),
        }
    }

    #[test]
    fn buoyancy_is_rho_g_pi_d3_over_6() {
        let air = Atmosphere::new(0.0, AtmosphereExponents::Printed, 9.80665)
            .at(500.0)
            .unwrap();
        let f = forces(5.0, 10.0, 9.80665, &air, &wind(3.0), 500.0);
        assert_relative_eq!(
            f.buoyancy_n,
            air.density_kg_per_m3 * 9.80665 * std::f64::consts::PI * 125.0 / 6.0,
            max_relative = 1e-15
        );
        assert_relative_eq!(volume_m3(5.0), 65.44984694978736, max_relative = 1e-15);
    }

    #[test]
    fn hatasim_balloon_forces_at_863_48_m() {
        // shared/paper/hatasim-code-notes.md §6: F_B 722.6637, W 197.876, F_D 118.4608 N
        let air = Atmosphere::new(0.0, AtmosphereExponents::Derived, 9.8)
            .at(863.48)
            .unwrap();
        let f = forces(5.0, 10.0, 9.8, &air, &wind(3.0), 863.48);
        assert_relative_eq!(f.buoyancy_n, 722.6637, max_relative = 2e-7);
        assert_relative_eq!(f.weight_n, 197.876, max_relative = 2e-6);
        assert_relative_eq!(f.drag_n, 118.4608, max_relative = 2e-6);
    }

    #[test]
    fn no_wind_gives_a_vertical_tether_with_tension_equal_to_net_lift() {
        let air = Atmosphere::new(0.0, AtmosphereExponents::Derived, 9.8)
            .at(100.0)
            .unwrap();
        let f = forces(5.0, 10.0, 9.8, &air, &wind(0.0), 100.0);
        assert_eq!(f.drag_n, 0.0);
        assert_eq!(f.angle_rad, 0.0);
        assert_eq!(f.tension_n, f.net_lift_n);
    }
}

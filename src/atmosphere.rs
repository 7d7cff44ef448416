//! ISA troposphere, helium and Sutherland viscosity (paper Eqs 1–5) and the power-law wind
//! (paper Eq 6).
//!
//! Heights: the functions here take the height **above ground** `height_m`; the atmosphere adds
//! the site's ground altitude to get the altitude above sea level at which Eqs 1–5 are
//! evaluated, while the wind (Eq 6) is a boundary-layer law in the height above ground.
//! Only the troposphere is modelled: altitudes above 11 km above sea level are an error.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::units::*;

/// Source of the ISA exponents of Eqs 2–4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereExponents {
    /// n = g/(R_air·lapse) from the profile's g (HATASIM: 5.253283 / 4.253283).
    Derived,
    /// 5.2561 / 4.2561 as printed in Eqs 2–4.
    Printed,
}

impl AtmosphereExponents {
    /// The TOML's name (`derived`, `printed`).
    pub fn name(self) -> &'static str {
        match self {
            AtmosphereExponents::Derived => "derived",
            AtmosphereExponents::Printed => "printed",
        }
    }
}

/// State of the air (and of helium at the same pressure and temperature) at one height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirState {
    /// Temperature T (Eq 1) [K].
    pub temperature_k: f64,
    /// Pressure P (Eq 2) [Pa].
    pub pressure_pa: f64,
    /// Air density ρ (Eq 3) [kg/m³].
    pub density_kg_per_m3: f64,
    /// Helium density ρ_He (Eq 4) [kg/m³].
    pub helium_density_kg_per_m3: f64,
    /// Dynamic viscosity μ (Eq 5) [Pa·s].
    pub viscosity_pa_s: f64,
}

/// The ISA troposphere above a site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Atmosphere {
    /// Ground altitude above sea level [m].
    pub ground_altitude_m: f64,
    /// Exponent n of P/P₀ = (T/T₀)ⁿ [-].
    pub pressure_exponent: f64,
    /// Exponent of ρ/ρ₀ = (T/T₀)^(n−1) [-].
    pub density_exponent: f64,
}

impl Atmosphere {
    /// The atmosphere above `ground_altitude_m`, with exponents printed in the paper
    /// (5.2561 / 4.2561) or derived as n = g/(R_air·lapse) from `gravity_m_per_s2`.
    pub fn new(
        ground_altitude_m: f64,
        exponents: AtmosphereExponents,
        gravity_m_per_s2: f64,
    ) -> Self {
        let (pressure_exponent, density_exponent) = match exponents {
            AtmosphereExponents::Printed => (PRINTED_PRESSURE_EXPONENT, PRINTED_DENSITY_EXPONENT),
            AtmosphereExponents::Derived => {
                let n = gravity_m_per_s2 / (AIR_GAS_CONSTANT_J_PER_KG_K * LAPSE_RATE_K_PER_M);
                (n, n - 1.0)
            }
        };
        Self {
            ground_altitude_m,
            pressure_exponent,
            density_exponent,
        }
    }

    /// Air and helium at `height_m` above ground.
    ///
    /// - T = T₀ − 0.0065 h (Eq 1), h above sea level
    /// - P = P₀ (T/T₀)ⁿ (Eq 2)
    /// - ρ = ρ₀ (T/T₀)ⁿ⁻¹ (Eq 3)
    /// - ρ_He = P / (R_He T) (Eq 4)
    /// - μ = μ₀ (T/T₀)^1.5 (T₀ + S)/(T + S) (Eq 5, Sutherland)
    ///
    /// # Errors
    /// [`Error::AltitudeOutOfRange`] above the tropopause (11 km above sea level) or below
    /// −500 m above sea level, or for a non-finite height.
    pub fn at(&self, height_m: f64) -> Result<AirState> {
        let altitude_m = self.ground_altitude_m + height_m;
        if !(LOWEST_GROUND_ALTITUDE_M..=TROPOPAUSE_ALTITUDE_M).contains(&altitude_m) {
            return Err(Error::AltitudeOutOfRange {
                altitude_m,
                min_m: LOWEST_GROUND_ALTITUDE_M,
                max_m: TROPOPAUSE_ALTITUDE_M,
            });
        }
        let temperature_k = SEA_LEVEL_TEMPERATURE_K - LAPSE_RATE_K_PER_M * altitude_m;
        let ratio = temperature_k / SEA_LEVEL_TEMPERATURE_K;
        let pressure_pa = SEA_LEVEL_PRESSURE_PA * ratio.powf(self.pressure_exponent);
        Ok(AirState {
            temperature_k,
            pressure_pa,
            density_kg_per_m3: SEA_LEVEL_AIR_DENSITY_KG_PER_M3 * ratio.powf(self.density_exponent),
            helium_density_kg_per_m3: pressure_pa
                / (HELIUM_GAS_CONSTANT_J_PER_KG_K * temperature_k),
            viscosity_pa_s: sutherland_viscosity_pa_s(temperature_k),
        })
    }
}

/// Sutherland's law μ = μ₀ (T/T₀)^1.5 (T₀ + S)/(T + S) (paper Eq 5) [Pa·s].
pub fn sutherland_viscosity_pa_s(temperature_k: f64) -> f64 {
    let t0 = SEA_LEVEL_TEMPERATURE_K;
    SEA_LEVEL_VISCOSITY_PA_S * (temperature_k / t0).powf(1.5) * (t0 + SUTHERLAND_CONSTANT_K)
        / (temperature_k + SUTHERLAND_CONSTANT_K)
}

/// A measured wind profile: speeds at heights above ground, linear in height between points,
/// the first point's speed below it and the last point's above it. A profile whose directions
/// turn with height is held as its velocity components instead (east, north: towards where
/// the wind blows), each linear in height between points (not speed and angle), and its speed
/// is the length of that vector.
#[derive(Debug, Clone, PartialEq)]
pub struct WindTable {
    heights_m: Vec<f64>,
    speeds_m_per_s: Vec<f64>,
    /// The velocity components at the points, for a profile that turns.
    components: Option<Components>,
}

/// Velocity components at a profile's points [m/s].
#[derive(Debug, Clone, PartialEq)]
struct Components {
    east_m_per_s: Vec<f64>,
    north_m_per_s: Vec<f64>,
}

/// The unit vector (east, north) towards which a wind from `from_deg` (clockwise from north)
/// blows: (−sin ψ, −cos ψ).
pub fn downwind(from_deg: f64) -> [f64; 2] {
    // the compass points exactly (sin 270° in floating point is not −1 and cos not 0)
    let quarter = from_deg / 90.0;
    if quarter.fract() == 0.0 {
        return match quarter.rem_euclid(4.0) as u8 {
            0 => [0.0, -1.0],
            1 => [-1.0, 0.0],
            2 => [0.0, 1.0],
            _ => [1.0, 0.0],
        };
    }
    let (s, c) = from_deg.to_radians().sin_cos();
    [-s, -c]
}

/// The velocity (east, north) of a wind of speed `speed_m_per_s` from `from_deg`:
/// u = −s sin ψ, v = −s cos ψ [m/s].
pub fn velocity_m_per_s(speed_m_per_s: f64, from_deg: f64) -> [f64; 2] {
    let [e, n] = downwind(from_deg);
    [speed_m_per_s * e, speed_m_per_s * n]
}

/// The bearing of the horizontal vector (`east_m`, `north_m`) clockwise from north, within
/// [0, 360) [deg]; 0 for the zero vector.
pub fn bearing_deg(east_m: f64, north_m: f64) -> f64 {
    if east_m == 0.0 && north_m == 0.0 {
        return 0.0;
    }
    let b = east_m.atan2(north_m).to_degrees();
    if b < 0.0 {
        (b + 360.0) % 360.0
    } else {
        b
    }
}

impl WindTable {
    /// The profile through `heights_m` (strictly increasing, ≥ 0) and `speeds_m_per_s` (as
    /// many, finite, ≥ 0); [`crate::config::Config::validate`] checks both.
    pub fn new(heights_m: &[f64], speeds_m_per_s: &[f64]) -> Self {
        Self {
            heights_m: heights_m.to_vec(),
            speeds_m_per_s: speeds_m_per_s.to_vec(),
            components: None,
        }
    }

    /// The profile with the directions the wind blows from at its points
    /// (`directions_deg`, as many): held as velocity components when the directions of its
    /// moving levels differ (the wind turns), as speeds alone otherwise (a calm level's
    /// direction means nothing).
    pub fn with_directions(
        heights_m: &[f64],
        speeds_m_per_s: &[f64],
        directions_deg: &[f64],
    ) -> Self {
        let mut t = Self::new(heights_m, speeds_m_per_s);
        if directions_deg.len() == speeds_m_per_s.len() && turning(speeds_m_per_s, directions_deg) {
            let (east, north) = speeds_m_per_s
                .iter()
                .zip(directions_deg)
                .map(|(&s, &d)| {
                    let [e, n] = velocity_m_per_s(s, d);
                    (e, n)
                })
                .unzip();
            t.components = Some(Components {
                east_m_per_s: east,
                north_m_per_s: north,
            });
        }
        t
    }

    /// Whether the profile's direction changes with height.
    pub fn turns(&self) -> bool {
        self.components.is_some()
    }

    /// Wind speed at `height_m` above ground [m/s].
    pub fn speed_m_per_s(&self, height_m: f64) -> f64 {
        self.speed_on_piece_m_per_s(self.piece(height_m), height_m)
    }

    /// The piece of the profile that holds `height_m`: 0 below the first point, k between
    /// points k − 1 and k (h[k−1] ≤ height < h[k]), n (the number of points) at and above the
    /// last.
    pub fn piece(&self, height_m: f64) -> usize {
        self.heights_m.partition_point(|&x| x <= height_m)
    }

    /// The heights that bound piece `piece` (below, above; infinite past the ends) [m].
    pub fn piece_bounds_m(&self, piece: usize) -> (f64, f64) {
        let h = &self.heights_m;
        let lo = piece
            .checked_sub(1)
            .and_then(|k| h.get(k))
            .copied()
            .unwrap_or(f64::NEG_INFINITY);
        (lo, h.get(piece).copied().unwrap_or(f64::INFINITY))
    }

    /// The value of piece `piece`'s formula through `values` at `height_m`, the piece extended
    /// past its ends (constant below the first point and above the last, the line through its
    /// two points between).
    fn on_piece(&self, values: &[f64], piece: usize, height_m: f64) -> f64 {
        let h = &self.heights_m;
        let n = h.len();
        if n == 0 {
            return 0.0;
        }
        if piece == 0 {
            return values[0];
        }
        if piece >= n {
            return values[n - 1];
        }
        let k = piece; // h[k-1] ≤ height < h[k]
        let w = (height_m - h[k - 1]) / (h[k] - h[k - 1]);
        values[k - 1] + w * (values[k] - values[k - 1])
    }

    /// The speed of piece `piece`'s formula at `height_m` [m/s], the piece extended past its
    /// ends (constant below the first point and above the last, the line through its two
    /// points between): what an integrator that keeps to one piece per step evaluates. For a
    /// turning profile, the length of [`Self::velocity_on_piece_m_per_s`].
    pub fn speed_on_piece_m_per_s(&self, piece: usize, height_m: f64) -> f64 {
        match &self.components {
            None => self.on_piece(&self.speeds_m_per_s, piece, height_m),
            Some(_) => {
                let [e, n] = self.velocity_on_piece_m_per_s(piece, height_m);
                (e * e + n * n).sqrt()
            }
        }
    }

    /// The velocity (east, north) of piece `piece` at `height_m` for a turning profile, each
    /// component linear in height as [`Self::speed_on_piece_m_per_s`] [m/s]; for a profile
    /// that does not turn, (speed, 0) (its direction is the wind's [`Heading`]).
    pub(crate) fn velocity_on_piece_m_per_s(&self, piece: usize, height_m: f64) -> [f64; 2] {
        let Some(c) = &self.components else {
            return [self.on_piece(&self.speeds_m_per_s, piece, height_m), 0.0];
        };
        let (h, e, n) = (&self.heights_m, &c.east_m_per_s, &c.north_m_per_s);
        let last = h.len().saturating_sub(1);
        if h.is_empty() {
            return [0.0, 0.0];
        }
        if piece == 0 {
            return [e[0], n[0]];
        }
        if piece > last {
            return [e[last], n[last]];
        }
        // both components on one weight (the march evaluates this at every step stage)
        let k = piece;
        let w = (height_m - h[k - 1]) / (h[k] - h[k - 1]);
        [
            e[k - 1] + w * (e[k] - e[k - 1]),
            n[k - 1] + w * (n[k] - n[k - 1]),
        ]
    }

    /// The heights of the profile's points [m above ground], where its slope changes.
    pub fn heights_m(&self) -> &[f64] {
        &self.heights_m
    }

    /// The highest point of the profile [m above ground]: above it the wind is its speed there.
    pub fn top_m(&self) -> f64 {
        self.heights_m.last().copied().unwrap_or(0.0)
    }
}

/// Whether the levels that move (speed > 0) blow from more than one direction.
fn turning(speeds_m_per_s: &[f64], directions_deg: &[f64]) -> bool {
    let mut moving = speeds_m_per_s
        .iter()
        .zip(directions_deg)
        .filter(|(&s, _)| s > 0.0)
        .map(|(_, &d)| d.rem_euclid(360.0));
    match moving.next() {
        Some(first) => moving.any(|d| d != first),
        None => false,
    }
}

/// The direction of a wind that does not come from a turning table: where it blows from at
/// the ground, and how that turns with height (a veer, clockwise looking down, as the
/// boundary layer turns the wind; negative backs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heading {
    /// The direction the wind blows from at the ground [deg clockwise from north].
    pub from_deg: f64,
    /// The turn of that direction with height [deg per km], clockwise positive.
    pub veer_deg_per_km: f64,
}

impl Default for Heading {
    /// From the west (270°), no veer: the drift points east.
    fn default() -> Self {
        Self {
            from_deg: 270.0,
            veer_deg_per_km: 0.0,
        }
    }
}

impl Heading {
    /// The direction the wind blows from at `height_m` [deg].
    pub fn from_at_deg(&self, height_m: f64) -> f64 {
        self.from_deg + self.veer_deg_per_km * height_m * 1e-3
    }
}

/// The wind at a height: the power-law boundary layer v(h) = v_ref (max(h, h_floor)/h_ref)^α
/// (paper Eq 6; the floor is HATASIM's, 0.1 m, or 0 for the `paper` profile), or a measured
/// table ([`WindTable`], with the same floor); and its direction, [`Heading`] or the table's.
#[derive(Debug, Clone, PartialEq)]
pub struct WindProfile {
    /// v_ref [m/s].
    pub reference_speed_m_per_s: f64,
    /// h_ref [m above ground].
    pub reference_height_m: f64,
    /// α [-].
    pub shear_exponent: f64,
    /// Heights below this are taken at this height [m above ground].
    pub floor_m: f64,
    /// A measured profile used instead of the power law, if any.
    pub table: Option<std::sync::Arc<WindTable>>,
    /// The direction, unless the table turns (its own directions then).
    pub heading: Heading,
}

impl WindProfile {
    /// Wind speed at `height_m` above ground [m/s]; for the power law, 0 at or below the
    /// ground when the floor is 0.
    pub fn speed_m_per_s(&self, height_m: f64) -> f64 {
        let h = height_m.max(self.floor_m);
        if let Some(t) = &self.table {
            return t.speed_m_per_s(h);
        }
        if h <= 0.0 || self.reference_speed_m_per_s == 0.0 {
            return 0.0;
        }
        self.reference_speed_m_per_s * (h / self.reference_height_m).powf(self.shear_exponent)
    }

    /// Whether the wind's direction changes with height: a table whose directions turn, or
    /// a veer. A wind that does not turn is planar: the tether hangs in the vertical plane of
    /// [`Self::planar_downwind`].
    pub fn turns(&self) -> bool {
        match &self.table {
            Some(t) if t.turns() => true,
            _ => self.heading.veer_deg_per_km != 0.0,
        }
    }

    /// The unit vector (east, north) the drift of a wind that does not turn points along.
    pub fn planar_downwind(&self) -> [f64; 2] {
        downwind(self.heading.from_deg)
    }

    /// The velocity (east, north) at `height_m` [m/s] (after the floor), on piece `piece` of
    /// a measured profile (extended past its ends), as [`Self::speed_on_piece_m_per_s`].
    pub fn velocity_on_piece_m_per_s(&self, piece: usize, height_m: f64) -> [f64; 2] {
        let h = height_m.max(self.floor_m);
        match &self.table {
            Some(t) if t.turns() => t.velocity_on_piece_m_per_s(piece, h),
            _ => velocity_m_per_s(
                self.speed_on_piece_m_per_s(piece, height_m),
                self.heading.from_at_deg(h),
            ),
        }
    }

    /// The velocity (east, north) at `height_m` [m/s].
    pub fn velocity_m_per_s(&self, height_m: f64) -> [f64; 2] {
        self.velocity_on_piece_m_per_s(self.piece(height_m), height_m)
    }

    /// The unit vector (east, north) the wind at `height_m` blows towards; for a calm height
    /// of a turning table, the direction of the nearest moving level below or above (what a
    /// zero drag is multiplied by does not matter, but it must be a direction).
    pub fn downwind_at(&self, height_m: f64) -> [f64; 2] {
        let [e, n] = self.velocity_m_per_s(height_m);
        let s = (e * e + n * n).sqrt();
        if s > 0.0 {
            return [e / s, n / s];
        }
        match &self.table {
            Some(t) if t.turns() => {
                let probe = t
                    .heights_m()
                    .iter()
                    .map(|&h| self.velocity_m_per_s(h))
                    .find(|v| v[0] != 0.0 || v[1] != 0.0)
                    .unwrap_or([0.0, 1.0]);
                let s = (probe[0] * probe[0] + probe[1] * probe[1]).sqrt();
                [probe[0] / s, probe[1] / s]
            }
            _ => downwind(self.heading.from_at_deg(height_m.max(self.floor_m))),
        }
    }

    /// The piece of a measured profile that holds `height_m` (after the floor; see
    /// [`WindTable::piece`]); 0 for the power law, one smooth piece above its floor.
    pub fn piece(&self, height_m: f64) -> usize {
        self.table
            .as_ref()
            .map_or(0, |t| t.piece(height_m.max(self.floor_m)))
    }

    /// The heights that bound piece `piece` [m above ground]; unbounded for the power law.
    pub fn piece_bounds_m(&self, piece: usize) -> (f64, f64) {
        self.table
            .as_ref()
            .map_or((f64::NEG_INFINITY, f64::INFINITY), |t| {
                t.piece_bounds_m(piece)
            })
    }

    /// The heights where a measured profile's slope changes [m above ground] (its points);
    /// none for the power law, smooth above its floor.
    pub fn levels_m(&self) -> &[f64] {
        self.table.as_ref().map_or(&[], |t| t.heights_m())
    }

    /// [`Self::speed_m_per_s`] on piece `piece` of a measured profile, extended past its ends
    /// ([`WindTable::speed_on_piece_m_per_s`]); the power law as always.
    pub fn speed_on_piece_m_per_s(&self, piece: usize, height_m: f64) -> f64 {
        match &self.table {
            Some(t) => t.speed_on_piece_m_per_s(piece, height_m.max(self.floor_m)),
            None => self.speed_m_per_s(height_m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn isa() -> Atmosphere {
        Atmosphere::new(0.0, AtmosphereExponents::Printed, STANDARD_GRAVITY_M_PER_S2)
    }

    #[test]
    fn sea_level_is_the_reference_state() {
        let a = isa().at(0.0).unwrap();
        assert_eq!(a.temperature_k, 288.15);
        assert_eq!(a.pressure_pa, 101_325.0);
        assert_eq!(a.density_kg_per_m3, 1.225);
        assert_eq!(a.viscosity_pa_s, 1.79e-5);
        // helium at sea level: P0 / (R_He T0)
        assert_relative_eq!(a.helium_density_kg_per_m3, 0.169302, max_relative = 1e-5);
    }

    #[test]
    fn eleven_km_matches_isa_tables() {
        // ISA 1976 at 11 000 m: 216.65 K, 22 632 Pa, 0.36392 kg/m³ (tables, 4-5 digits)
        let a = isa().at(11_000.0).unwrap();
        assert_relative_eq!(a.temperature_k, 216.65, max_relative = 1e-12);
        assert_relative_eq!(a.pressure_pa, 22_632.0, max_relative = 2e-4);
        assert_relative_eq!(a.density_kg_per_m3, 0.36392, max_relative = 5e-4);
    }

    #[test]
    fn hatasim_samples_are_reproduced() {
        // shared/paper/hatasim-code-notes.md §2, exponent 9.8/(287·0.0065) = 5.253283
        let atm = Atmosphere::new(0.0, AtmosphereExponents::Derived, 9.8);
        assert_relative_eq!(atm.pressure_exponent, 5.253283, max_relative = 1e-6);
        let a = atm.at(1000.0).unwrap();
        assert_relative_eq!(a.density_kg_per_m3, 1.111708, max_relative = 1e-6);
        assert_relative_eq!(a.helium_density_kg_per_m3, 0.153644, max_relative = 1e-5);
        assert_relative_eq!(a.viscosity_pa_s, 1.758454e-5, max_relative = 1e-6);
        // paper exponent 4.2561 at 1000 m: 1.111637
        assert_relative_eq!(
            isa().at(1000.0).unwrap().density_kg_per_m3,
            1.111637,
            max_relative = 1e-6
        );
    }

    #[test]
    fn above_the_tropopause_is_an_error_naming_the_altitude() {
        let e = isa().at(11_500.0).unwrap_err().to_string();
        assert!(e.contains("11500.0 m above sea level"), "{e}");
        let site = Atmosphere::new(2000.0, AtmosphereExponents::Printed, 9.80665);
        assert!(site.at(9500.0).is_err());
        assert!(site.at(8500.0).is_ok());
        assert!(isa().at(f64::NAN).is_err());
    }

    #[test]
    fn wind_follows_the_power_law_with_its_floor() {
        let w = WindProfile {
            reference_speed_m_per_s: 3.0,
            reference_height_m: 10.0,
            shear_exponent: 0.2,
            floor_m: 0.1,
            table: None,
            heading: Heading::default(),
        };
        assert_eq!(w.speed_m_per_s(10.0), 3.0);
        assert_relative_eq!(
            w.speed_m_per_s(1000.0),
            3.0 * 100f64.powf(0.2),
            max_relative = 1e-14
        );
        assert_eq!(w.speed_m_per_s(-1.0), w.speed_m_per_s(0.1));
        let bare = WindProfile { floor_m: 0.0, ..w };
        assert_eq!(bare.speed_m_per_s(0.0), 0.0);
    }

    #[test]
    fn a_table_is_linear_between_its_points_and_flat_beyond_its_ends() {
        let t = WindTable::new(&[10.0, 100.0, 1000.0], &[2.0, 5.0, 8.0]);
        assert_eq!(t.speed_m_per_s(0.0), 2.0);
        assert_eq!(t.speed_m_per_s(10.0), 2.0);
        assert_relative_eq!(t.speed_m_per_s(55.0), 3.5, max_relative = 1e-15);
        assert_eq!(t.speed_m_per_s(100.0), 5.0);
        assert_relative_eq!(t.speed_m_per_s(550.0), 6.5, max_relative = 1e-15);
        assert_eq!(t.speed_m_per_s(5000.0), 8.0);
        assert_eq!(t.top_m(), 1000.0);
        // through a profile the floor still applies
        let w = WindProfile {
            reference_speed_m_per_s: 3.0,
            reference_height_m: 10.0,
            shear_exponent: 0.2,
            floor_m: 0.1,
            table: Some(std::sync::Arc::new(WindTable::new(
                &[0.0, 1.0],
                &[0.0, 1.0],
            ))),
            heading: Heading::default(),
        };
        assert_relative_eq!(w.speed_m_per_s(0.0), 0.1, max_relative = 1e-15);
        assert_relative_eq!(w.speed_m_per_s(0.5), 0.5, max_relative = 1e-15);
    }

    #[test]
    fn a_table_piece_is_its_speed_inside_and_its_line_extended_outside() {
        let t = WindTable::new(&[0.0, 100.0, 300.0], &[2.0, 4.0, 1.0]);
        for h in [-5.0, 0.0, 50.0, 99.9, 100.0, 250.0, 300.0, 900.0] {
            let p = t.piece(h);
            let (lo, hi) = t.piece_bounds_m(p);
            assert!(lo <= h && h < hi, "{h} in piece {p} = [{lo}, {hi})");
            assert_eq!(t.speed_on_piece_m_per_s(p, h), t.speed_m_per_s(h), "{h}");
        }
        // piece 1 (0–100 m) extended: the line through (0, 2) and (100, 4)
        assert_relative_eq!(
            t.speed_on_piece_m_per_s(1, 150.0),
            5.0,
            max_relative = 1e-15
        );
        assert_eq!(t.speed_on_piece_m_per_s(0, 50.0), 2.0);
        assert_eq!(t.speed_on_piece_m_per_s(3, 10.0), 1.0);
        assert_eq!(t.piece_bounds_m(0), (f64::NEG_INFINITY, 0.0));
        assert_eq!(t.piece_bounds_m(3), (300.0, f64::INFINITY));
    }
}

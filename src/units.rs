//! SI constants of the model, each with its unit in the name.
//!
//! The values are those of the reference paper (Ni et al. 2025, section 2 and Table 1) and of
//! the authors' HATASIM tool (`shared/paper/hatasim-code-notes.md` §1). Everything in aerostat is
//! SI; conversions to other units happen only at the edges (none are offered today).

/// Sea-level reference temperature T₀ of the ISA troposphere (paper Eq 1) [K].
pub const SEA_LEVEL_TEMPERATURE_K: f64 = 288.15;
/// Sea-level pressure P₀ (paper Eq 2) [Pa].
pub const SEA_LEVEL_PRESSURE_PA: f64 = 101_325.0;
/// Sea-level air density ρ₀ (paper Eq 3) [kg/m³].
pub const SEA_LEVEL_AIR_DENSITY_KG_PER_M3: f64 = 1.225;
/// Tropospheric temperature lapse rate (paper Eq 1) [K/m].
pub const LAPSE_RATE_K_PER_M: f64 = 0.0065;
/// Specific gas constant of air used by HATASIM to derive the ISA exponents [J/(kg·K)].
pub const AIR_GAS_CONSTANT_J_PER_KG_K: f64 = 287.0;
/// Specific gas constant of helium (paper Eq 4) [J/(kg·K)].
pub const HELIUM_GAS_CONSTANT_J_PER_KG_K: f64 = 2077.0;
/// Reference dynamic viscosity μ₀ of air at T₀ (paper Eq 5) [Pa·s].
pub const SEA_LEVEL_VISCOSITY_PA_S: f64 = 1.79e-5;
/// Sutherland constant S of air (paper Eq 5) [K].
pub const SUTHERLAND_CONSTANT_K: f64 = 110.4;
/// Pressure exponent as printed in paper Eqs 2 and 4 [-].
pub const PRINTED_PRESSURE_EXPONENT: f64 = 5.2561;
/// Density exponent as printed in paper Eq 3 [-].
pub const PRINTED_DENSITY_EXPONENT: f64 = 4.2561;
/// Standard gravity (the `paper` profile) [m/s²].
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.80665;
/// Gravity hard-coded in HATASIM (the `hatasim` profile) [m/s²].
pub const HATASIM_GRAVITY_M_PER_S2: f64 = 9.8;
/// Upper limit of the troposphere, the only layer the model covers [m above sea level].
pub const TROPOPAUSE_ALTITUDE_M: f64 = 11_000.0;
/// Lowest altitude accepted for the ground (Dead Sea shore is ≈ −430 m) [m above sea level].
pub const LOWEST_GROUND_ALTITUDE_M: f64 = -500.0;

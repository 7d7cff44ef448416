//! Heights of sounding levels given by pressure alone: the hypsometric equation.
//!
//! A radiosonde file gives a geopotential height (GPH) at the surface (sometimes), at the
//! mandatory levels and at some significant levels; most of its wind levels carry a pressure
//! and no height. Between two levels of pressure p₁ > p₂ the hydrostatic equation with the gas
//! law gives the thickness in geopotential metres (Wallace & Hobbs, *Atmospheric Science*,
//! 2nd ed., Eq. 3.29):
//!
//! ```text
//! Z₂ − Z₁ = (R_d / g₀) ∫ T_v d(ln p)   from p₂ to p₁,
//! ```
//!
//! with T_v the virtual temperature (Eq. 3.16, `T / (1 − (e/p)(1 − ε))`, e the vapour pressure
//! at the dew point by Bolton's (1980) Eq. 10, or the relative humidity times the saturation
//! pressure at T), g₀ = 9.80665 m/s² and R_d = 287.05 J/(kg K). With T_v linear in ln p between
//! neighbouring levels the integral is the trapezoid rule, exactly.
//!
//! How a sounding's levels are filled:
//! - temperature and dew-point depression are interpolated linearly in ln p to levels that lack
//!   them, between levels that have them (never extrapolated); a level without a dew point is
//!   taken dry (T_v = T);
//! - between two *anchors* (levels that have both a pressure and a height) the heights are
//!   integrated upward from the lower anchor, and the misfit at the upper one spread linearly in
//!   ln p, so both anchors keep their heights; where some level between them has no temperature,
//!   the height is interpolated linearly in ln p between the anchors instead;
//! - beyond the outermost anchors the integration continues (without a correction) as far as
//!   the temperature reaches;
//! - heights stay geopotential metres, as the file's GPH are: nothing is converted.

use crate::units::STANDARD_GRAVITY_M_PER_S2;

/// The gas constant of dry air used with soundings [J/(kg K)] (WMO; the paper's atmosphere
/// rounds it to [`crate::units::AIR_GAS_CONSTANT_J_PER_KG_K`]).
pub const DRY_AIR_GAS_CONSTANT_J_PER_KG_K: f64 = 287.05;

/// The gas constant of water vapour [J/(kg K)].
pub const WATER_VAPOUR_GAS_CONSTANT_J_PER_KG_K: f64 = 461.5;

/// 0 °C in kelvin.
const ZERO_CELSIUS_K: f64 = 273.15;

/// One level as the hypsometric fill sees it: pressure [Pa], height [gpm], temperature and
/// dew point [°C], each when known. `height_m` is filled in; `computed` says it was.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Column {
    /// Pressure [Pa].
    pub pressure_pa: Option<f64>,
    /// Geopotential height [gpm above sea level].
    pub height_m: Option<f64>,
    /// Temperature [°C].
    pub temperature_c: Option<f64>,
    /// Dew point [°C].
    pub dew_point_c: Option<f64>,
    /// Whether `height_m` was computed here (it was missing).
    pub computed: bool,
}

/// Saturation vapour pressure over water at `t_c` [°C], in Pa (Bolton 1980, Eq. 10).
pub fn saturation_vapour_pressure_pa(t_c: f64) -> f64 {
    611.2 * (17.67 * t_c / (t_c + 243.5)).exp()
}

/// The dew point [°C] of air at `t_c` [°C] and relative humidity `rh_percent`: Bolton's
/// Eq. 10 inverted (None for a humidity that is not positive).
pub fn dew_point_c(t_c: f64, rh_percent: f64) -> Option<f64> {
    if !(rh_percent > 0.0 && rh_percent.is_finite()) {
        return None;
    }
    let e = rh_percent.min(100.0) / 100.0 * saturation_vapour_pressure_pa(t_c);
    let a = (e / 611.2).ln();
    Some(243.5 * a / (17.67 - a))
}

/// Virtual temperature [K] at pressure `p_pa`, temperature `t_c` and dew point `td_c`
/// (None: dry) (Wallace & Hobbs Eq. 3.16).
pub fn virtual_temperature_k(p_pa: f64, t_c: f64, td_c: Option<f64>) -> f64 {
    let t = t_c + ZERO_CELSIUS_K;
    let Some(td) = td_c else { return t };
    let epsilon = DRY_AIR_GAS_CONSTANT_J_PER_KG_K / WATER_VAPOUR_GAS_CONSTANT_J_PER_KG_K;
    let e = saturation_vapour_pressure_pa(td.min(t_c)).min(p_pa);
    t / (1.0 - e / p_pa * (1.0 - epsilon))
}

/// The thickness [gpm] from pressure `p1` to `p2` with virtual temperatures `tv1`, `tv2` [K]
/// linear in ln p between them (trapezoid of Eq. 3.29: exact for that profile).
pub fn thickness_m(p1_pa: f64, tv1_k: f64, p2_pa: f64, tv2_k: f64) -> f64 {
    DRY_AIR_GAS_CONSTANT_J_PER_KG_K / STANDARD_GRAVITY_M_PER_S2
        * 0.5
        * (tv1_k + tv2_k)
        * (p1_pa / p2_pa).ln()
}

/// Values known at some points of `x` filled linearly in x between them (not beyond).
fn interpolated(x: &[f64], v: &[Option<f64>]) -> Vec<Option<f64>> {
    let known: Vec<usize> = (0..v.len()).filter(|&k| v[k].is_some()).collect();
    let mut out = v.to_vec();
    for w in known.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (va, vb) = (v[a].unwrap_or(0.0), v[b].unwrap_or(0.0));
        for k in a + 1..b {
            let f = if x[b] != x[a] {
                (x[k] - x[a]) / (x[b] - x[a])
            } else {
                0.0
            };
            out[k] = Some(va + f * (vb - va));
        }
    }
    out
}

/// Fill the missing heights of `levels` that have a pressure (the module's rules); levels
/// without a pressure are left as they are. Returns how many heights were computed.
pub fn fill_heights(levels: &mut [Column]) -> usize {
    // the levels with a pressure, from the highest pressure (the lowest level) up
    let mut order: Vec<usize> = (0..levels.len())
        .filter(|&k| {
            levels[k]
                .pressure_pa
                .is_some_and(|p| p.is_finite() && p > 0.0)
        })
        .collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (levels[a].pressure_pa, levels[b].pressure_pa);
        pb.partial_cmp(&pa).unwrap_or(std::cmp::Ordering::Equal)
    });
    let n = order.len();
    if n == 0 {
        return 0;
    }
    let p: Vec<f64> = order
        .iter()
        .map(|&k| levels[k].pressure_pa.unwrap_or(1.0))
        .collect();
    let x: Vec<f64> = p.iter().map(|p| p.ln()).collect();
    let t = interpolated(
        &x,
        &order
            .iter()
            .map(|&k| levels[k].temperature_c)
            .collect::<Vec<_>>(),
    );
    let depression = interpolated(
        &x,
        &order
            .iter()
            .map(|&k| {
                let l = &levels[k];
                Some(l.temperature_c? - l.dew_point_c?)
            })
            .collect::<Vec<_>>(),
    );
    let tv: Vec<Option<f64>> = (0..n)
        .map(|i| {
            let t = t[i]?;
            Some(virtual_temperature_k(p[i], t, depression[i].map(|d| t - d)))
        })
        .collect();
    let mut z: Vec<Option<f64>> = order.iter().map(|&k| levels[k].height_m).collect();
    let anchors: Vec<usize> = (0..n).filter(|&i| z[i].is_some()).collect();
    if anchors.is_empty() {
        return 0;
    }
    let step =
        |i: usize, j: usize| -> Option<f64> { Some(thickness_m(p[i], tv[i]?, p[j], tv[j]?)) };
    // between anchors
    for w in anchors.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b == a + 1 {
            continue;
        }
        let (za, zb) = (z[a].unwrap_or(0.0), z[b].unwrap_or(0.0));
        let mut integrated = vec![za; b - a + 1];
        let mut whole = true;
        for i in a..b {
            match step(i, i + 1) {
                Some(dz) => integrated[i + 1 - a] = integrated[i - a] + dz,
                None => {
                    whole = false;
                    break;
                }
            }
        }
        let span = x[a] - x[b];
        for i in a + 1..b {
            let f = if span != 0.0 {
                (x[a] - x[i]) / span
            } else {
                0.0
            };
            z[i] = Some(if whole {
                integrated[i - a] + f * (zb - integrated[b - a])
            } else {
                za + f * (zb - za)
            });
        }
    }
    // above the highest anchor and below the lowest, as far as the temperature reaches
    let (first, last) = (anchors[0], anchors[anchors.len() - 1]);
    for i in last..n - 1 {
        match (z[i], step(i, i + 1)) {
            (Some(zi), Some(dz)) => z[i + 1] = Some(zi + dz),
            _ => break,
        }
    }
    for i in (1..=first).rev() {
        match (z[i], step(i - 1, i)) {
            (Some(zi), Some(dz)) => z[i - 1] = Some(zi - dz),
            _ => break,
        }
    }
    let mut computed = 0;
    for (i, &k) in order.iter().enumerate() {
        if levels[k].height_m.is_none() {
            if let Some(h) = z[i] {
                levels[k].height_m = Some(h);
                levels[k].computed = true;
                computed += 1;
            }
        }
    }
    computed
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn level(p_hpa: f64, z: Option<f64>, t: Option<f64>, td: Option<f64>) -> Column {
        Column {
            pressure_pa: Some(p_hpa * 100.0),
            height_m: z,
            temperature_c: t,
            dew_point_c: td,
            computed: false,
        }
    }

    /// By hand: 1000 → 900 hPa, dry, 15 °C and 5 °C. Z = (287.05 / 9.80665) × ½ (288.15 +
    /// 278.15) × ln(1000/900) = 29.270954 × 283.15 × 0.105360516 = 873.2354 m above 100 m.
    #[test]
    fn two_dry_levels_are_the_trapezoid_of_the_hypsometric_equation() {
        let mut l = [
            level(1000.0, Some(100.0), Some(15.0), None),
            level(900.0, None, Some(5.0), None),
        ];
        assert_eq!(fill_heights(&mut l), 1);
        let by_hand = 100.0 + 287.05 / 9.80665 * 283.15 * (1000.0f64 / 900.0).ln();
        assert_relative_eq!(l[1].height_m.unwrap(), by_hand, max_relative = 1e-12);
        assert_relative_eq!(l[1].height_m.unwrap(), 973.2354, epsilon = 1e-3);
        assert!(l[1].computed && !l[0].computed);
    }

    /// Moisture raises T_v: at 1000 hPa, 20 °C and a dew point of 20 °C, e = 611.2 ×
    /// exp(17.67 × 20 / 263.5) = 2336.9 Pa (Bolton) and T_v = 293.15 / (1 − 0.023369 × 0.378)
    /// = 295.76 K (Wallace & Hobbs' rule of thumb:
    /// T_v − T ≈ T q / 6 with q ≈ 14.7 g/kg, 2.6 K).
    #[test]
    fn the_virtual_temperature_of_saturated_air_is_warmer_by_the_vapour() {
        let e = saturation_vapour_pressure_pa(20.0);
        assert_relative_eq!(e, 2336.947, epsilon = 1e-3);
        let tv = virtual_temperature_k(100_000.0, 20.0, Some(20.0));
        let eps = 287.05 / 461.5;
        assert_relative_eq!(
            tv,
            293.15 / (1.0 - e / 1e5 * (1.0 - eps)),
            max_relative = 1e-12
        );
        assert!((tv - 293.15 - 2.6).abs() < 0.1, "{tv}");
        // the dew point from a relative humidity inverts the same formula
        let td = dew_point_c(20.0, 50.0).unwrap();
        assert_relative_eq!(
            saturation_vapour_pressure_pa(td),
            0.5 * e,
            max_relative = 1e-12
        );
        assert_eq!(dew_point_c(20.0, 0.0), None);
    }

    /// An anchor above the integrated level keeps its height; the misfit is spread in ln p
    /// (a level halfway in ln p takes half of it).
    #[test]
    fn the_misfit_between_two_anchors_is_spread_linearly_in_ln_p() {
        let (p0, p2) = (1000.0f64, 810.0f64);
        let p1 = (p0 * p2).sqrt(); // halfway in ln p
        let t = 10.0;
        let dz = |a: f64, b: f64| 287.05 / 9.80665 * (t + 273.15) * (a / b).ln();
        let z2 = dz(p0, p2) + 40.0; // the file's upper height is 40 m above the integral
        let mut l = [
            level(p0, Some(0.0), Some(t), None),
            level(p1, None, Some(t), None),
            level(p2, Some(z2), Some(t), None),
        ];
        fill_heights(&mut l);
        assert_relative_eq!(
            l[1].height_m.unwrap(),
            dz(p0, p1) + 20.0,
            max_relative = 1e-12
        );
        assert_eq!(l[2].height_m, Some(z2));
    }

    /// Without a temperature the height is linear in ln p between the anchors; with no
    /// anchor nothing is computed; a level without a pressure is left alone.
    #[test]
    fn without_temperatures_heights_are_interpolated_in_ln_p() {
        let mut l = [
            level(1000.0, Some(100.0), None, None),
            level(900.0, None, None, None),
            level(800.0, Some(1900.0), None, None),
            Column {
                height_m: None,
                ..Default::default()
            },
        ];
        assert_eq!(fill_heights(&mut l), 1);
        let f = (1000.0f64 / 900.0).ln() / (1000.0f64 / 800.0).ln();
        assert_relative_eq!(
            l[1].height_m.unwrap(),
            100.0 + f * 1800.0,
            max_relative = 1e-12
        );
        assert_eq!(l[3].height_m, None);
        let mut none = [level(900.0, None, Some(1.0), None)];
        assert_eq!(fill_heights(&mut none), 0);
    }

    /// Against the ISA troposphere (T = 288.15 − 0.0065 z, dry): its exact pressure–height
    /// relation, sampled every 25 hPa with heights only at 1000 and 500 hPa, is recovered to
    /// the trapezoid's error (T is not exactly linear in ln p: < 0.5 m over 5.5 km).
    #[test]
    fn heights_of_the_standard_atmosphere_are_recovered_from_pressure_and_temperature() {
        let g0 = 9.80665;
        let r = 287.05;
        let (t0, lapse, p0) = (288.15, 0.0065, 101_325.0);
        let exponent = g0 / (r * lapse);
        let z_of = |p: f64| t0 / lapse * (1.0 - (p / p0).powf(1.0 / exponent));
        let mut levels: Vec<Column> = (0..=20)
            .map(|k| {
                let p = 1000.0 - 25.0 * k as f64;
                let z = z_of(p * 100.0);
                level(
                    p,
                    (k == 0 || k == 20).then_some(z),
                    Some(t0 - lapse * z - 273.15),
                    None,
                )
            })
            .collect();
        assert_eq!(fill_heights(&mut levels), 19);
        for l in &levels {
            let exact = z_of(l.pressure_pa.unwrap());
            assert!(
                (l.height_m.unwrap() - exact).abs() < 0.5,
                "{l:?} vs {exact}"
            );
        }
        // the upper anchor removed: integrated from the ground alone, within 1 m at 500 hPa
        levels[20].height_m = None;
        for l in levels.iter_mut().skip(1) {
            l.height_m = None;
        }
        fill_heights(&mut levels);
        assert!((levels[20].height_m.unwrap() - z_of(50_000.0)).abs() < 1.0);
    }
}

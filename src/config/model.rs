//! The model profiles (`hatasim`, the authors' MATLAB code; `paper`, the equations as printed)
//! and the switches that separate them, as set in `[model]` and resolved for a run, and the
//! name every output gives a mix of them.

use serde::{Deserialize, Serialize};

pub use crate::atmosphere::AtmosphereExponents;
use crate::units;

/// Which published form of the model to follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ModelProfile {
    /// What the authors' HATASIM tool computes (the paper's published numbers).
    #[default]
    Hatasim,
    /// The equations exactly as printed (paper Eqs 1–26).
    Paper,
}

impl ModelProfile {
    /// Name as used on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            ModelProfile::Hatasim => "hatasim",
            ModelProfile::Paper => "paper",
        }
    }
}

/// Where the air density and viscosity of the tether drag (Eqs 18, 22) are taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TetherAir {
    /// At the balloon altitude H for every segment (HATASIM).
    Balloon,
    /// At each segment's own height h_i (paper Eqs 18, 22).
    Local,
}

/// Where the segment march stops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopRule {
    /// As soon as the lower node of the last whole segment is at or below ε (HATASIM).
    LowerNode,
    /// As soon as the centre of the last segment is below ε (paper Eq 24, Algorithm 1).
    SegmentCentre,
}

/// The model profile and the switches that separate the profiles. A switch left out takes the
/// profile's value; see [`ModelOptions`] for the resolved form.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ModelSettings {
    /// The base profile. Default `hatasim`.
    pub profile: ModelProfile,
    /// Gravity g [m/s²]: hatasim 9.8, paper 9.80665.
    pub gravity_m_per_s2: Option<f64>,
    /// ISA exponents: hatasim `derived`, paper `printed`.
    pub atmosphere_exponents: Option<AtmosphereExponents>,
    /// Air for the tether drag: hatasim `balloon`, paper `local`.
    pub tether_air: Option<TetherAir>,
    /// Height floor of the tether wind (v(max(h, floor))) [m]: hatasim 0.1, paper 0.
    pub wind_floor_m: Option<f64>,
    /// Segment stop rule: hatasim `lower_node`, paper `segment_centre`.
    pub stop_rule: Option<StopRule>,
    /// Exponent of Re in the cylinder curve 1 + 10/Re^e (Eq 21): hatasim 0.667, paper 2/3.
    pub cylinder_exponent: Option<f64>,
    /// Normal drag on the tether (Eq 18) on or off; off gives the elastic catenary (analytic
    /// checks). Both profiles: on.
    pub tether_drag: Option<bool>,
}

/// The fully resolved model switches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModelOptions {
    /// Base profile the switches started from.
    pub profile: ModelProfile,
    /// Gravity g [m/s²].
    pub gravity_m_per_s2: f64,
    /// ISA exponent source.
    pub atmosphere_exponents: AtmosphereExponents,
    /// Air for the tether drag.
    pub tether_air: TetherAir,
    /// Height floor of the tether wind [m].
    pub wind_floor_m: f64,
    /// Segment stop rule.
    pub stop_rule: StopRule,
    /// Cylinder-curve exponent [-].
    pub cylinder_exponent: f64,
    /// Tether normal drag on.
    pub tether_drag: bool,
}

impl ModelOptions {
    /// The switches whose value differs from the base profile's own, with their values, as the
    /// TOML's `[model]` names them (`tether_air`, `local`); empty for a bare profile.
    pub fn differing_switches(&self) -> Vec<(&'static str, String)> {
        let base = ModelSettings::of(self.profile).resolve();
        let mut out = Vec::new();
        let mut push = |name, differs: bool, value: String| {
            if differs {
                out.push((name, value));
            }
        };
        push(
            "gravity_m_per_s2",
            self.gravity_m_per_s2 != base.gravity_m_per_s2,
            self.gravity_m_per_s2.to_string(),
        );
        push(
            "atmosphere_exponents",
            self.atmosphere_exponents != base.atmosphere_exponents,
            self.atmosphere_exponents.name().to_owned(),
        );
        push(
            "tether_air",
            self.tether_air != base.tether_air,
            self.tether_air.name().to_owned(),
        );
        push(
            "wind_floor_m",
            self.wind_floor_m != base.wind_floor_m,
            self.wind_floor_m.to_string(),
        );
        push(
            "stop_rule",
            self.stop_rule != base.stop_rule,
            self.stop_rule.name().to_owned(),
        );
        push(
            "cylinder_exponent",
            self.cylinder_exponent != base.cylinder_exponent,
            self.cylinder_exponent.to_string(),
        );
        push(
            "tether_drag",
            self.tether_drag != base.tether_drag,
            self.tether_drag.to_string(),
        );
        out
    }

    /// The model as every output names it: the profile (`hatasim`), and when switches differ
    /// from it, those too (`hatasim with tether_air = local, stop_rule = segment_centre`), so a
    /// mix that computes the paper's numbers is not called `hatasim`.
    pub fn label(&self) -> String {
        let switches = self.differing_switches();
        if switches.is_empty() {
            return self.profile.name().to_owned();
        }
        let list: Vec<String> = switches
            .iter()
            .map(|(name, value)| format!("{name} = {value}"))
            .collect();
        format!("{} with {}", self.profile.name(), list.join(", "))
    }

    /// Whether the switches are exactly the base profile's.
    pub fn is_bare_profile(&self) -> bool {
        self.differing_switches().is_empty()
    }
}

impl TetherAir {
    /// The TOML's name (`balloon`, `local`).
    pub fn name(self) -> &'static str {
        match self {
            TetherAir::Balloon => "balloon",
            TetherAir::Local => "local",
        }
    }
}

impl StopRule {
    /// The TOML's name (`lower_node`, `segment_centre`).
    pub fn name(self) -> &'static str {
        match self {
            StopRule::LowerNode => "lower_node",
            StopRule::SegmentCentre => "segment_centre",
        }
    }
}

impl ModelSettings {
    /// Settings of a bare profile, no overrides.
    pub fn of(profile: ModelProfile) -> Self {
        Self {
            profile,
            ..Self::default()
        }
    }

    /// Fill every unset switch from the profile.
    pub fn resolve(&self) -> ModelOptions {
        let (g, exps, air, floor, stop, cyl) = match self.profile {
            ModelProfile::Hatasim => (
                units::HATASIM_GRAVITY_M_PER_S2,
                AtmosphereExponents::Derived,
                TetherAir::Balloon,
                0.1,
                StopRule::LowerNode,
                0.667,
            ),
            ModelProfile::Paper => (
                units::STANDARD_GRAVITY_M_PER_S2,
                AtmosphereExponents::Printed,
                TetherAir::Local,
                0.0,
                StopRule::SegmentCentre,
                2.0 / 3.0,
            ),
        };
        ModelOptions {
            profile: self.profile,
            gravity_m_per_s2: self.gravity_m_per_s2.unwrap_or(g),
            atmosphere_exponents: self.atmosphere_exponents.unwrap_or(exps),
            tether_air: self.tether_air.unwrap_or(air),
            wind_floor_m: self.wind_floor_m.unwrap_or(floor),
            stop_rule: self.stop_rule.unwrap_or(stop),
            cylinder_exponent: self.cylinder_exponent.unwrap_or(cyl),
            tether_drag: self.tether_drag.unwrap_or(true),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mix_of_profiles_is_named_with_the_switches_that_differ() {
        assert_eq!(
            ModelSettings::of(ModelProfile::Hatasim).resolve().label(),
            "hatasim"
        );
        assert_eq!(
            ModelSettings::of(ModelProfile::Paper).resolve().label(),
            "paper"
        );
        // hatasim with every switch set to the paper's: all seven named
        let paper = ModelSettings::of(ModelProfile::Paper).resolve();
        let mix = ModelSettings {
            profile: ModelProfile::Hatasim,
            gravity_m_per_s2: Some(paper.gravity_m_per_s2),
            atmosphere_exponents: Some(paper.atmosphere_exponents),
            tether_air: Some(paper.tether_air),
            wind_floor_m: Some(paper.wind_floor_m),
            stop_rule: Some(paper.stop_rule),
            cylinder_exponent: Some(paper.cylinder_exponent),
            tether_drag: Some(false),
        }
        .resolve();
        let names: Vec<&str> = mix.differing_switches().iter().map(|s| s.0).collect();
        assert_eq!(
            names,
            [
                "gravity_m_per_s2",
                "atmosphere_exponents",
                "tether_air",
                "wind_floor_m",
                "stop_rule",
                "cylinder_exponent",
                "tether_drag"
            ]
        );
        let label = mix.label();
        assert!(
            label.starts_with("hatasim with gravity_m_per_s2 = 9.80665, "),
            "{label}"
        );
        assert!(label.contains("tether_air = local") && label.contains("tether_drag = false"));
        // a switch set to the profile's own value is not a difference
        let same = ModelSettings {
            tether_air: Some(TetherAir::Balloon),
            ..ModelSettings::of(ModelProfile::Hatasim)
        };
        assert!(same.resolve().is_bare_profile());
        // the names are the TOML's
        for (value, name) in [
            (
                serde_json::to_value(TetherAir::Local).unwrap(),
                TetherAir::Local.name(),
            ),
            (
                serde_json::to_value(StopRule::SegmentCentre).unwrap(),
                StopRule::SegmentCentre.name(),
            ),
            (
                serde_json::to_value(AtmosphereExponents::Printed).unwrap(),
                AtmosphereExponents::Printed.name(),
            ),
        ] {
            assert_eq!(value, name);
        }
    }
}

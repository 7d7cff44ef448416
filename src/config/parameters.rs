//! Each numeric design parameter defined once: its keyword (the CLI flag without its dashes,
//! the Python keyword), the configuration field it sets, its unit, its help, where its default
//! comes from and its valid range. Everything else follows from this table — [`Config::validate`]'s
//! ranges, [`super::Overrides`]' names and resolution, the CLI's flags, Python's keywords and
//! docstring, `/api/flags`, README's table (`tests/parameters.rs` checks the two documents
//! against it and rewrites them with `make docs`) — as ripgrep's `flags/defs.rs` defines each flag
//! once.
//!
//! A new numeric parameter is its field and default in the struct it belongs to (`mod.rs`) and
//! one row here.

use super::Config;
use crate::error::{number, Error, Result};
use crate::units;

/// Where a parameter's default comes from, as its help says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// The paper's Table 1.
    Table1,
    /// aerostat's own choice, with a note on it (`""` for none).
    Ours(&'static str),
}

/// A parameter's valid range (every value must also be finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// `[low, high]`.
    Closed(f64, f64),
    /// `(low, high]`.
    AboveTo(f64, f64),
    /// `(low, high)`.
    Open(f64, f64),
    /// `[low, the parameter named]` (the smallest step at most the first step).
    UpToParameter(f64, &'static str),
}

/// One numeric design parameter.
#[derive(Debug, Clone, Copy)]
pub struct Parameter {
    /// The name of the CLI flag without its dashes (`diameter_m` ↔ `--diameter-m`), the Python
    /// keyword, the name in `/api/flags`.
    pub keyword: &'static str,
    /// The configuration field (`balloon.diameter_m`): its TOML path, and the name a refusal
    /// gives.
    pub field: &'static str,
    /// The unit as the help and README write it (`m`, `kg/m³`, `m above ground`, `-`).
    pub unit: &'static str,
    /// The placeholder of the flag's value in `--help` (`M`, `KG_PER_M3`).
    pub value_name: &'static str,
    /// What it is, one line, without unit or default (`Balloon diameter D`).
    pub summary: &'static str,
    /// More on it, appended to the help after the default (`""` for none).
    pub detail: &'static str,
    /// Where the default comes from.
    pub origin: Origin,
    /// The valid range.
    pub range: Range,
    /// The field's value in a configuration.
    pub get: fn(&Config) -> f64,
    /// Set the field in a configuration.
    pub set: fn(&mut Config, f64),
}

/// A row of [`PARAMETERS`]: the field's path is written once, as the name and as the accessor.
macro_rules! parameter {
    ($keyword:literal, $table:ident . $name:ident, $unit:literal, $value_name:literal,
     $summary:literal, $origin:expr, $range:expr $(, $detail:literal)?) => {
        Parameter {
            keyword: $keyword,
            field: concat!(stringify!($table), ".", stringify!($name)),
            unit: $unit,
            value_name: $value_name,
            summary: $summary,
            detail: parameter!(@detail $($detail)?),
            origin: $origin,
            range: $range,
            get: |c| c.$table.$name,
            set: |c, v| c.$table.$name = v,
        }
    };
    (@detail) => { "" };
    (@detail $detail:literal) => { $detail };
}

use Origin::{Ours, Table1};
use Range::{AboveTo, Closed, Open, UpToParameter};

/// Every numeric design parameter, in the order of the command line's flags. The ranges are wide
/// enough for any real tethered balloon, narrow enough that the model's numbers stay finite.
pub const PARAMETERS: &[Parameter] = &[
    parameter!(
        "diameter_m",
        balloon.diameter_m,
        "m",
        "M",
        "Balloon diameter D",
        Table1,
        AboveTo(0.0, 1000.0)
    ),
    parameter!(
        "envelope_mass_kg",
        balloon.envelope_mass_kg,
        "kg",
        "KG",
        "Envelope mass",
        Table1,
        Closed(0.0, 1e6)
    ),
    parameter!(
        "payload_mass_kg",
        balloon.payload_mass_kg,
        "kg",
        "KG",
        "Payload mass",
        Table1,
        Closed(0.0, 1e6)
    ),
    parameter!(
        "tether_diameter_m",
        tether.diameter_m,
        "m",
        "M",
        "Tether diameter d",
        Table1,
        Closed(1e-4, 1.0)
    ),
    parameter!(
        "tether_density_kg_per_m3",
        tether.density_kg_per_m3,
        "kg/m³",
        "KG_PER_M3",
        "Tether density",
        Table1,
        Closed(1.0, 25_000.0)
    ),
    parameter!(
        "elastic_modulus_pa",
        tether.elastic_modulus_pa,
        "Pa",
        "PA",
        "Tether Young's modulus E",
        Table1,
        Closed(1e6, 1e20)
    ),
    parameter!(
        "failure_strength_pa",
        tether.failure_strength_pa,
        "Pa",
        "PA",
        "Tether failure strength for the safety factor",
        Ours("UHMWPE"),
        AboveTo(0.0, 1e12)
    ),
    parameter!(
        "wind_speed_m_per_s",
        wind.reference_speed_m_per_s,
        "m/s",
        "M_PER_S",
        "Reference wind speed v_ref",
        Table1,
        Closed(0.0, super::wind::MAX_WIND_SPEED_M_PER_S)
    ),
    parameter!(
        "reference_height_m",
        wind.reference_height_m,
        "m above ground",
        "M",
        "Reference height of the wind",
        Table1,
        Closed(0.01, 1000.0)
    ),
    parameter!(
        "shear_exponent",
        wind.shear_exponent,
        "-",
        "ALPHA",
        "Wind shear exponent α",
        Table1,
        Closed(0.0, 1.0)
    ),
    parameter!(
        "wind_direction_deg",
        wind.direction_deg,
        "deg clockwise from north",
        "DEG",
        "The direction the wind blows from at the ground",
        Ours(
            "from the west, the drift \
         pointing east"
        ),
        Closed(0.0, 360.0),
        "; a profile whose levels give directions uses those"
    ),
    parameter!(
        "veer_deg_per_km",
        wind.veer_deg_per_km,
        "deg/km",
        "DEG_PER_KM",
        "The turn of the wind's direction with height, clockwise (veering) positive",
        Ours(""),
        Closed(-360.0, 360.0),
        "; a wind that turns puts the tether in three dimensions; 0 with a profile that gives \
         its own directions"
    ),
    parameter!(
        "ground_altitude_m",
        site.ground_altitude_m,
        "m above sea level",
        "M",
        "Ground altitude",
        Table1,
        Closed(
            units::LOWEST_GROUND_ALTITUDE_M,
            units::TROPOPAUSE_ALTITUDE_M - 1.0
        )
    ),
    parameter!(
        "segment_length_m",
        numerics.segment_length_m,
        "m",
        "M",
        "Segment length K of the segment method",
        Table1,
        Closed(1e-4, 100.0)
    ),
    parameter!(
        "initial_step_m",
        numerics.initial_step_m,
        "m",
        "M",
        "Initial altitude step of the stepped ascent",
        Table1,
        Closed(1e-9, 1000.0)
    ),
    parameter!(
        "step_factor",
        numerics.step_factor,
        "-",
        "FACTOR",
        "Step factor after an infeasible altitude",
        Table1,
        Open(0.0, 1.0)
    ),
    parameter!(
        "min_step_m",
        numerics.min_step_m,
        "m",
        "M",
        "Smallest altitude step of the stepped ascent",
        Ours("hard-coded in HATASIM"),
        UpToParameter(1e-9, "initial_step_m")
    ),
    parameter!(
        "ground_tolerance_m",
        numerics.ground_tolerance_m,
        "m",
        "M",
        "Ground threshold ε of the segment stop rule",
        Table1,
        Closed(0.0, 100.0)
    ),
    parameter!(
        "ode_relative_tolerance",
        numerics.ode_relative_tolerance,
        "-",
        "RTOL",
        "Relative tolerance of the ODE integrator",
        Ours(""),
        Closed(1e-14, 1e-3)
    ),
    parameter!(
        "path_tolerance_m",
        numerics.path_tolerance_m,
        "m",
        "M",
        "Interpolation tolerance of the continuous ascent path",
        Ours(""),
        Closed(1e-6, 1000.0)
    ),
];

/// The parameter of keyword `keyword`, and its place in [`PARAMETERS`].
pub fn find(keyword: &str) -> Option<(usize, &'static Parameter)> {
    PARAMETERS
        .iter()
        .enumerate()
        .find(|(_, p)| p.keyword == keyword)
}

impl Parameter {
    /// The default value (Table 1's, or aerostat's own).
    pub fn default_value(&self) -> f64 {
        (self.get)(&Config::default())
    }

    /// The default as the help writes it: `Table 1: 5`, `1.06e9, UHMWPE`, `1e-8`.
    pub fn default_text(&self) -> String {
        let v = number(self.default_value());
        match self.origin {
            Origin::Table1 => format!("Table 1: {v}"),
            Origin::Ours("") => v,
            Origin::Ours(note) => format!("{v}, {note}"),
        }
    }

    /// The flag's help: `Balloon diameter D [m] (Table 1: 5)`.
    pub fn help(&self) -> String {
        format!(
            "{} [{}] ({}){}",
            self.summary,
            self.unit,
            self.default_text(),
            self.detail
        )
    }

    /// The flag, `--diameter-m`.
    pub fn flag(&self) -> String {
        format!("--{}", self.keyword.replace('_', "-"))
    }

    /// The range as README writes it: `(0, 1000]`, `[1e-9, initial_step_m]`.
    pub fn range_text(&self) -> String {
        match self.range {
            Range::Closed(lo, hi) => format!("[{}, {}]", number(lo), number(hi)),
            Range::AboveTo(lo, hi) => format!("({}, {}]", number(lo), number(hi)),
            Range::Open(lo, hi) => format!("({}, {})", number(lo), number(hi)),
            Range::UpToParameter(lo, other) => format!("[{}, {other}]", number(lo)),
        }
    }

    /// The range's ends as numbers, the upper one read from `config` when it is another
    /// parameter's value.
    pub fn ends(&self, config: &Config) -> (f64, f64) {
        match self.range {
            Range::Closed(lo, hi) | Range::AboveTo(lo, hi) | Range::Open(lo, hi) => (lo, hi),
            Range::UpToParameter(lo, other) => {
                (lo, find(other).map_or(f64::NAN, |(_, p)| (p.get)(config)))
            }
        }
    }

    /// Check the value `config` gives this parameter.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming [`Parameter::field`], the value and the range.
    pub fn check(&self, config: &Config) -> Result<()> {
        let v = (self.get)(config);
        let (lo, hi) = self.ends(config);
        let (inside, expected) = match self.range {
            Range::Closed(..) => (
                (lo..=hi).contains(&v),
                format!("finite and within {}", self.range_text()),
            ),
            Range::AboveTo(..) => (
                v > lo && v <= hi,
                format!("finite and within {}", self.range_text()),
            ),
            Range::Open(..) => (v > lo && v < hi, format!("within {}", self.range_text())),
            Range::UpToParameter(_, other) => (
                (lo..=hi).contains(&v),
                format!(
                    "within [{}, {} = {}] {}",
                    number(lo),
                    find(other).map_or(other, |(_, p)| p.field),
                    number(hi),
                    self.unit
                ),
            ),
        };
        if v.is_finite() && inside {
            Ok(())
        } else {
            Err(Error::InvalidParameter {
                field: self.field.to_owned(),
                value: v,
                expected,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each field's name is its TOML path: a configuration written with the parameter's value
    /// changed reads back with that value in that field.
    #[test]
    fn each_field_is_its_toml_path_and_its_accessors() {
        for p in PARAMETERS {
            let (table, name) = p.field.split_once('.').expect("table.name");
            let v = p.default_value() * 0.5 + 0.25;
            let text = format!("[{table}]\n{name} = {v:e}\n");
            let c = Config::from_toml_str(&text).unwrap_or_else(|e| panic!("{}: {e}", p.field));
            assert_eq!((p.get)(&c), v, "{}", p.field);
            let mut d = Config::default();
            (p.set)(&mut d, v);
            assert_eq!(c, d, "{}", p.field);
        }
    }

    #[test]
    fn the_defaults_are_in_range_and_the_ends_are_checked() {
        for p in PARAMETERS {
            let c = Config::default();
            p.check(&c).unwrap_or_else(|e| panic!("{e}"));
            let (lo, hi) = p.ends(&c);
            for (v, inside) in [
                (lo, !matches!(p.range, Range::AboveTo(..) | Range::Open(..))),
                (hi, !matches!(p.range, Range::Open(..))),
                (lo - (1.0 + lo.abs()), false),
                (hi + (1.0 + hi.abs()), false),
                (f64::NAN, false),
                (f64::INFINITY, false),
            ] {
                let mut c = Config::default();
                (p.set)(&mut c, v);
                let r = p.check(&c);
                assert_eq!(r.is_ok(), inside, "{} = {v}: {r:?}", p.field);
                if let Err(e) = r {
                    assert!(e.to_string().starts_with(&format!("{} = ", p.field)), "{e}");
                }
            }
        }
    }

    #[test]
    fn keywords_and_fields_are_unique_and_carry_their_unit() {
        let mut keywords: Vec<&str> = PARAMETERS.iter().map(|p| p.keyword).collect();
        keywords.sort_unstable();
        keywords.dedup();
        assert_eq!(keywords.len(), PARAMETERS.len());
        let mut fields: Vec<&str> = PARAMETERS.iter().map(|p| p.field).collect();
        fields.sort_unstable();
        fields.dedup();
        assert_eq!(fields.len(), PARAMETERS.len());
        for p in PARAMETERS {
            // a dimensional keyword names its unit (a dimensionless one does not)
            let suffix = match p.unit {
                "-" => None,
                "kg/m³" => Some("_kg_per_m3"),
                "m/s" => Some("_m_per_s"),
                "deg/km" => Some("_deg_per_km"),
                "Pa" => Some("_pa"),
                "kg" => Some("_kg"),
                u if u.starts_with("deg") => Some("_deg"),
                u if u.starts_with('m') => Some("_m"),
                u => panic!("{}: unit {u} not known to this test", p.keyword),
            };
            if let Some(s) = suffix {
                assert!(p.keyword.ends_with(s), "{} in {}", p.keyword, p.unit);
            }
            assert!(find(p.keyword).is_some());
        }
        assert_eq!(PARAMETERS[0].help(), "Balloon diameter D [m] (Table 1: 5)");
        assert_eq!(
            find("failure_strength_pa").map(|(_, p)| p.default_text()),
            Some("1.06e9, UHMWPE".to_owned())
        );
    }
}

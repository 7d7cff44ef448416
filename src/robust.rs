//! Robust inverse design: the balloon (D) and tether (L) that meet every requirement at
//! **every** reference wind speed of an interval [A, B], with the smallest balloon (then the
//! shortest tether), or the shortest tether (then the smallest balloon).
//!
//! Each requirement is a margin, positive when met, relative to its limit: (value − limit) /
//! |limit| for a lower limit, (limit − value) / |limit| for an upper one, and for "free" (no
//! grounding) (L_max(v) − L) / L. A design's margin at a wind is the smallest of its
//! requirements'; its robust margin the smallest over the winds.
//!
//! Method (a semi-infinite program solved by exchange):
//! 1. Winds: the seed database's speeds (a wind-axis database over exactly [A, B]).
//! 2. Seeds: each database cell's margin over those winds; the first diameter column (or
//!    length) with a feasible cell brackets the answer with the column before it. With no
//!    feasible cell, the least-violating design is found on the model near the best cell;
//!    where it meets every requirement after all (a feasible band of lengths narrower than
//!    the seeds' spacing) the search of step 3 starts from it.
//! 3. On the model: best(D) = max over L of the margin at D (a scan and Brent), and D* the
//!    smallest D with best(D) ≥ 0 by bisection to 1e-5 m; then the shortest L at D* that
//!    meets every requirement (a Brent root). The balloon's reach in each wind is computed
//!    once per D and shared by every L.
//! 4. Between the winds: at the answer each quantity's worst case over [A, B] is found on the
//!    model — the sampled extreme brackets it and a 1-D Brent search refines it (monotone or
//!    not). A requirement missed between the samples adds that wind to the set and step 3
//!    runs again.
//!
//! No design meets the requirements: the answer is the least-violating design (the largest
//! robust margin), with each requirement's shortfall.

use rayon::prelude::*;
use serde::Serialize;

use crate::ascent::InWind;
use crate::config::Config;
use crate::envelope;
use crate::error::{Error, Result};
use crate::limits::Limits;
use crate::model::Model;
use crate::numerics::minimise;

pub mod batch;
pub mod boundary;
mod report;
pub mod search;
mod seeds;

pub use boundary::{boundaries, Boundary};
pub use report::{DesignDoc, DesignPoint, ENVELOPE_SPEEDS};
pub use seeds::Seeds;

/// What the design must achieve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The smallest balloon, then the shortest tether (default).
    #[default]
    Diameter,
    /// The shortest tether, then the smallest balloon.
    Length,
}

/// A set of requirements over a wind range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Requirements {
    /// Lowest reference wind speed of the range [m/s].
    pub wind_min_m_per_s: f64,
    /// Highest reference wind speed of the range [m/s].
    pub wind_max_m_per_s: f64,
    /// Lowest allowed balloon altitude [m above ground].
    pub min_altitude_m: Option<f64>,
    /// Highest allowed balloon altitude [m above ground].
    pub max_altitude_m: Option<f64>,
    /// Smallest allowed drift [m].
    pub min_drift_m: Option<f64>,
    /// Largest allowed drift [m].
    pub max_drift_m: Option<f64>,
    /// The stress, safety-factor, diameter and length limits (as a query's; the same names
    /// at the top level of a serialised set).
    #[serde(flatten)]
    pub limits: Limits,
    /// Where the balloon may be: a box east and north of the anchor (the same names at the
    /// top level of a serialised set).
    #[serde(flatten)]
    pub place: Place,
    /// Whether the tether may ground at some wind of the range.
    pub allow_grounded: bool,
    /// What to minimise.
    pub objective: Objective,
}

/// The box the balloon must stay in at every wind of the range, east and north of its anchor
/// (each bound `None` when not given): what a user clearing an air-space volume around the
/// winch asks. The bounds may be negative (west, south of the anchor).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Place {
    /// The westmost place allowed: east ≥ this [m].
    pub min_east_m: Option<f64>,
    /// The eastmost place allowed: east ≤ this [m].
    pub max_east_m: Option<f64>,
    /// The southmost place allowed: north ≥ this [m].
    pub min_north_m: Option<f64>,
    /// The northmost place allowed: north ≤ this [m].
    pub max_north_m: Option<f64>,
}

/// One requirement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Requirement {
    /// altitude ≥ limit.
    MinAltitudeM,
    /// altitude ≤ limit.
    MaxAltitudeM,
    /// drift ≥ limit.
    MinDriftM,
    /// drift ≤ limit.
    MaxDriftM,
    /// stress ≤ limit.
    MaxStressPa,
    /// safety factor ≥ limit.
    MinSafetyFactor,
    /// east ≥ limit.
    MinEastM,
    /// east ≤ limit.
    MaxEastM,
    /// north ≥ limit.
    MinNorthM,
    /// north ≤ limit.
    MaxNorthM,
    /// L ≤ L_max at every wind (unless grounding is allowed).
    Free,
}

impl Requirement {
    /// The flag-like name (`max_stress_pa`, …; `free` for the grounding requirement).
    pub fn name(self) -> &'static str {
        match self {
            Requirement::MinAltitudeM => "min_altitude_m",
            Requirement::MaxAltitudeM => "max_altitude_m",
            Requirement::MinDriftM => "min_drift_m",
            Requirement::MaxDriftM => "max_drift_m",
            Requirement::MaxStressPa => "max_stress_pa",
            Requirement::MinSafetyFactor => "min_safety_factor",
            Requirement::MinEastM => "min_east_m",
            Requirement::MaxEastM => "max_east_m",
            Requirement::MinNorthM => "min_north_m",
            Requirement::MaxNorthM => "max_north_m",
            Requirement::Free => "free",
        }
    }
}

/// The quantities of one design at one wind that requirements look at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantities {
    /// Altitude [m].
    pub altitude_m: f64,
    /// Drift [m].
    pub drift_m: f64,
    /// The balloon east of the anchor [m].
    pub east_m: f64,
    /// The balloon north of the anchor [m].
    pub north_m: f64,
    /// Largest stress [Pa].
    pub stress_max_pa: f64,
    /// Safety factor [-].
    pub safety_factor: f64,
    /// L_max in this wind [m].
    pub max_length_m: f64,
    /// The released length [m].
    pub tether_length_m: f64,
}

impl Quantities {
    /// The value a requirement compares with its limit (L_max for `free`).
    pub fn value(&self, r: Requirement) -> f64 {
        match r {
            Requirement::MinAltitudeM | Requirement::MaxAltitudeM => self.altitude_m,
            Requirement::MinDriftM | Requirement::MaxDriftM => self.drift_m,
            Requirement::MaxStressPa => self.stress_max_pa,
            Requirement::MinSafetyFactor => self.safety_factor,
            Requirement::MinEastM | Requirement::MaxEastM => self.east_m,
            Requirement::MinNorthM | Requirement::MaxNorthM => self.north_m,
            Requirement::Free => self.max_length_m,
        }
    }
}

impl Requirements {
    /// Check the ranges: a wind range with B ≥ A ≥ 0, limits finite (stress and safety
    /// factor > 0, lengths and diameters > 0), lower limits below upper ones.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the requirement.
    pub fn validate(&self) -> Result<()> {
        use crate::error::{non_negative, positive};
        non_negative("wind_min_m_per_s", self.wind_min_m_per_s)?;
        non_negative("wind_max_m_per_s", self.wind_max_m_per_s)?;
        if self.wind_max_m_per_s < self.wind_min_m_per_s {
            return Err(Error::InvalidParameter {
                field: "wind_max_m_per_s".into(),
                value: self.wind_max_m_per_s,
                expected: format!("≥ wind_min_m_per_s = {}", self.wind_min_m_per_s),
            });
        }
        let check = |name: &str, v: Option<f64>, strictly: bool| -> Result<()> {
            match v {
                Some(v) if strictly => positive(name, v),
                Some(v) => non_negative(name, v),
                None => Ok(()),
            }
        };
        check("min_altitude_m", self.min_altitude_m, false)?;
        check("max_altitude_m", self.max_altitude_m, true)?;
        check("min_drift_m", self.min_drift_m, false)?;
        check("max_drift_m", self.max_drift_m, true)?;
        self.limits.validate()?;
        let p = &self.place;
        for (name, v) in [
            ("min_east_m", p.min_east_m),
            ("max_east_m", p.max_east_m),
            ("min_north_m", p.min_north_m),
            ("max_north_m", p.max_north_m),
        ] {
            if let Some(v) = v {
                crate::error::within(name, v, -1e7, 1e7)?;
            }
        }
        for (lo, hi, name) in [
            (self.min_altitude_m, self.max_altitude_m, "max_altitude_m"),
            (self.min_drift_m, self.max_drift_m, "max_drift_m"),
            (p.min_east_m, p.max_east_m, "max_east_m"),
            (p.min_north_m, p.max_north_m, "max_north_m"),
        ] {
            if let (Some(lo), Some(hi)) = (lo, hi) {
                if hi < lo {
                    return Err(Error::InvalidParameter {
                        field: name.into(),
                        value: hi,
                        expected: format!("≥ the lower limit {lo}"),
                    });
                }
            }
        }
        Ok(())
    }

    /// The requirements that apply, with their limits (`free`'s limit is the length L).
    pub fn active(&self) -> Vec<(Requirement, f64)> {
        let mut out: Vec<(Requirement, f64)> = [
            (Requirement::MinAltitudeM, self.min_altitude_m),
            (Requirement::MaxAltitudeM, self.max_altitude_m),
            (Requirement::MinDriftM, self.min_drift_m),
            (Requirement::MaxDriftM, self.max_drift_m),
            (Requirement::MaxStressPa, self.limits.max_stress_pa),
            (Requirement::MinSafetyFactor, self.limits.min_safety_factor),
            (Requirement::MinEastM, self.place.min_east_m),
            (Requirement::MaxEastM, self.place.max_east_m),
            (Requirement::MinNorthM, self.place.min_north_m),
            (Requirement::MaxNorthM, self.place.max_north_m),
        ]
        .into_iter()
        .filter_map(|(r, l)| l.map(|l| (r, l)))
        .collect();
        if !self.allow_grounded {
            out.push((Requirement::Free, f64::NAN));
        }
        out
    }

    /// The margin of requirement `r` (limit `limit`) for quantities `q` (see the module doc).
    pub fn margin(r: Requirement, limit: f64, q: &Quantities) -> f64 {
        let scale = |l: f64| l.abs().max(1e-300);
        match r {
            Requirement::MinAltitudeM | Requirement::MinDriftM | Requirement::MinSafetyFactor => {
                (q.value(r) - limit) / scale(limit)
            }
            Requirement::MaxAltitudeM | Requirement::MaxDriftM | Requirement::MaxStressPa => {
                (limit - q.value(r)) / scale(limit)
            }
            // a place's bound may be 0 or negative: relative to it, but to at least 100 m
            Requirement::MinEastM | Requirement::MinNorthM => {
                (q.value(r) - limit) / limit.abs().max(100.0)
            }
            Requirement::MaxEastM | Requirement::MaxNorthM => {
                (limit - q.value(r)) / limit.abs().max(100.0)
            }
            Requirement::Free => (q.max_length_m - q.tether_length_m) / q.tether_length_m.max(1.0),
        }
    }

    /// The smallest margin of all requirements for `q` (+∞ without requirements).
    pub fn min_margin(&self, active: &[(Requirement, f64)], q: &Quantities) -> f64 {
        active
            .iter()
            .map(|&(r, l)| Self::margin(r, l, q))
            .fold(f64::INFINITY, f64::min)
    }
}

/// The margin given to a wind where the design cannot be solved (it fails every requirement).
pub const UNSOLVED_MARGIN: f64 = -1e6;

/// One balloon's reach in each wind of a set: computed once per diameter, shared by every
/// length the search tries.
pub struct BalloonInWinds {
    /// D [m].
    pub diameter_m: f64,
    /// The winds [m/s].
    pub winds_m_per_s: Vec<f64>,
    reaches: Vec<Option<InWind>>,
}

impl BalloonInWinds {
    /// The balloon of diameter `d` in each of `winds` (a wind where it has no reach is kept
    /// as unsolved).
    pub fn new(config: &Config, d: f64, winds: &[f64]) -> Self {
        let reaches = winds
            .par_iter()
            .map(crate::cancel::carry(|&v| {
                InWind::new(&config.with_diameter_m(d), v).ok()
            }))
            .collect();
        Self {
            diameter_m: d,
            winds_m_per_s: winds.to_vec(),
            reaches,
        }
    }

    /// The largest L_max over the winds [m] (0 when it flies in none).
    pub fn longest_m(&self) -> f64 {
        self.reaches
            .iter()
            .flatten()
            .map(|w| w.reach.top.max_length_m)
            .fold(0.0, f64::max)
    }

    /// The quantities at length `l` in each wind (None where unsolved).
    pub fn at(&self, l: f64) -> Vec<Option<Quantities>> {
        self.reaches
            .par_iter()
            .map(crate::cancel::carry(|w: &Option<InWind>| {
                let w = w.as_ref()?;
                let (_, s) = w.at(l, 0.0).ok()?;
                Some(quantities(&w.model, &s, w.reach.top.max_length_m))
            }))
            .collect()
    }

    /// The robust margin at length `l` over this balloon's winds.
    pub fn margin(&self, req: &Requirements, active: &[(Requirement, f64)], l: f64) -> f64 {
        self.at(l)
            .iter()
            .map(|q| q.map_or(UNSOLVED_MARGIN, |q| req.min_margin(active, &q)))
            .fold(f64::INFINITY, f64::min)
    }

    /// The margin of every (wind, requirement) pair at length `l`, wind-major (a wind where
    /// the design is unsolved gives [`UNSOLVED_MARGIN`] for each requirement).
    pub fn parts(&self, active: &[(Requirement, f64)], l: f64) -> Vec<f64> {
        self.at(l)
            .iter()
            .flat_map(|q| parts_of(active, q.as_ref()))
            .collect()
    }

    /// [`BalloonInWinds::parts`] at many ascending lengths, each wind's free lengths solved together
    /// ([`ascent::at_lengths`], about 2 marches a length instead of ~10 one by one).
    pub fn parts_at(&self, active: &[(Requirement, f64)], ls: &[f64]) -> Vec<Vec<f64>> {
        let per_wind: Vec<Vec<Vec<f64>>> = self
            .reaches
            .par_iter()
            .map(crate::cancel::carry(|w: &Option<InWind>| {
                let Some(w) = w.as_ref() else {
                    return vec![parts_of(active, None); ls.len()];
                };
                let top = w.reach.top.max_length_m;
                w.at_lengths(ls)
                    .into_iter()
                    .map(|s| {
                        let q = s.ok().map(|(_, s)| quantities(&w.model, &s, top));
                        parts_of(active, q.as_ref())
                    })
                    .collect::<Vec<Vec<f64>>>()
            }))
            .collect();
        (0..ls.len())
            .map(|k| per_wind.iter().flat_map(|w| w[k].iter().copied()).collect())
            .collect()
    }
}

/// The margins of the active requirements for quantities `q` (unsolved: all
/// [`UNSOLVED_MARGIN`]).
fn parts_of(active: &[(Requirement, f64)], q: Option<&Quantities>) -> Vec<f64> {
    active
        .iter()
        .map(|&(r, l)| q.map_or(UNSOLVED_MARGIN, |q| Requirements::margin(r, l, q)))
        .collect()
}

/// The smallest of some margins (+∞ for none).
pub fn smallest(parts: &[f64]) -> f64 {
    parts.iter().copied().fold(f64::INFINITY, f64::min)
}

fn quantities(model: &Model, s: &crate::tether::TetherSolution, max_length_m: f64) -> Quantities {
    Quantities::of(&model.design(s), max_length_m)
}

impl Quantities {
    /// The quantities of a design record whose balloon reaches `max_length_m` in its wind.
    pub fn of(d: &crate::design::Design, max_length_m: f64) -> Self {
        Self {
            altitude_m: d.altitude_m,
            drift_m: d.drift_m,
            east_m: d.east_m,
            north_m: d.north_m,
            stress_max_pa: d.stress_max_pa,
            safety_factor: d.safety_factor,
            max_length_m,
            tether_length_m: d.tether_length_m,
        }
    }
}

/// The quantities of design (D, L) at reference wind speed `v` (None when unsolved).
pub fn quantities_at(config: &Config, d: f64, l: f64, v: f64) -> Option<Quantities> {
    let s = envelope::state(&config.with_diameter_m(d), l, v, 0.0).ok()?;
    Some(Quantities::of(&s.design, s.max_length_m))
}

/// The worst case of one requirement over the whole wind range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Binding {
    /// Which requirement.
    pub requirement: Requirement,
    /// The wind where its margin is smallest [m/s].
    pub wind_speed_m_per_s: f64,
    /// The quantity there (L_max for `free`).
    pub value: f64,
    /// Its limit (the length L for `free`).
    pub limit: f64,
    /// The relative margin (negative: missed by that fraction of the limit).
    pub margin: f64,
}

/// The worst case of each requirement of design (D, L) over [A, B]: the sampled minimum of
/// its margin brackets it and Brent refines it between the neighbouring samples (ends
/// included), so an extreme between two winds is found whether or not the quantity is
/// monotone in the wind.
pub fn worst_over_range(
    config: &Config,
    req: &Requirements,
    d: f64,
    l: f64,
    samples: &[f64],
) -> Vec<Binding> {
    let active = req.active();
    let at: Vec<Option<Quantities>> = samples
        .par_iter()
        .map(crate::cancel::carry(|&v| quantities_at(config, d, l, v)))
        .collect();
    active
        .par_iter()
        .map(|&(r, limit)| {
            let limit = if r == Requirement::Free { l } else { limit };
            let margin_at = |q: &Option<Quantities>| {
                q.map_or(UNSOLVED_MARGIN, |q| Requirements::margin(r, limit, &q))
            };
            let (k, _) = at
                .iter()
                .map(margin_at)
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap_or((0, f64::INFINITY));
            let (lo, hi) = (
                samples[k.saturating_sub(1)],
                samples[(k + 1).min(samples.len() - 1)],
            );
            let mut best = (samples[k], at[k]);
            if hi > lo {
                let f = |v: f64| -> std::result::Result<f64, std::convert::Infallible> {
                    Ok(margin_at(&quantities_at(config, d, l, v)))
                };
                if let Ok(m) = minimise::brent(f, lo, hi, 1e-4 * (hi - lo).max(1e-3), 60) {
                    if m.value < margin_at(&best.1) {
                        best = (m.x, quantities_at(config, d, l, m.x));
                    }
                }
            }
            Binding {
                requirement: r,
                wind_speed_m_per_s: best.0,
                value: best.1.map_or(f64::NAN, |q| q.value(r)),
                limit,
                margin: margin_at(&best.1),
            }
        })
        .collect()
}

pub use search::{design, RobustDesign};

#[cfg(test)]
mod tests {
    use super::*;

    fn open() -> Requirements {
        Requirements {
            wind_min_m_per_s: 2.0,
            wind_max_m_per_s: 5.0,
            min_altitude_m: None,
            max_altitude_m: None,
            min_drift_m: None,
            max_drift_m: None,
            limits: Limits::default(),
            place: Place::default(),
            allow_grounded: false,
            objective: Objective::Diameter,
        }
    }

    fn quantities() -> Quantities {
        Quantities {
            altitude_m: 2500.0,
            drift_m: 1200.0,
            east_m: 1000.0,
            north_m: -50.0,
            stress_max_pa: 80e6,
            safety_factor: 13.25,
            max_length_m: 4000.0,
            tether_length_m: 3000.0,
        }
    }

    #[test]
    fn each_margin_is_its_shortfall_or_surplus_relative_to_its_limit() {
        let q = quantities();
        for (r, limit, want) in [
            (Requirement::MinAltitudeM, 2000.0, 0.25), // 500 m above 2000 m
            (Requirement::MaxAltitudeM, 2000.0, -0.25), // 500 m over
            (Requirement::MinDriftM, 1500.0, -0.2),    // 300 m short of 1500 m
            (Requirement::MaxDriftM, 1500.0, 0.2),     // 300 m inside
            (Requirement::MaxStressPa, 100e6, 0.2),    // 20 MPa under 100 MPa
            (Requirement::MinSafetyFactor, 10.0, 0.325), // 13.25 against 10
            (Requirement::MaxEastM, 800.0, -0.25),     // 200 m east of 800 m
            (Requirement::MinEastM, -400.0, 3.5),      // 1400 m east of −400 m
            (Requirement::MinNorthM, 0.0, -0.5),       // 50 m south of 0, over 100 m
            (Requirement::MaxNorthM, 50.0, 1.0),       // 100 m inside, over 100 m
            (Requirement::Free, f64::NAN, 1000.0 / 3000.0), // L_max − L over L
        ] {
            let m = Requirements::margin(r, limit, &q);
            assert!((m - want).abs() < 1e-12, "{}: {m} vs {want}", r.name());
        }
        // the smallest of the active ones, +∞ with none
        let active = [
            (Requirement::MinAltitudeM, 2000.0),
            (Requirement::MaxDriftM, 1500.0),
        ];
        assert!((open().min_margin(&active, &q) - 0.2).abs() < 1e-12);
        assert_eq!(open().min_margin(&[], &q), f64::INFINITY);
    }

    #[test]
    fn the_active_requirements_are_those_given_and_free_unless_grounding_is_allowed() {
        let req = Requirements {
            min_altitude_m: Some(1000.0),
            limits: Limits {
                max_stress_pa: Some(90e6),
                ..open().limits
            },
            ..open()
        };
        let names: Vec<&str> = req.active().iter().map(|a| a.0.name()).collect();
        assert_eq!(names, ["min_altitude_m", "max_stress_pa", "free"]);
        let grounded = Requirements {
            allow_grounded: true,
            ..req
        };
        let names: Vec<&str> = grounded.active().iter().map(|a| a.0.name()).collect();
        assert_eq!(names, ["min_altitude_m", "max_stress_pa"]);
    }

    #[test]
    fn bad_requirements_are_refused_naming_the_field() {
        assert!(open().validate().is_ok());
        for (bad, field) in [
            (
                Requirements {
                    wind_max_m_per_s: 1.0,
                    ..open()
                },
                "wind_max_m_per_s",
            ),
            (
                Requirements {
                    wind_min_m_per_s: -1.0,
                    ..open()
                },
                "wind_min_m_per_s",
            ),
            (
                Requirements {
                    min_altitude_m: Some(3000.0),
                    max_altitude_m: Some(2000.0),
                    ..open()
                },
                "max_altitude_m",
            ),
            (
                Requirements {
                    min_drift_m: Some(500.0),
                    max_drift_m: Some(400.0),
                    ..open()
                },
                "max_drift_m",
            ),
            (
                Requirements {
                    limits: Limits {
                        max_stress_pa: Some(0.0),
                        ..open().limits
                    },
                    ..open()
                },
                "max_stress_pa",
            ),
            (
                Requirements {
                    limits: Limits {
                        min_safety_factor: Some(f64::NAN),
                        ..open().limits
                    },
                    ..open()
                },
                "min_safety_factor",
            ),
            (
                Requirements {
                    limits: Limits {
                        max_length_m: Some(-5.0),
                        ..open().limits
                    },
                    ..open()
                },
                "max_length_m",
            ),
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
        }
        // zero is a valid lower limit
        let zero = Requirements {
            min_altitude_m: Some(0.0),
            min_drift_m: Some(0.0),
            ..open()
        };
        assert!(zero.validate().is_ok());
    }
}

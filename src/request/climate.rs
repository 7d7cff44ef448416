//! The site-climate requests: one design over a set of measured profiles (`aerostat climate`),
//! and the smallest design reaching an availability (`aerostat design --profiles`).

use serde::Serialize;

use crate::climate::availability::{self, AvailabilityDesign, Target};
use crate::climate::{self, ClimateRow, Question, Summary};
use crate::config::{Config, Overrides};
use crate::error::{Error, Result};
use crate::measured::profiles::{Item, Profile, ProfileSet};
use crate::robust::Requirements;
use crate::sweep::Shard;

use super::Names;

/// The design checks of both requests: no measured wind of its own (the profiles are the
/// wind), no veer, and what the diameter is; with it the ground altitude given, if one was
/// (every sounding's ground, [`Overrides::resolve_with_ground`]).
fn site_design(design: &Overrides, names: Names) -> Result<(Config, Option<f64>)> {
    if let Some(p) = &design.wind_profile {
        return Err(Error::InvalidQuestion(format!(
            "{} {} does not apply with {}: each profile of the set is the wind",
            names.field("wind_profile"),
            p.display(),
            names.field("profiles")
        )));
    }
    let (config, given_ground_m) = design.resolve_with_ground()?;
    if config.wind.veer_deg_per_km != 0.0 {
        return Err(Error::InvalidParameter {
            field: names.field("veer_deg_per_km"),
            value: config.wind.veer_deg_per_km,
            expected: "0 with a set of profiles (each gives its own directions)".into(),
        });
    }
    if config.wind.profile == crate::config::WindProfileKind::Table {
        return Err(Error::InvalidQuestion(format!(
            "the design's config gives a measured wind ([wind] profile = \"table\"): it does \
             not apply with {}, whose profiles are the wind",
            names.field("profiles")
        )));
    }
    Ok((config, given_ground_m))
}

/// What an availability design of `config` searches: the diameters from the smallest balloon
/// that flies to `max_diameter_m` of the limits (default 15 m) every `d_step_m`.
///
/// # Errors
/// The balloon's errors (too small to fly at any size).
pub(super) fn target(
    config: Config,
    requirements: Requirements,
    availability: f64,
    d_step_m: f64,
) -> Result<Target> {
    let d_lo = crate::sweep::smallest_flying_diameter_m(&config, 0.01)?;
    let d_hi = requirements.limits.max_diameter_m.unwrap_or(15.0).max(d_lo);
    Ok(Target {
        config,
        requirements,
        availability,
        diameters_m: (d_lo, d_hi, d_step_m),
    })
}

/// `aerostat climate`: design (D, L) in every profile of a set.
#[derive(Debug, Clone)]
pub struct Climate {
    /// The design and its requirements.
    pub question: Question,
    /// The profiles.
    pub set: ProfileSet,
    /// The shard of the set this run evaluates (None: all).
    pub shard: Option<Shard>,
}

/// What a climate run records of itself (the JSON's and a Parquet part's metadata).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ClimateDesign {
    /// D [m].
    pub diameter_m: f64,
    /// L [m].
    pub tether_length_m: f64,
    /// The requirements checked, by name, with their limits (`free`: L ≤ L_max).
    pub requirements: Vec<(String, Option<f64>)>,
    /// The set's path.
    pub profiles: String,
    /// The set's format.
    pub profiles_format: String,
    /// The filters, as given.
    pub filters: String,
    /// The shard, `I/N` (empty for the whole set).
    pub shard: String,
}

/// `aerostat climate --json`.
#[derive(Debug, Clone, Serialize)]
pub struct ClimateDoc {
    /// The design, the requirements and the set.
    pub design: ClimateDesign,
    /// The summary.
    pub summary: Summary,
    /// One row per profile, in the order of the source.
    pub rows: Vec<ClimateRow>,
}

/// The requirements' names and limits as a document records them.
pub fn requirement_list(req: &Requirements) -> Vec<(String, Option<f64>)> {
    req.active()
        .into_iter()
        .map(|(r, l)| (r.name().to_owned(), l.is_finite().then_some(l)))
        .collect()
}

impl Climate {
    /// The request, checked: the design (diameter `diameter_m`, no wind profile of its own),
    /// the length, the requirements.
    ///
    /// # Errors
    /// The design's errors, a balloon that cannot lift itself, a length that is not positive,
    /// [`Requirements::validate`].
    pub fn new(
        design: &Overrides,
        diameter_m: f64,
        tether_length_m: f64,
        mut set: ProfileSet,
        requirements: Requirements,
        shard: Option<Shard>,
        names: Names,
    ) -> Result<Self> {
        if design.number("diameter_m").is_some() {
            return Err(Error::InvalidQuestion(format!(
                "{} does not apply to a climate: give the balloon as {}",
                names.field("diameter_m"),
                names.field("d_m")
            )));
        }
        crate::error::within(&names.field("d_m"), diameter_m, 0.1, 1000.0)?;
        crate::error::within(&names.field("l_m"), tether_length_m, 1e-3, 1e6)?;
        let (config, given_ground_m) = site_design(design, names)?;
        let config = config.with_diameter_m(diameter_m);
        config.validate()?;
        // a ground given is every sounding's ground, the heights measured from it
        set.ground.given_m = given_ground_m;
        let model = crate::model::Model::new(&config)?;
        crate::ascent::check_flies(&model)?;
        requirements.validate()?;
        Ok(Self {
            question: Question {
                config,
                tether_length_m,
                requirements,
            },
            set,
            shard,
        })
    }

    /// What this run records of itself.
    pub fn design(&self) -> ClimateDesign {
        ClimateDesign {
            diameter_m: self.question.config.balloon.diameter_m,
            tether_length_m: self.question.tether_length_m,
            requirements: requirement_list(&self.question.requirements),
            profiles: self.set.path.display().to_string(),
            profiles_format: self.set.format.name().to_owned(),
            filters: serde_json::to_string(&self.set.filters).unwrap_or_default(),
            shard: self
                .shard
                .map_or(String::new(), |s| format!("{}/{}", s.index, s.count)),
        }
    }

    /// Every profile (of the shard) evaluated, the rows handed to `sink` a chunk at a time
    /// in source order; the summary.
    ///
    /// # Errors
    /// A source that cannot be read, the sink's errors, a cancellation.
    pub fn answer(&self, sink: &mut dyn FnMut(&[ClimateRow]) -> Result<()>) -> Result<Summary> {
        let shard = self.shard;
        let keep = move |k: u64| shard.is_none_or(|s| s.holds(k as usize));
        climate::run(&self.question, self.set.items()?, &keep, sink)
    }

    /// [`Climate::answer`] with every row kept: the JSON document.
    ///
    /// # Errors
    /// As [`Climate::answer`].
    pub fn document(&self) -> Result<ClimateDoc> {
        let mut rows = Vec::new();
        let summary = self.answer(&mut |chunk| {
            if rows.len() + chunk.len() > climate::MAX_HELD_PROFILES {
                return Err(climate::too_many(
                    "profiles",
                    climate::MAX_HELD_PROFILES,
                    "a climate document (JSON or a figure; rows written to a CSV or Parquet \
                     file have no bound)",
                ));
            }
            rows.extend_from_slice(chunk);
            Ok(())
        })?;
        Ok(ClimateDoc {
            design: self.design(),
            summary,
            rows,
        })
    }
}

/// A profile that could not be used: its id and why.
pub type Skipped = (String, String);

/// `aerostat design --profiles … --availability A`.
#[derive(Debug, Clone)]
pub struct Availability {
    /// What the search asks.
    pub target: Target,
    /// The set.
    pub set: ProfileSet,
}

/// The answer of an availability design, as `design --json` prints it.
#[derive(Debug, Clone, Serialize)]
pub struct AvailabilityDoc {
    /// `feasible` or `infeasible`.
    pub status: crate::robust::search::Feasibility,
    /// The design found.
    pub design: AvailabilityPoint,
    /// The availability reached (a direct count on the answer) [-].
    pub availability: f64,
    /// The target [-].
    pub availability_target: f64,
    /// The requirement losing the most weight at the answer.
    pub binding: Option<String>,
    /// The requirements, by name, with their limits.
    pub requirements: Vec<(String, Option<f64>)>,
    /// The profiles the answer loses.
    pub lost_profiles: Vec<String>,
    /// Profiles skipped (unusable), with why.
    pub skipped_profiles: Vec<(String, String)>,
    /// The answer's climate summary.
    pub summary: Summary,
    /// The diameters scanned and the best availability at each.
    pub scan: Vec<(f64, f64)>,
}

/// The design of an availability answer.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct AvailabilityPoint {
    /// D [m].
    pub diameter_m: f64,
    /// L [m].
    pub tether_length_m: f64,
}

impl Availability {
    /// The request, checked: no diameter (it is the answer), no wind of its own, the target
    /// within (0, 1], the requirements; the diameters as [`target`] scans them.
    ///
    /// # Errors
    /// The design's errors, a target outside (0, 1], [`Requirements::validate`].
    pub fn new(
        design: &Overrides,
        mut set: ProfileSet,
        requirements: Requirements,
        availability: f64,
        d_step_m: f64,
        names: Names,
    ) -> Result<Self> {
        design.check_swept("design", names)?;
        let (config, given_ground_m) = site_design(design, names)?;
        set.ground.given_m = given_ground_m;
        if !(availability > 0.0 && availability <= 1.0) {
            return Err(Error::InvalidParameter {
                field: names.field("availability"),
                value: availability,
                expected: "within (0, 1]: the share of the profiles to fly in".into(),
            });
        }
        crate::error::within(&names.field("d_step_m"), d_step_m, 1e-3, 5.0)?;
        requirements.validate()?;
        Ok(Self {
            target: target(config, requirements, availability, d_step_m)?,
            set,
        })
    }

    /// The profiles of the set, read (the usable ones) and the skipped ones with why.
    ///
    /// # Errors
    /// A source that cannot be read.
    pub fn profiles(&self) -> Result<(Vec<Profile>, Vec<Skipped>)> {
        let (mut used, mut skipped) = (Vec::new(), Vec::new());
        let mut levels = 0usize;
        for item in self.set.items()? {
            match item? {
                Item::Profile(mut p) => {
                    levels += p.sounding.heights_m.len();
                    if used.len() == climate::MAX_HELD_PROFILES {
                        return Err(climate::too_many(
                            "usable profiles",
                            climate::MAX_HELD_PROFILES,
                            "an availability design",
                        ));
                    }
                    if levels > climate::MAX_HELD_LEVELS {
                        return Err(climate::too_many(
                            "levels",
                            climate::MAX_HELD_LEVELS,
                            "an availability design",
                        ));
                    }
                    p.sounding.shrink_to_fit();
                    used.push(p);
                }
                Item::Skipped { id, reason, .. } => skipped.push((id, reason)),
            }
        }
        Ok((used, skipped))
    }

    /// The design and its document.
    ///
    /// # Errors
    /// As [`Availability::profiles`], [`availability::design`].
    pub fn answer(&self) -> Result<(AvailabilityDesign, AvailabilityDoc)> {
        let (profiles, mut skipped) = self.profiles()?;
        let d = availability::design(&self.target, &profiles)?;
        skipped.extend(d.skipped_profiles.iter().cloned());
        let doc = AvailabilityDoc {
            status: d.status,
            design: AvailabilityPoint {
                diameter_m: d.diameter_m,
                tether_length_m: d.tether_length_m,
            },
            availability: d.availability,
            availability_target: d.availability_target,
            binding: d.binding.clone(),
            requirements: requirement_list(&self.target.requirements),
            lost_profiles: d.lost_profiles.clone(),
            skipped_profiles: skipped,
            summary: d.summary.clone(),
            scan: d.scan.clone(),
        };
        Ok((d, doc))
    }
}

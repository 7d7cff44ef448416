//! The robust-design requests: one requirement set over a wind range, and a CSV of them.

use std::path::Path;

use serde::Serialize;

use crate::config::{Config, Overrides, WindSpec};
use crate::error::Result;
use crate::robust::batch::RequirementSet;
use crate::robust::search::Feasibility;
use crate::robust::{self, DesignDoc, Requirements, RobustDesign, Seeds, ENVELOPE_SPEEDS};

use super::Names;

/// `aerostat design`: the smallest balloon (or shortest tether) meeting every requirement at
/// every reference wind speed of a range, seeded by a wind-axis database of that range.
#[derive(Debug, Clone)]
pub struct Design {
    /// The resolved design (without a diameter: the seeds sweep it).
    pub config: Config,
    /// The requirements and the wind range.
    pub requirements: Requirements,
    /// The wind range as given (its speeds sample the answer's worst-case check).
    pub winds: WindSpec,
}

impl Design {
    /// The request, checked: no diameter, the design, the requirements over the range of
    /// `winds` (`requirements` as given, its wind range set from `winds`).
    ///
    /// # Errors
    /// As [`Overrides::check_swept`], the design's errors, [`Requirements::validate`].
    pub fn new(
        design: &Overrides,
        winds: WindSpec,
        requirements: Requirements,
        names: Names,
    ) -> Result<Self> {
        design.check_swept("design", names)?;
        let config = design.resolve()?;
        Self::of(config, winds, requirements)
    }

    /// The request for a resolved design (a database's own, in Python).
    ///
    /// # Errors
    /// [`Requirements::validate`].
    pub fn of(config: Config, winds: WindSpec, requirements: Requirements) -> Result<Self> {
        let (lo, hi) = winds.bounds();
        let requirements = Requirements {
            wind_min_m_per_s: lo,
            wind_max_m_per_s: hi,
            ..requirements
        };
        requirements.validate()?;
        Ok(Self {
            config,
            requirements,
            winds,
        })
    }

    /// The wind range [m/s].
    pub fn range(&self) -> (f64, f64) {
        self.winds.bounds()
    }

    /// The robust design from `seeds` (a wind-axis database over [`Design::range`]).
    ///
    /// # Errors
    /// The search's errors.
    pub fn design(&self, seeds: &Seeds) -> Result<RobustDesign> {
        robust::design(&self.config, &self.requirements, seeds)
    }

    /// [`Design::design`] and its document (the design checked at [`ENVELOPE_SPEEDS`] speeds
    /// of the range).
    ///
    /// # Errors
    /// The search's errors.
    pub fn answer(&self, seeds: &Seeds) -> Result<(RobustDesign, DesignDoc)> {
        let answer = self.design(seeds)?;
        let speeds = self.winds.speeds(ENVELOPE_SPEEDS)?;
        let doc = DesignDoc::new(&self.config, &answer, &speeds);
        Ok((answer, doc))
    }
}

/// `aerostat design-batch`: robust designs for every row of a CSV of requirement sets, and
/// availability designs over a site's profiles for the rows that give an `availability`.
#[derive(Debug, Clone)]
pub struct DesignBatch {
    /// The resolved design (without a diameter).
    pub config: Config,
    /// The rows, each its requirements or what is wrong with it.
    pub sets: Vec<RequirementSet>,
    /// The site's usable profiles (read once), for the availability rows.
    pub profiles: Option<Vec<crate::measured::profiles::Profile>>,
}

/// How a row of a design batch was answered (its `status` column: `feasible`, `infeasible`, or
/// `error: ` and why).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DesignBatchStatus {
    /// Every requirement met at every speed.
    Feasible,
    /// The least-violating design only.
    Infeasible,
    /// The row could not be read or answered, and why.
    Error(String),
}

impl DesignBatchStatus {
    /// The status of an answer.
    fn of(status: Feasibility) -> Self {
        match status {
            Feasibility::Feasible => DesignBatchStatus::Feasible,
            Feasibility::Infeasible => DesignBatchStatus::Infeasible,
        }
    }

    /// As the outputs write it.
    pub fn text(&self) -> std::borrow::Cow<'_, str> {
        match self {
            DesignBatchStatus::Feasible => Feasibility::Feasible.name().into(),
            DesignBatchStatus::Infeasible => Feasibility::Infeasible.name().into(),
            DesignBatchStatus::Error(why) => format!("error: {why}").into(),
        }
    }
}

impl Serialize for DesignBatchStatus {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(&self.text())
    }
}

/// One row of a design batch's output (CSV, Parquet and JSON columns, in order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignBatchRow {
    /// The row's id.
    pub id: String,
    /// Lowest reference wind speed [m/s].
    pub wind_min_m_per_s: Option<f64>,
    /// Highest reference wind speed [m/s].
    pub wind_max_m_per_s: Option<f64>,
    /// How the row was answered.
    pub status: DesignBatchStatus,
    /// Balloon diameter D [m].
    pub diameter_m: Option<f64>,
    /// Released tether length L [m].
    pub tether_length_m: Option<f64>,
    /// The binding requirements, `name@speed` separated by `;`.
    pub binding: String,
    /// The smallest margin over the requirements and speeds [-].
    pub worst_margin: Option<f64>,
    /// An availability row's availability reached, counted on the answer's climate [-].
    pub availability: Option<f64>,
}

impl DesignBatchRow {
    /// The row `id` without an answer yet (an error until one is set), over `range` if any.
    fn empty(id: &str, range: Option<(f64, f64)>) -> Self {
        Self {
            id: id.to_owned(),
            wind_min_m_per_s: range.map(|r| r.0),
            wind_max_m_per_s: range.map(|r| r.1),
            status: DesignBatchStatus::Error(String::new()),
            diameter_m: None,
            tether_length_m: None,
            binding: String::new(),
            worst_margin: None,
            availability: None,
        }
    }
}

impl DesignBatch {
    /// The request, checked: no diameter, the design, the rows of `path` read (a bad row is
    /// kept with its reason, the rest still run).
    ///
    /// # Errors
    /// As [`Overrides::check_swept`], the design's errors, a file that cannot be read.
    pub fn new(
        design: &Overrides,
        path: &Path,
        profiles: Option<crate::measured::profiles::ProfileSet>,
        names: Names,
    ) -> Result<Self> {
        design.check_swept("design-batch", names)?;
        let config = design.resolve()?;
        let sets = robust::batch::read(path)?;
        let profiles = match profiles {
            None => None,
            Some(set) => {
                let mut used = Vec::new();
                for item in set.items()? {
                    if let crate::measured::profiles::Item::Profile(p) = item? {
                        used.push(p);
                    }
                }
                Some(used)
            }
        };
        Ok(Self {
            config,
            sets,
            profiles,
        })
    }

    /// The availability design of row `set` over the batch's profiles.
    fn by_availability(&self, set: &RequirementSet, target: f64) -> DesignBatchRow {
        let base = DesignBatchRow::empty(&set.id, None);
        let answer = (|| -> std::result::Result<_, String> {
            let req = set.requirements.clone()?;
            let profiles = self.profiles.as_ref().ok_or(
                "an availability row needs a set of profiles (design-batch --profiles SOURCE)",
            )?;
            let t = super::climate::target(self.config.clone(), req, target, 0.25)
                .map_err(|e| e.to_string())?;
            crate::climate::availability::design(&t, profiles).map_err(|e| e.to_string())
        })();
        match answer {
            Ok(d) => DesignBatchRow {
                status: DesignBatchStatus::of(d.status),
                diameter_m: Some(d.diameter_m),
                tether_length_m: Some(d.tether_length_m),
                binding: d.binding.unwrap_or_default(),
                availability: Some(d.availability),
                ..base
            },
            Err(e) => DesignBatchRow {
                status: DesignBatchStatus::Error(e),
                ..base
            },
        }
    }

    /// The wind ranges the rows ask for, each once, ascending.
    pub fn ranges(&self) -> Vec<(f64, f64)> {
        let mut ranges: Vec<(f64, f64)> = self
            .sets
            .iter()
            .filter(|s| s.availability.is_none())
            .filter_map(|s| s.requirements.as_ref().ok())
            .map(|r| (r.wind_min_m_per_s, r.wind_max_m_per_s))
            .collect();
        ranges.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        ranges.dedup();
        ranges
    }

    /// Every row answered in parallel, in input order; `seeds(A, B)` gives the seeds of a
    /// range (None fails the rows of that range).
    pub fn answer<'s>(
        &self,
        seeds: &(dyn Fn(f64, f64) -> Option<&'s Seeds> + Sync),
    ) -> Vec<DesignBatchRow> {
        let answers = robust::batch::run(&self.config, &self.sets, seeds);
        self.sets
            .iter()
            .zip(&answers)
            .map(|(set, answer)| {
                if let Some(target) = set.availability {
                    return self.by_availability(set, target);
                }
                let range = set
                    .requirements
                    .as_ref()
                    .ok()
                    .map(|r| (r.wind_min_m_per_s, r.wind_max_m_per_s));
                let base = DesignBatchRow::empty(&set.id, range);
                match answer {
                    Ok(d) => DesignBatchRow {
                        status: DesignBatchStatus::of(d.status),
                        diameter_m: Some(d.diameter_m),
                        tether_length_m: Some(d.tether_length_m),
                        binding: d
                            .binding()
                            .iter()
                            .map(|b| format!("{}@{}", b.requirement.name(), b.wind_speed_m_per_s))
                            .collect::<Vec<_>>()
                            .join(";"),
                        worst_margin: d.requirements.first().map(|b| b.margin),
                        ..base
                    },
                    Err(e) => DesignBatchRow {
                        status: DesignBatchStatus::Error(e.clone()),
                        ..base
                    },
                }
            })
            .collect()
    }
}

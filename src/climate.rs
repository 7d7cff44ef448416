//! A design's climate: one balloon (D) on one released length (L) in every measured profile of
//! a site ([`crate::measured::profiles`]) — one row per profile (free or grounded, H, X, east,
//! north, tensions, stress, safety factor, L_max, H_max, whether it meets every requirement
//! and which it misses) and a summary: the **availability** (the weighted share of the usable
//! profiles in which the design meets every requirement), percentiles 5/50/95 of H, X and the
//! top tension, the worst profile of each quantity, and the share lost to each requirement.
//!
//! Each profile is the wind as measured (not scaled: [`InWind::as_given`]); the site's ground
//! altitude is the sounding's station elevation unless the user set one (as for a single
//! profile). A profile that cannot be used is a `skipped` row with its reason and is not in
//! the availability's denominator; a profile the solver fails on is an `error` row and counts
//! as a loss (it does not meet the requirements). The summary is a function of the rows alone
//! ([`SummaryBuilder`]), so shards' rows merged give the summary of the whole set.
//!
//! Percentiles are weighted and of the inverted-CDF kind: the p-th percentile is the smallest
//! value whose cumulative weight reaches p·W — so a profile of weight 2 counts exactly as the
//! same profile twice.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ascent::{Hang, InWind};
use crate::config::{Config, WindProfileKind};
use crate::error::{Error, Result};
use crate::measured::profiles::{Item, Profile};
use crate::robust::{Quantities, Requirement, Requirements};

pub mod availability;

/// Profiles evaluated together (rayon over each chunk; rows leave in source order).
pub const CHUNK: usize = 512;

/// The most profiles held in memory at once: the rows of a climate document (JSON, a figure,
/// Python, the server) and the profiles of an availability design (which visits each many
/// times). Streamed to a file, a climate has no such bound. 200,000 is 27 years of four
/// soundings a day, or 23 years of hourly reanalysis, in ~300 MB at most.
pub const MAX_HELD_PROFILES: usize = 200_000;

/// The most levels an availability design holds in all (~240 MB of heights, speeds and
/// directions).
pub const MAX_HELD_LEVELS: usize = 10_000_000;

/// [`Error::InvalidQuestion`] for a set over `what` of [`MAX_HELD_PROFILES`] /
/// [`MAX_HELD_LEVELS`].
pub fn too_many(what: &str, limit: usize, instead: &str) -> Error {
    Error::InvalidQuestion(format!(
        "the set has over {limit} {what}, more than {instead} holds in memory: select fewer \
         (by date, hour or month) or split the set"
    ))
}

/// The base design and what the climate checks.
#[derive(Debug, Clone)]
pub struct Question {
    /// The design (its diameter the balloon's; its wind replaced by each profile).
    pub config: Config,
    /// The released tether length L [m].
    pub tether_length_m: f64,
    /// The requirements (the wind range is not used: each profile is its own wind).
    pub requirements: Requirements,
}

/// The design of `base` flying in profile `p`: its levels as a measured wind, a sounding's
/// ground (the altitude given to the set, else its own surface: [`crate::measured::sounding`])
/// as the ground altitude; a profile without one (a long table) flies at `base`'s.
///
/// # Errors
/// [`Config::validate`]'s, naming the profile's field.
pub fn profile_config(base: &Config, p: &Profile) -> Result<Config> {
    let mut c = base.clone();
    let s = &p.sounding;
    c.wind.profile = WindProfileKind::Table;
    c.wind.profile_file = None;
    c.wind.heights_m = s.heights_m.clone();
    c.wind.speeds_m_per_s = s.speeds_m_per_s.clone();
    c.wind.directions_deg = s.directions_deg.clone();
    c.wind.source = Some(s.source.clone());
    c.wind.scaled = false;
    if let Some(e) = s.source.station_elevation_m {
        c.site.ground_altitude_m = e;
    }
    c.validate()?;
    Ok(c)
}

/// How a design fared in one profile (the rows' `status` column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileStatus {
    /// All of the tether hangs free ([`Hang::Free`]).
    Free,
    /// Part of the tether lies on the ground ([`Hang::Grounded`]).
    Grounded,
    /// A lifting body without a stable trim in this wind: counted as a loss.
    NoStableTrim,
    /// The profile cannot be used (outside the availability's denominator).
    Skipped,
    /// The solver failed: counted as a loss.
    Error,
}

impl ProfileStatus {
    /// Every status, in the order of the rows' documentation.
    pub const ALL: [ProfileStatus; 5] = [
        ProfileStatus::Free,
        ProfileStatus::Grounded,
        ProfileStatus::NoStableTrim,
        ProfileStatus::Skipped,
        ProfileStatus::Error,
    ];

    /// The name in the outputs (`free`, `no_stable_trim`), the serde name.
    pub fn name(self) -> &'static str {
        match self {
            ProfileStatus::Free => "free",
            ProfileStatus::Grounded => "grounded",
            ProfileStatus::NoStableTrim => "no_stable_trim",
            ProfileStatus::Skipped => "skipped",
            ProfileStatus::Error => "error",
        }
    }

    /// Whether the design was flown (free or grounded).
    pub fn solved(self) -> bool {
        matches!(self, ProfileStatus::Free | ProfileStatus::Grounded)
    }
}

impl From<Hang> for ProfileStatus {
    fn from(h: Hang) -> Self {
        match h {
            Hang::Free => ProfileStatus::Free,
            Hang::Grounded => ProfileStatus::Grounded,
        }
    }
}

impl std::str::FromStr for ProfileStatus {
    type Err = crate::error::Error;

    fn from_str(s: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| {
                Error::Database(
                    format!(
                        "status {s:?} is not a climate row's (one of {})",
                        Self::ALL.map(Self::name).join(", ")
                    ),
                    None,
                )
            })
    }
}

/// One profile's row (CSV, Parquet and JSON columns, in order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClimateRow {
    /// The profile's position in the source (0-based, skipped profiles included): shards'
    /// rows merge in this order.
    pub index: u64,
    /// The profile's id.
    pub profile_id: String,
    /// Its time (ISO 8601 where it could be read).
    pub time: Option<String>,
    /// Its weight.
    pub weight: f64,
    /// How the design fared in this profile.
    pub status: ProfileStatus,
    /// Why a profile was skipped or failed (empty otherwise).
    pub reason: String,
    /// Balloon altitude H [m above ground].
    pub altitude_m: Option<f64>,
    /// Drift X, the horizontal distance from the anchor [m].
    pub drift_m: Option<f64>,
    /// The balloon east of the anchor [m].
    pub east_m: Option<f64>,
    /// The balloon north of the anchor [m].
    pub north_m: Option<f64>,
    /// Tension at the balloon [N].
    pub tension_top_n: Option<f64>,
    /// Tension at the anchor [N].
    pub tension_ground_n: Option<f64>,
    /// Largest stress along the tether [Pa].
    pub stress_max_pa: Option<f64>,
    /// Failure strength over the largest stress [-].
    pub safety_factor: Option<f64>,
    /// L_max in this profile [m].
    pub max_length_m: Option<f64>,
    /// H_max in this profile [m above ground].
    pub max_altitude_m: Option<f64>,
    /// The ground altitude the profile was flown at [m above sea level].
    pub ground_altitude_m: Option<f64>,
    /// The profile's highest level [m above ground]: above it the wind is held at that
    /// level's.
    pub profile_top_m: Option<f64>,
    /// Whether the balloon flies above the profile's highest level.
    pub above_profile: Option<bool>,
    /// Whether the design meets every requirement in this profile (free and error rows
    /// included; empty for skipped).
    pub meets: Option<bool>,
    /// The requirements missed, `;`-separated (`unsolved` for an error row).
    pub misses: String,
}

impl ClimateRow {
    fn empty(index: u64, id: &str, time: Option<String>, weight: f64) -> Self {
        Self {
            index,
            profile_id: id.to_owned(),
            time,
            weight,
            status: ProfileStatus::Error,
            reason: String::new(),
            altitude_m: None,
            drift_m: None,
            east_m: None,
            north_m: None,
            tension_top_n: None,
            tension_ground_n: None,
            stress_max_pa: None,
            safety_factor: None,
            max_length_m: None,
            max_altitude_m: None,
            ground_altitude_m: None,
            profile_top_m: None,
            above_profile: None,
            meets: None,
            misses: String::new(),
        }
    }

    /// Whether the profile was usable (in the availability's denominator).
    pub fn used(&self) -> bool {
        self.status != ProfileStatus::Skipped
    }
}

/// The requirements `q` misses (their names; `free`'s limit is the length).
pub fn misses(req: &Requirements, q: &Quantities) -> Vec<Requirement> {
    req.active()
        .into_iter()
        .filter(|&(r, limit)| {
            let limit = if r == Requirement::Free {
                q.tether_length_m
            } else {
                limit
            };
            Requirements::margin(r, limit, q) < 0.0
        })
        .map(|(r, _)| r)
        .collect()
}

/// The row of item `index` of a set.
pub fn evaluate(q: &Question, index: u64, item: &Item) -> ClimateRow {
    let p = match item {
        Item::Skipped { id, time, reason } => {
            return ClimateRow {
                status: ProfileStatus::Skipped,
                reason: reason.clone(),
                ..ClimateRow::empty(index, id, time.clone(), 0.0)
            }
        }
        Item::Profile(p) => p,
    };
    let mut row = ClimateRow::empty(index, &p.id, p.time.clone(), p.weight);
    let config = match profile_config(&q.config, p) {
        Ok(c) => c,
        Err(e) => {
            return ClimateRow {
                status: ProfileStatus::Skipped,
                reason: e.to_string(),
                weight: 0.0,
                ..row
            }
        }
    };
    row.ground_altitude_m = Some(config.site.ground_altitude_m);
    if let Some(offset) = p.sounding.source.surface_offset_m {
        row.reason = format!(
            "the sounding's own surface is {} m {} the ground used",
            crate::error::number(offset.abs()),
            if offset > 0.0 { "above" } else { "below" }
        );
    }
    row.profile_top_m = p.sounding.heights_m.last().copied();
    let solved = InWind::as_given(&config).and_then(|w| {
        let (hang, s) = w.at(q.tether_length_m, 0.0)?;
        Ok((hang, w.model.design(&s), w.reach.top))
    });
    match solved {
        Err(e @ crate::error::Error::NoStableTrim { .. }) => ClimateRow {
            status: ProfileStatus::NoStableTrim,
            reason: e.to_string(),
            meets: Some(false),
            misses: ProfileStatus::NoStableTrim.name().into(),
            ..row
        },
        Err(e) => ClimateRow {
            status: ProfileStatus::Error,
            reason: e.to_string(),
            meets: Some(false),
            misses: "unsolved".into(),
            ..row
        },
        Ok((hang, d, top)) => {
            let quantities = Quantities::of(&d, top.max_length_m);
            let missed = misses(&q.requirements, &quantities);
            ClimateRow {
                status: hang.into(),
                altitude_m: Some(d.altitude_m),
                drift_m: Some(d.drift_m),
                east_m: Some(d.east_m),
                north_m: Some(d.north_m),
                tension_top_n: Some(d.tension_top_n),
                tension_ground_n: Some(d.tension_ground_n),
                stress_max_pa: Some(d.stress_max_pa),
                safety_factor: Some(d.safety_factor),
                max_length_m: Some(top.max_length_m),
                max_altitude_m: Some(top.max_altitude_m),
                above_profile: row.profile_top_m.map(|t| d.altitude_m > t),
                meets: Some(missed.is_empty()),
                misses: missed
                    .iter()
                    .map(|r| r.name())
                    .collect::<Vec<_>>()
                    .join(";"),
                ..row
            }
        }
    }
}

/// Every item of `items` evaluated, `CHUNK` at a time in parallel, the rows handed to `sink`
/// in source order; only items `keep(index)` accepts are evaluated (a shard's). Returns the
/// summary of the rows.
///
/// # Errors
/// A source that cannot be read further, the sink's error, or a cancellation.
pub fn run(
    q: &Question,
    items: impl Iterator<Item = Result<Item>>,
    keep: &dyn Fn(u64) -> bool,
    sink: &mut dyn FnMut(&[ClimateRow]) -> Result<()>,
) -> Result<Summary> {
    let mut summary = SummaryBuilder::new();
    let mut chunk: Vec<(u64, Item)> = Vec::with_capacity(CHUNK);
    let mut flush = |chunk: &mut Vec<(u64, Item)>, summary: &mut SummaryBuilder| -> Result<()> {
        crate::cancel::check()?;
        let rows: Vec<ClimateRow> = chunk
            .par_iter()
            .map(crate::cancel::carry(|(k, item): &(u64, Item)| {
                evaluate(q, *k, item)
            }))
            .collect();
        crate::cancel::check()?;
        for r in &rows {
            summary.add(r);
        }
        chunk.clear();
        sink(&rows)
    };
    for (k, item) in items.enumerate() {
        let item = item?;
        let k = k as u64;
        if !keep(k) {
            continue;
        }
        chunk.push((k, item));
        if chunk.len() == CHUNK {
            flush(&mut chunk, &mut summary)?;
        }
    }
    if !chunk.is_empty() {
        flush(&mut chunk, &mut summary)?;
    }
    Ok(summary.finish())
}

/// The 5th, 50th and 95th weighted percentiles of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// 5th.
    pub p5: f64,
    /// 50th (the median).
    pub p50: f64,
    /// 95th.
    pub p95: f64,
}

/// The profile where a quantity is at its worst.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// Which quantity, and which way is worse (`lowest altitude_m`, …).
    pub quantity: String,
    /// The profile.
    pub profile_id: String,
    /// Its time.
    pub time: Option<String>,
    /// The value there.
    pub value: f64,
}

/// The share of the usable weight lost to one requirement (a profile missing two counts in
/// both).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lost {
    /// The requirement (`unsolved` for the profiles the solver failed on).
    pub requirement: String,
    /// Weighted share of the usable profiles that miss it [-].
    pub share: f64,
    /// How many profiles miss it.
    pub profiles: usize,
}

/// What a climate's rows add up to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Rows (every profile of the source that passed the filters).
    pub profiles: usize,
    /// Profiles that could not be used (not in the denominator).
    pub skipped: usize,
    /// Profiles the solver failed on (counted as losses).
    pub unsolved: usize,
    /// Profiles where the tether grounds (L > L_max).
    pub grounded: usize,
    /// Profiles where the balloon flies above the profile's highest level.
    pub above_profile: usize,
    /// Total weight of the usable profiles.
    pub weight_total: f64,
    /// The weighted share of the usable profiles where every requirement is met [-]
    /// (None without a usable profile).
    pub availability: Option<f64>,
    /// Percentiles of the altitude [m], over the solved profiles.
    pub altitude_m: Option<Percentiles>,
    /// Percentiles of the drift [m].
    pub drift_m: Option<Percentiles>,
    /// Percentiles of the tension at the balloon [N].
    pub tension_top_n: Option<Percentiles>,
    /// The worst profile for each quantity.
    pub worst: Vec<Worst>,
    /// The share lost to each requirement, largest first.
    pub lost_to: Vec<Lost>,
}

/// Builds a [`Summary`] from rows in any order (it keeps three values and a weight per
/// solved profile for the percentiles; everything else is running).
pub struct SummaryBuilder {
    profiles: usize,
    skipped: usize,
    unsolved: usize,
    grounded: usize,
    above: usize,
    weight: f64,
    met: f64,
    values: [Vec<(f64, f64)>; 3],
    worst: Vec<WorstSoFar>,
    lost: Vec<(String, f64, usize)>,
}

/// A quantity's name, whether larger is worse, and its worst row so far (value, index, id,
/// time).
type WorstSoFar = (String, bool, Option<(f64, u64, String, Option<String>)>);

/// The quantities whose worst profile a summary names: (column, worse is larger).
const WORST: [(&str, bool); 5] = [
    ("altitude_m", false),
    ("drift_m", true),
    ("tension_top_n", true),
    ("stress_max_pa", true),
    ("safety_factor", false),
];

impl Default for SummaryBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl SummaryBuilder {
    /// An empty summary.
    pub fn new() -> Self {
        Self {
            profiles: 0,
            skipped: 0,
            unsolved: 0,
            grounded: 0,
            above: 0,
            weight: 0.0,
            met: 0.0,
            values: [Vec::new(), Vec::new(), Vec::new()],
            worst: WORST
                .iter()
                .map(|&(n, larger)| (n.to_owned(), larger, None))
                .collect(),
            lost: Vec::new(),
        }
    }

    /// Add one row.
    pub fn add(&mut self, r: &ClimateRow) {
        self.profiles += 1;
        if !r.used() {
            self.skipped += 1;
            return;
        }
        self.weight += r.weight;
        if r.meets == Some(true) {
            self.met += r.weight;
        }
        match r.status {
            ProfileStatus::Error => self.unsolved += 1,
            ProfileStatus::Grounded => self.grounded += 1,
            _ => {}
        }
        if r.above_profile == Some(true) {
            self.above += 1;
        }
        for name in r.misses.split(';').filter(|m| !m.is_empty()) {
            match self.lost.iter_mut().find(|l| l.0 == name) {
                Some(l) => {
                    l.1 += r.weight;
                    l.2 += 1;
                }
                None => self.lost.push((name.to_owned(), r.weight, 1)),
            }
        }
        if r.altitude_m.is_none() {
            return; // skipped or unsolved: no quantities
        }
        for (k, v) in [r.altitude_m, r.drift_m, r.tension_top_n]
            .iter()
            .enumerate()
        {
            if let Some(v) = v {
                self.values[k].push((*v, r.weight));
            }
        }
        let value = |name: &str| match name {
            "altitude_m" => r.altitude_m,
            "drift_m" => r.drift_m,
            "tension_top_n" => r.tension_top_n,
            "stress_max_pa" => r.stress_max_pa,
            _ => r.safety_factor,
        };
        for (name, larger, best) in &mut self.worst {
            let Some(v) = value(name) else { continue };
            // worse, or as bad and earlier in the source: the same answer in any row order
            let replace = best.as_ref().is_none_or(|(b, i, _, _)| {
                let worse = if *larger { v > *b } else { v < *b };
                worse || (v == *b && r.index < *i)
            });
            if replace {
                *best = Some((v, r.index, r.profile_id.clone(), r.time.clone()));
            }
        }
    }

    /// The summary.
    pub fn finish(mut self) -> Summary {
        let w = self.weight;
        let share = |x: f64| if w > 0.0 { x / w } else { 0.0 };
        self.lost
            .sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        let [h, x, t] = self.values.map(percentiles);
        Summary {
            profiles: self.profiles,
            skipped: self.skipped,
            unsolved: self.unsolved,
            grounded: self.grounded,
            above_profile: self.above,
            weight_total: w,
            availability: (w > 0.0).then(|| self.met / w),
            altitude_m: h,
            drift_m: x,
            tension_top_n: t,
            worst: self
                .worst
                .into_iter()
                .filter_map(|(name, larger, best)| {
                    let (value, _, profile_id, time) = best?;
                    Some(Worst {
                        quantity: format!("{} {name}", if larger { "largest" } else { "lowest" }),
                        profile_id,
                        time,
                        value,
                    })
                })
                .collect(),
            lost_to: self
                .lost
                .into_iter()
                .map(|(requirement, x, profiles)| Lost {
                    requirement,
                    share: share(x),
                    profiles,
                })
                .collect(),
        }
    }
}

/// The weighted inverted-CDF percentile `p` of `(value, weight)` pairs sorted by value.
pub fn weighted_percentile(sorted: &[(f64, f64)], p: f64) -> Option<f64> {
    let total: f64 = sorted.iter().map(|v| v.1).sum();
    if sorted.is_empty() || total <= 0.0 {
        return None;
    }
    let target = p * total;
    let mut cumulative = 0.0;
    for &(v, w) in sorted {
        cumulative += w;
        // a relative slack so that 0.05 · 20 profiles of weight 1 reaches the first
        if w > 0.0 && cumulative >= target * (1.0 - 1e-12) {
            return Some(v);
        }
    }
    sorted.last().map(|v| v.0)
}

fn percentiles(mut v: Vec<(f64, f64)>) -> Option<Percentiles> {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    Some(Percentiles {
        p5: weighted_percentile(&v, 0.05)?,
        p50: weighted_percentile(&v, 0.5)?,
        p95: weighted_percentile(&v, 0.95)?,
    })
}

/// A climate's rows merged from shards: sorted by `index`, the summary of them all.
///
/// # Errors
/// [`Error::InvalidParameter`] when two rows claim one index (a shard given twice).
pub fn merge(mut rows: Vec<ClimateRow>) -> Result<(Vec<ClimateRow>, Summary)> {
    rows.sort_by_key(|r| r.index);
    if let Some(w) = rows.windows(2).find(|w| w[0].index == w[1].index) {
        return Err(Error::InvalidParameter {
            field: "--merge".into(),
            value: w[0].index as f64,
            expected: "each profile in one part only (a shard given twice?)".into(),
        });
    }
    let mut b = SummaryBuilder::new();
    for r in &rows {
        b.add(r);
    }
    Ok((rows, b.finish()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_weight_of_two_is_the_profile_twice_in_every_percentile() {
        let values = [3.0, 1.0, 4.0, 1.5, 9.0, 2.6, 5.3];
        for twice in 0..values.len() {
            let mut weighted: Vec<(f64, f64)> = values
                .iter()
                .enumerate()
                .map(|(k, &v)| (v, if k == twice { 2.0 } else { 1.0 }))
                .collect();
            let mut doubled: Vec<(f64, f64)> = values.iter().map(|&v| (v, 1.0)).collect();
            doubled.push((values[twice], 1.0));
            weighted.sort_by(|a, b| a.0.total_cmp(&b.0));
            doubled.sort_by(|a, b| a.0.total_cmp(&b.0));
            for p in [0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0] {
                assert_eq!(
                    weighted_percentile(&weighted, p),
                    weighted_percentile(&doubled, p),
                    "value {twice} at p = {p}"
                );
            }
        }
        // by hand: 20 values 1..=20 of weight 1: the 5th percentile is 1, the median 10, the
        // 95th 19
        let v: Vec<(f64, f64)> = (1..=20).map(|k| (f64::from(k), 1.0)).collect();
        assert_eq!(weighted_percentile(&v, 0.05), Some(1.0));
        assert_eq!(weighted_percentile(&v, 0.5), Some(10.0));
        assert_eq!(weighted_percentile(&v, 0.95), Some(19.0));
        assert_eq!(weighted_percentile(&[], 0.5), None);
    }

    fn row(index: u64, status: &str, weight: f64, h: f64, misses: &str) -> ClimateRow {
        let status: ProfileStatus = status.parse().unwrap();
        let solved = status.solved();
        ClimateRow {
            status,
            altitude_m: solved.then_some(h),
            drift_m: solved.then_some(2.0 * h),
            east_m: solved.then_some(2.0 * h),
            north_m: solved.then_some(0.0),
            tension_top_n: solved.then_some(100.0 + h),
            tension_ground_n: solved.then_some(90.0),
            stress_max_pa: solved.then_some(1e6 * h),
            safety_factor: solved.then_some(1e3 / h),
            max_length_m: solved.then_some(2000.0),
            max_altitude_m: solved.then_some(1500.0),
            meets: (status != ProfileStatus::Skipped).then_some(misses.is_empty()),
            misses: misses.into(),
            ..ClimateRow::empty(index, &format!("p{index}"), None, weight)
        }
    }

    #[test]
    fn the_summary_counts_by_weight_and_ignores_skipped_profiles() {
        let rows = vec![
            row(0, "free", 1.0, 500.0, ""),
            row(1, "free", 2.0, 300.0, "min_altitude_m"),
            row(2, "skipped", 0.0, 0.0, ""),
            row(3, "grounded", 1.0, 800.0, "free;max_drift_m"),
            row(4, "error", 1.0, 0.0, "unsolved"),
            row(5, "free", 3.0, 600.0, ""),
        ];
        let mut b = SummaryBuilder::new();
        for r in &rows {
            b.add(r);
        }
        let s = b.finish();
        // by hand: usable weight 8, met 1 + 3 = 4
        assert_eq!(
            (s.profiles, s.skipped, s.unsolved, s.grounded),
            (6, 1, 1, 1)
        );
        assert_eq!(s.weight_total, 8.0);
        assert_eq!(s.availability, Some(0.5));
        let lost: Vec<(&str, f64)> = s
            .lost_to
            .iter()
            .map(|l| (l.requirement.as_str(), l.share))
            .collect();
        assert_eq!(
            lost,
            [
                ("min_altitude_m", 0.25),
                ("free", 0.125),
                ("max_drift_m", 0.125),
                ("unsolved", 0.125)
            ]
        );
        assert_eq!(s.worst[0].quantity, "lowest altitude_m");
        assert_eq!(s.worst[0].profile_id, "p1");
        assert_eq!(s.worst[1].profile_id, "p3", "largest drift");
        // the median of altitudes (300 ×2, 500, 600 ×3, 800) by weight 7: 600
        assert_eq!(s.altitude_m.unwrap().p50, 600.0);
        // any row order (shards merged) gives the same summary
        let mut shuffled = rows.clone();
        shuffled.reverse();
        let (merged, again) = merge(shuffled).unwrap();
        assert_eq!(merged, rows);
        assert_eq!(again, s);
        let mut twice = rows.clone();
        twice.push(rows[0].clone());
        assert!(merge(twice).is_err());
    }
}

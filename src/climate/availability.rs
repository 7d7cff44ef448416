//! Availability design: the smallest balloon (then the shortest tether) whose availability over
//! a site's profiles is at least a target — or, with `--objective length`, the shortest tether
//! (then the smallest balloon).
//!
//! The availability A(D, L) = Σ w_p 1[p feasible at (D, L)] / Σ w_p is a step function of
//! (D, L), monotone in neither. How the search finds its answer:
//!
//! 1. **At one diameter, exactly in L.** Per profile the set of feasible lengths is found as a
//!    union of intervals: the margin (the smallest of the requirements' relative margins,
//!    [`Requirements::min_margin`]) at `LENGTH_SAMPLES` lengths spread over (0, L_max] (the
//!    profile's reach; beyond it when grounding is allowed), and each change of sign between two
//!    samples refined by a Brent root to [`LENGTH_TOLERANCE_M`], the end moved onto the feasible
//!    side. A sweep over L of the intervals' ends (weights added at a start, taken off after an
//!    end) then gives max_L A(D, L) and the shortest L reaching the target — exactly, given the
//!    per-profile sets. What it cannot see: a feasible window of one profile narrower than the
//!    spacing of the samples *and* between two infeasible samples.
//! 2. **In D, scanned then bisected.** max_L A is evaluated on a grid of diameters (`d_step_m`,
//!    default 0.25 m) from the smallest balloon that flies; the first grid diameter reaching the
//!    target brackets the answer with the one before, and bisection to [`DIAMETER_TOLERANCE_M`]
//!    finds where the target is first met inside that bracket. A diameter below the bracket
//!    that reaches the target only in a window narrower than the grid step is not seen (a test
//!    compares the answer with a brute-force grid).
//! 3. **The answer checked.** The climate of the answer ([`super::evaluate`], each profile
//!    solved afresh at (D*, L*)) gives the availability reached by a direct count and the
//!    profiles it loses; it is the number reported.
//!
//! With `--objective length`, step 2 keeps, over the grid, the diameter whose shortest
//! feasible L is the least, then refines it on a grid ten times finer around it.

use rayon::prelude::*;
use serde::Serialize;

use crate::ascent::InWind;
use crate::config::Config;
use crate::error::{Error, Result};
use crate::measured::profiles::Profile;
use crate::numerics::root;
use crate::robust::{Objective, Quantities, Requirements};

use super::{profile_config, ClimateRow, Question, Summary, SummaryBuilder};

/// Lengths sampled per profile and diameter before the roots.
pub const LENGTH_SAMPLES: usize = 16;
/// The tolerance of an interval's end [m].
pub const LENGTH_TOLERANCE_M: f64 = 1e-3;
/// The tolerance of the answer's diameter [m].
pub const DIAMETER_TOLERANCE_M: f64 = 1e-3;

/// What an availability design asks.
#[derive(Debug, Clone)]
pub struct Target {
    /// The design (its diameter is the answer's).
    pub config: Config,
    /// The requirements (their wind range unused).
    pub requirements: Requirements,
    /// The availability to reach, within (0, 1].
    pub availability: f64,
    /// The diameters searched [m]: from, to, step.
    pub diameters_m: (f64, f64, f64),
}

/// The feasible lengths of one profile at one diameter: closed intervals, ascending.
pub type Lengths = Vec<(f64, f64)>;

/// The feasible lengths of the balloon of `config` (its diameter set, its wind one profile),
/// with lengths up to `grounded_to_m` when grounding is allowed.
pub fn feasible_lengths(config: &Config, req: &Requirements, grounded_to_m: f64) -> Lengths {
    let Ok(w) = InWind::as_given(config) else {
        return Vec::new();
    };
    let active = req.active();
    let top = w.reach.top.max_length_m;
    // the smallest requirement margin of a state (−∞ where it is unsolved)
    let margin = |state: Result<(crate::ascent::Hang, crate::tether::TetherSolution)>| -> f64 {
        state.map_or(f64::NEG_INFINITY, |(_, s)| {
            req.min_margin(&active, &Quantities::of(&w.model.design(&s), top))
        })
    };
    let at = |l: f64| margin(w.at(l, 0.0));
    let end = if req.allow_grounded {
        grounded_to_m.max(top)
    } else {
        top
    };
    if end.is_nan() || end <= 0.0 {
        return Vec::new();
    }
    let mut ls: Vec<f64> = (1..=LENGTH_SAMPLES)
        .map(|k| top * k as f64 / LENGTH_SAMPLES as f64)
        .collect();
    if end > top {
        ls.extend(
            (1..=LENGTH_SAMPLES / 2)
                .map(|k| top + (end - top) * k as f64 / (LENGTH_SAMPLES / 2) as f64),
        );
    }
    let ms: Vec<f64> = w.at_lengths(&ls).into_iter().map(margin).collect();
    // the boundary between an infeasible `a` and a feasible `b` (its margin `mb`, as sampled),
    // on the feasible side; the sampled margins are the bracket's ends (a march at exactly
    // L_max, the tangency, may fail alone where the sampled ascent solved it: the bracket is
    // the samples')
    let boundary = |a: f64, b: f64, ma: f64, mb: f64| -> f64 {
        // feasible at `b` by a tie alone (the free requirement at exactly L_max: its margin is
        // 0 there): the root would be `b` itself, whatever lies between; bracket just inside
        let (b, mb) = if mb == 0.0 {
            let inside = b - (b - a) * 1e-6;
            match at(inside) {
                m if m > 0.0 => (inside, m),
                _ => return b,
            }
        } else {
            (b, mb)
        };
        let f = |l: f64| -> std::result::Result<f64, std::convert::Infallible> {
            let m = if l == a {
                ma
            } else if l == b {
                mb
            } else {
                at(l)
            };
            Ok(if m.is_finite() { m } else { -1e6 })
        };
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let x = match root::brent(f, lo, hi, LENGTH_TOLERANCE_M, 100) {
            Ok(r) => r.x,
            Err(_) => return b,
        };
        for step in [0.0, 1.0, 2.0, 4.0] {
            let c = x + (b - a).signum() * step * LENGTH_TOLERANCE_M;
            if (c - b) * (c - a) <= 0.0 && at(c) >= 0.0 {
                return c;
            }
        }
        b
    };
    let mut out: Lengths = Vec::new();
    let mut start: Option<f64> = None;
    // the first sample: feasible from the tether's shortest lengths, or from a root below it
    let tiny = ls[0] * 1e-3;
    if ms[0] >= 0.0 {
        let m_tiny = at(tiny);
        start = Some(if m_tiny >= 0.0 {
            tiny
        } else {
            boundary(tiny, ls[0], m_tiny, ms[0])
        });
    }
    for k in 1..ls.len() {
        match (ms[k - 1] >= 0.0, ms[k] >= 0.0) {
            (false, true) => start = Some(boundary(ls[k - 1], ls[k], ms[k - 1], ms[k])),
            (true, false) => {
                let e = boundary(ls[k], ls[k - 1], ms[k], ms[k - 1]);
                if let Some(s) = start.take() {
                    out.push((s, e));
                }
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, *ls.last().unwrap_or(&s)));
    }
    out
}

/// The sweep over L: the largest weighted share of profiles whose sets hold a common L, and
/// the shortest L where the share reaches `target` (None if it never does).
pub fn best_length(sets: &[(f64, &Lengths)], target: f64) -> (f64, Option<f64>) {
    let total: f64 = sets.iter().map(|s| s.0).sum();
    if total <= 0.0 {
        return (0.0, None);
    }
    // (length, 0 for a start and 1 for an end, weight): starts first at one length
    let mut events: Vec<(f64, u8, f64)> = sets
        .iter()
        .flat_map(|(w, ls)| ls.iter().flat_map(move |&(a, b)| [(a, 0, *w), (b, 1, *w)]))
        .collect();
    events.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    let need = target * total * (1.0 - 1e-12);
    let (mut cover, mut best, mut first) = (0.0_f64, 0.0_f64, None);
    for (l, kind, w) in events {
        if kind == 0 {
            cover += w;
            if cover >= need && first.is_none() {
                first = Some(l);
            }
            best = best.max(cover);
        } else {
            cover -= w;
        }
    }
    (best / total, first)
}

/// One diameter's result.
#[derive(Debug, Clone)]
struct AtDiameter {
    d: f64,
    best: f64,
    first: Option<f64>,
}

/// The profiles a design can fly in (checked once; each one's design is made again where it
/// is solved, so that memory holds the levels once, not a configuration per profile).
struct Site<'a> {
    target: &'a Target,
    profiles: Vec<&'a Profile>,
    grounded_to_m: f64,
}

impl Site<'_> {
    fn at(&self, d: f64) -> AtDiameter {
        self.reaching(d, self.target.availability)
    }

    /// max_L A at `d` and the shortest L where A reaches `share`.
    fn reaching(&self, d: f64, share: f64) -> AtDiameter {
        let base = self.target.config.with_diameter_m(d);
        let sets: Vec<Lengths> = self
            .profiles
            .par_iter()
            .map(crate::cancel::carry(|p: &&Profile| {
                match profile_config(&base, p) {
                    Ok(c) => feasible_lengths(&c, &self.target.requirements, self.grounded_to_m),
                    Err(_) => Vec::new(),
                }
            }))
            .collect();
        let weighted: Vec<(f64, &Lengths)> = self
            .profiles
            .iter()
            .zip(&sets)
            .map(|(p, s)| (p.weight, s))
            .collect();
        let (best, first) = best_length(&weighted, share);
        AtDiameter { d, best, first }
    }
}

/// The answer of an availability design.
#[derive(Debug, Clone, Serialize)]
pub struct AvailabilityDesign {
    /// `feasible` (the target reached) or `infeasible` (the best availability found).
    pub status: crate::robust::search::Feasibility,
    /// The balloon diameter D [m].
    pub diameter_m: f64,
    /// The released tether length L [m].
    pub tether_length_m: f64,
    /// The target [-].
    pub availability_target: f64,
    /// The availability reached, counted directly on the answer's climate [-].
    pub availability: f64,
    /// The requirement that loses the most weight at the answer (None when none is lost).
    pub binding: Option<String>,
    /// The profiles the answer loses (ids, in source order).
    pub lost_profiles: Vec<String>,
    /// Profiles that cannot be flown in this design (a level out of the design's range):
    /// (id, why); left out of the search and of the availability.
    pub skipped_profiles: Vec<(String, String)>,
    /// The answer's climate summary.
    pub summary: Summary,
    /// The diameters evaluated and the best availability at each: (D [m], max over L of A).
    pub scan: Vec<(f64, f64)>,
}

/// The availability design over `profiles` (usable ones; weights as given).
///
/// # Errors
/// [`Error::InvalidParameter`] for a target outside (0, 1] or no profile with weight; a
/// cancellation.
pub fn design(target: &Target, profiles: &[Profile]) -> Result<AvailabilityDesign> {
    crate::error::within_open("availability", target.availability, 0.0, 1.0 + 1e-15)?;
    let usable: Vec<&Profile> = profiles
        .iter()
        .filter(|p| profile_config(&target.config, p).is_ok())
        .collect();
    if usable.iter().map(|p| p.weight).sum::<f64>() <= 0.0 {
        return Err(Error::InvalidParameter {
            field: "profiles".into(),
            value: usable.len() as f64,
            expected: "at least one usable profile with a weight > 0".into(),
        });
    }
    let grounded_to_m = target.requirements.limits.max_length_m.unwrap_or(20_000.0);
    let site = Site {
        target,
        profiles: usable,
        grounded_to_m,
    };
    let (d_lo, d_hi, step) = target.diameters_m;
    let n = ((d_hi - d_lo) / step).ceil().max(0.0) as usize;
    let grid: Vec<f64> = (0..=n)
        .map(|k| (d_lo + k as f64 * step).min(d_hi))
        .collect();
    let mut scan: Vec<AtDiameter> = Vec::new();
    let mut chosen: Option<(f64, f64)> = None;
    let length_first = target.requirements.objective == Objective::Length;
    for &d in &grid {
        crate::cancel::check()?;
        let r = site.at(d);
        scan.push(r.clone());
        if r.first.is_some() && !length_first {
            break;
        }
    }
    if length_first {
        let best = scan
            .iter()
            .filter_map(|r| r.first.map(|l| (r.d, l)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((d0, _)) = best {
            let fine: Vec<f64> = (-9..=9)
                .map(|k| d0 + k as f64 * step / 10.0)
                .filter(|&d| d >= d_lo && d <= d_hi)
                .collect();
            let refined = fine
                .par_iter()
                .map(|&d| site.at(d))
                .filter_map(|r| r.first.map(|l| (r.d, l)))
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
            chosen = refined.or(best);
        }
    } else if let Some(k) = scan.iter().position(|r| r.first.is_some()) {
        let mut hi = scan[k].clone();
        if k > 0 {
            let mut lo = scan[k - 1].d;
            while hi.d - lo > DIAMETER_TOLERANCE_M {
                crate::cancel::check()?;
                let mid = site.at(0.5 * (lo + hi.d));
                if mid.first.is_some() {
                    hi = mid;
                } else {
                    lo = mid.d;
                }
            }
        }
        chosen = hi.first.map(|l| (hi.d, l));
    }
    let status = if chosen.is_some() {
        crate::robust::search::Feasibility::Feasible
    } else {
        crate::robust::search::Feasibility::Infeasible
    };
    // no design reaches the target: the best availability found, at its shortest length
    let (d, l) = match chosen {
        Some(x) => x,
        None => {
            let best = scan
                .iter()
                .max_by(|a, b| a.best.total_cmp(&b.best).then(b.d.total_cmp(&a.d)))
                .map_or(d_lo, |r| r.d);
            let share = scan.iter().find(|r| r.d == best).map_or(0.0, |r| r.best);
            (best, site.reaching(best, share).first.unwrap_or(0.0))
        }
    };
    // the answer's climate, counted directly
    let q = Question {
        config: target.config.with_diameter_m(d),
        tether_length_m: l.max(f64::MIN_POSITIVE),
        requirements: target.requirements.clone(),
    };
    let rows: Vec<ClimateRow> = profiles
        .par_iter()
        .enumerate()
        .map(crate::cancel::carry(|(k, p): (usize, &Profile)| {
            super::evaluate(
                &q,
                k as u64,
                &crate::measured::profiles::Item::Profile(p.clone()),
            )
        }))
        .collect();
    crate::cancel::check()?;
    let mut b = SummaryBuilder::new();
    for r in &rows {
        b.add(r);
    }
    let summary = b.finish();
    Ok(AvailabilityDesign {
        status,
        diameter_m: d,
        tether_length_m: l,
        availability_target: target.availability,
        availability: summary.availability.unwrap_or(0.0),
        binding: summary.lost_to.first().map(|x| x.requirement.clone()),
        lost_profiles: rows
            .iter()
            .filter(|r| r.meets == Some(false))
            .map(|r| r.profile_id.clone())
            .collect(),
        skipped_profiles: rows
            .iter()
            .filter(|r| !r.used())
            .map(|r| (r.profile_id.clone(), r.reason.clone()))
            .collect(),
        summary,
        scan: scan.iter().map(|r| (r.d, r.best)).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_over_lengths_counts_overlapping_intervals_by_weight() {
        let a: Lengths = vec![(100.0, 500.0), (700.0, 900.0)];
        let b: Lengths = vec![(400.0, 800.0)];
        let c: Lengths = vec![(450.0, 460.0)];
        let none: Lengths = vec![];
        let sets = [(1.0, &a), (2.0, &b), (1.0, &c), (1.0, &none)];
        // by hand: at 450–460 a, b, c hold: weight 4 of 5
        let (best, first) = best_length(&sets, 0.8);
        assert!((best - 0.8).abs() < 1e-15);
        assert_eq!(first, Some(450.0));
        // 3 of 5 first at 400 (a and b)
        assert_eq!(best_length(&sets, 0.6).1, Some(400.0));
        // touching ends count together (closed intervals)
        let d: Lengths = vec![(800.0, 1000.0)];
        let sets = [(1.0, &b), (1.0, &d)];
        assert_eq!(best_length(&sets, 1.0), (1.0, Some(800.0)));
        assert_eq!(best_length(&sets[..0], 0.5), (0.0, None));
        // a weight of two is the set twice
        let twice = [(1.0, &a), (1.0, &a), (1.0, &b)];
        let weighted = [(2.0, &a), (1.0, &b)];
        for t in [0.3, 0.5, 0.66, 0.9, 1.0] {
            assert_eq!(best_length(&twice, t), best_length(&weighted, t), "{t}");
        }
    }
}

//! The search of a robust design on the model, from the seeds (see the module doc of
//! [`super`]).

use serde::Serialize;

use crate::config::Config;
use crate::error::{Error, Result};
use crate::numerics::{minimise, root};

use super::{smallest, worst_over_range, BalloonInWinds, Binding, Objective, Requirements, Seeds};

/// Tolerance of the primary variable: D to 2e-5 m, L to 1e-3 m.
const DIAMETER_TOL_M: f64 = 2e-5;
const LENGTH_TOL_M: f64 = 1e-3;
/// A requirement whose worst margin is at most this binds the answer.
pub const BINDING_MARGIN: f64 = 1e-3;
/// Refinement between the winds counts as a miss below this margin.
pub const MISS_MARGIN: f64 = -1e-7;
/// Rounds of the exchange (winds added where a requirement was missed between samples).
const EXCHANGE_ROUNDS: usize = 4;

/// The even grid of wind speeds an answer is checked on before it is accepted (what the
/// robust tests hold it to).
const CHECK_WINDS: usize = 41;

/// `feasible` or `infeasible`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Feasibility {
    /// Every requirement holds at every wind of the range.
    Feasible,
    /// None can: the answer is the least-violating design.
    Infeasible,
}

impl Feasibility {
    /// Its name, as outputs write it (the serde name).
    pub fn name(self) -> &'static str {
        match self {
            Feasibility::Feasible => "feasible",
            Feasibility::Infeasible => "infeasible",
        }
    }
}

/// The answer of a robust design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobustDesign {
    /// Feasible or not.
    pub status: Feasibility,
    /// Balloon diameter D [m].
    pub diameter_m: f64,
    /// Released tether length L [m].
    pub tether_length_m: f64,
    /// Every requirement's worst case over the range, smallest margin first.
    pub requirements: Vec<Binding>,
    /// The winds the search held the design to (the seeds' and any added between them) [m/s].
    pub winds_m_per_s: Vec<f64>,
}

impl RobustDesign {
    /// The requirements that bind (margin ≤ [`BINDING_MARGIN`]; all missed ones when
    /// infeasible).
    pub fn binding(&self) -> Vec<Binding> {
        self.requirements
            .iter()
            .filter(|b| b.margin <= BINDING_MARGIN)
            .copied()
            .collect()
    }
}

/// The robust margin of (D, L) and the best secondary variable for a primary value.
struct Best {
    margin: f64,
    secondary: f64,
}

/// The robust design for `req` in `config`'s model, seeded by `seeds` (a wind-axis database
/// whose speeds span exactly [A, B]).
///
/// # Errors
/// [`Error::InvalidParameter`] for bad requirements or seeds whose winds are not the range.
pub fn design(config: &Config, req: &Requirements, seeds: &Seeds) -> Result<RobustDesign> {
    req.validate()?;
    let w = &seeds.winds_m_per_s;
    let spans = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    if w.is_empty()
        || !spans(w[0], req.wind_min_m_per_s)
        || !spans(w[w.len() - 1], req.wind_max_m_per_s)
    {
        return Err(Error::InvalidParameter {
            field: "seed database wind axis".into(),
            value: w.first().copied().unwrap_or(f64::NAN),
            expected: format!(
                "speeds from {} to {} m/s (the requirement's range)",
                req.wind_min_m_per_s, req.wind_max_m_per_s
            ),
        });
    }
    let active = req.active();
    let margins = seeds.margins(req, &active);
    let n_u = seeds.n_u;
    let d_cap = req.limits.max_diameter_m.unwrap_or(f64::INFINITY);
    let l_cap = req.limits.max_length_m.unwrap_or(f64::INFINITY);
    let usable = |k: usize| seeds.diameters[k / n_u] <= d_cap && seeds.lengths[k] <= l_cap;
    let mut winds = w.clone();
    // The primary search interval and its best cell, from the seeds.
    let feasible_cell = (0..margins.len())
        .filter(|&k| usable(k) && margins[k] >= 0.0)
        .min_by(|&a, &b| primary(req, seeds, a).total_cmp(&primary(req, seeds, b)));
    let best_cell = (0..margins.len())
        .filter(|&k| usable(k))
        .max_by(|&a, &b| margins[a].total_cmp(&margins[b]));
    let Some(best_cell) = best_cell else {
        return Err(Error::InvalidParameter {
            field: "max_diameter_m / max_length_m".into(),
            value: d_cap.min(l_cap),
            expected: "limits that leave some designs of the seed database".into(),
        });
    };
    let d_step = seeds
        .diameters
        .get(1)
        .map_or(0.01, |d1| d1 - seeds.diameters[0]);
    let d_min = seeds.diameters[0];
    let d_max = seeds.diameters[seeds.diameters.len() - 1].min(d_cap);
    // the primary search's feasible end and its step, from the seeds' best feasible cell
    let (mut hi, step) = match feasible_cell {
        Some(cell) => (
            primary(req, seeds, cell),
            seeds.lengths[cell] / (n_u - 1).max(1) as f64,
        ),
        None => {
            // no feasible cell: the least-violating design, the best diameter near the best
            // cell on the model
            let i = best_cell / n_u;
            let (lo, hi) = (
                (seeds.diameters[i] - d_step).max(d_min),
                (seeds.diameters[i] + d_step).min(d_max),
            );
            let f = |d: f64| -> std::result::Result<f64, std::convert::Infallible> {
                Ok(-best_length(config, req, &winds, d, l_cap).margin)
            };
            let d = minimise::brent(f, lo, hi, 1e-4, 60)
                .map(|m| m.x)
                .unwrap_or(seeds.diameters[i]);
            let at = best_length(config, req, &winds, d, l_cap);
            if at.margin < 0.0 {
                return Ok(answer(
                    config,
                    req,
                    Feasibility::Infeasible,
                    d,
                    at.secondary,
                    winds,
                    None,
                ));
            }
            // on the model it meets them all: the feasible designs lie between the seeds'
            // lengths (a band narrower than their spacing), so the search starts from it
            let (d, l) = (d, at.secondary);
            let p = match req.objective {
                Objective::Diameter => d,
                Objective::Length => l,
            };
            (p, l / (n_u - 1).max(1) as f64)
        }
    };
    let mut lo = match req.objective {
        Objective::Diameter => (hi - d_step).max(d_min - d_step),
        Objective::Length => (hi - step).max(0.0),
    };
    let best = |p: f64, winds: &[f64]| -> Best {
        match req.objective {
            Objective::Diameter => best_length(config, req, winds, p, l_cap),
            Objective::Length => best_diameter(config, req, winds, p, d_min, d_max, d_step),
        }
    };
    let tol = match req.objective {
        Objective::Diameter => DIAMETER_TOL_M,
        Objective::Length => LENGTH_TOL_M,
    };
    let (mut p, mut s);
    let mut rounds = 0;
    let mut last_worst;
    loop {
        // a cancelled search sees every design unsolved: stop rather than answer that
        crate::cancel::check()?;
        // hi feasible, lo not (widen either end until so)
        let mut at_hi = best(hi, &winds);
        let limit = match req.objective {
            Objective::Diameter => d_max,
            Objective::Length => l_cap.min(1e6),
        };
        while at_hi.margin < 0.0 && hi < limit {
            let width = (hi - lo).max(tol * 100.0);
            lo = hi;
            hi = (hi + 4.0 * width).min(limit);
            at_hi = best(hi, &winds);
        }
        if at_hi.margin < 0.0 {
            let (d, l) = point(req, hi, at_hi.secondary);
            return Ok(answer(
                config,
                req,
                Feasibility::Infeasible,
                d,
                l,
                winds,
                None,
            ));
        }
        while lo > 0.0 && best(lo, &winds).margin >= 0.0 {
            let width = hi - lo;
            hi = lo;
            lo = (lo - 2.0 * width).max(0.0);
        }
        // best(p) is continuous in p: Brent–Dekker on its sign change (superlinear, a handful
        // of evaluations), then bisection keeps the feasible side to `tol`
        let mut keep = at_hi.secondary;
        let at_lo = best(lo, &winds).margin;
        let f = |x: f64| -> std::result::Result<f64, std::convert::Infallible> {
            Ok(best(x, &winds).margin)
        };
        if at_lo < 0.0 {
            if let Ok(r) = root::brent_to(f, lo, hi, tol, 0.0, 40) {
                // the root to within `tol` on either side: close the bracket around it
                let at = best(r.x, &winds);
                let (inner, outer) = if at.margin >= 0.0 {
                    hi = r.x;
                    keep = at.secondary;
                    (r.x - tol, lo)
                } else {
                    lo = r.x;
                    (r.x + tol, hi)
                };
                if (inner - outer).abs() < (r.x - outer).abs() {
                    let b = best(inner, &winds);
                    if b.margin >= 0.0 {
                        hi = inner;
                        keep = b.secondary;
                    } else {
                        lo = inner;
                    }
                }
            }
        }
        while hi - lo > tol {
            let mid = 0.5 * (lo + hi);
            let b = best(mid, &winds);
            if b.margin >= 0.0 {
                hi = mid;
                keep = b.secondary;
            } else {
                lo = mid;
            }
        }
        p = hi;
        s = shortest_secondary(config, req, &winds, p, keep);
        let (d, l) = point(req, p, s);
        rounds += 1;
        let worst = worst_over_range(config, req, d, l, &winds);
        last_worst = Some(worst.clone());
        let new_misses = |worst: &[Binding]| -> Vec<f64> {
            worst
                .iter()
                .filter(|b| b.margin < MISS_MARGIN)
                .map(|b| b.wind_speed_m_per_s)
                .filter(|v| !winds.iter().any(|x| (x - v).abs() < 1e-9))
                .collect()
        };
        let mut missed = new_misses(&worst);
        if missed.is_empty() && rounds <= EXCHANGE_ROUNDS {
            // The worst case is refined next to the held winds' worst, which misses a minimum
            // elsewhere when a quantity jumps with the wind (a fold of the ascent path; in a
            // wind that turns, the balloon's place): check the candidate on an even grid of
            // CHECK_WINDS speeds too, and hold it to any it fails.
            let (a, b) = (req.wind_min_m_per_s, req.wind_max_m_per_s);
            let check: Vec<f64> = (0..CHECK_WINDS)
                .map(|k| a + (b - a) * k as f64 / (CHECK_WINDS - 1) as f64)
                .collect();
            let dense = worst_over_range(config, req, d, l, &check);
            missed = new_misses(&dense);
            if !missed.is_empty() {
                last_worst = Some(dense);
            }
        }
        if missed.is_empty() || rounds > EXCHANGE_ROUNDS {
            break;
        }
        winds.extend(missed);
        winds.sort_by(f64::total_cmp);
    }
    crate::cancel::check()?;
    let (d, l) = point(req, p, s);
    Ok(answer(
        config,
        req,
        Feasibility::Feasible,
        d,
        l,
        winds,
        last_worst,
    ))
}

/// (D, L) from the primary and secondary variables of the objective.
fn point(req: &Requirements, primary: f64, secondary: f64) -> (f64, f64) {
    match req.objective {
        Objective::Diameter => (primary, secondary),
        Objective::Length => (secondary, primary),
    }
}

/// The primary variable of seed cell `k`.
fn primary(req: &Requirements, seeds: &Seeds, k: usize) -> f64 {
    match req.objective {
        Objective::Diameter => seeds.diameters[k / seeds.n_u],
        Objective::Length => seeds.lengths[k],
    }
}

fn answer(
    config: &Config,
    req: &Requirements,
    status: Feasibility,
    d: f64,
    l: f64,
    winds: Vec<f64>,
    worst: Option<Vec<Binding>>,
) -> RobustDesign {
    let mut requirements = worst.unwrap_or_else(|| worst_over_range(config, req, d, l, &winds));
    requirements.sort_by(|a, b| a.margin.total_cmp(&b.margin));
    let status = if requirements.iter().any(|b| b.margin < MISS_MARGIN) {
        Feasibility::Infeasible
    } else {
        status
    };
    RobustDesign {
        status,
        diameter_m: d,
        tether_length_m: l,
        requirements,
        winds_m_per_s: winds,
    }
}

/// The best robust margin of balloon `d` over L ∈ [0, min(L*, cap)], and where: a scan of
/// 24 lengths, then, where the two requirements smallest on either side of the best scan point
/// differ (the maximum of a minimum is their crossing, a kink), a Brent–Dekker root of their
/// difference; else Brent's minimiser on the bracket.
fn best_length(config: &Config, req: &Requirements, winds: &[f64], d: f64, l_cap: f64) -> Best {
    let balloon = BalloonInWinds::new(config, d, winds);
    let active = req.active();
    let top = balloon.longest_m().min(l_cap);
    if top <= 0.0 || active.is_empty() {
        return Best {
            margin: if top <= 0.0 {
                super::UNSOLVED_MARGIN
            } else {
                f64::INFINITY
            },
            secondary: 0.0,
        };
    }
    let n = 24;
    let ls: Vec<f64> = (0..=n).map(|k| top * k as f64 / n as f64).collect();
    let parts = balloon.parts_at(&active, &ls);
    let margins: Vec<f64> = parts.iter().map(|p| smallest(p)).collect();
    let k = (0..=n)
        .max_by(|&a, &b| margins[a].total_cmp(&margins[b]))
        .unwrap_or(0);
    let scanned = Best {
        margin: margins[k],
        secondary: ls[k],
    };
    let lowest = |p: &[f64]| {
        (0..p.len())
            .min_by(|&a, &b| p[a].total_cmp(&p[b]))
            .unwrap_or(0)
    };
    let keep_better = |b: Best| {
        if b.margin > scanned.margin {
            b
        } else {
            Best { ..scanned }
        }
    };
    // the crossing on whichever side of the best point the smallest requirement changes
    for (a, b) in [(k.saturating_sub(1), k), (k, (k + 1).min(n))] {
        let (ia, ib) = (lowest(&parts[a]), lowest(&parts[b]));
        if a == b || ia == ib {
            continue;
        }
        let g = |l: f64| -> std::result::Result<f64, std::convert::Infallible> {
            let p = balloon.parts(&active, l);
            Ok(p[ia] - p[ib])
        };
        if let Ok(r) = root::brent_to(g, ls[a], ls[b], 1e-3, 0.0, 60) {
            let m = smallest(&balloon.parts(&active, r.x));
            if m > scanned.margin {
                return Best {
                    margin: m,
                    secondary: r.x,
                };
            }
        }
    }
    let (lo, hi) = (ls[k.saturating_sub(1)], ls[(k + 1).min(n)]);
    let f = |l: f64| -> std::result::Result<f64, std::convert::Infallible> {
        Ok(-smallest(&balloon.parts(&active, l)))
    };
    match minimise::brent(f, lo, hi, 1e-2, 80) {
        Ok(m) => keep_better(Best {
            margin: -m.value,
            secondary: m.x,
        }),
        Err(_) => scanned,
    }
}

/// The best robust margin at tether length `l` over D (a scan of the seed diameters' range in
/// 16 steps, then Brent), and where.
fn best_diameter(
    config: &Config,
    req: &Requirements,
    winds: &[f64],
    l: f64,
    d_min: f64,
    d_max: f64,
    d_step: f64,
) -> Best {
    let active = req.active();
    let margin = |d: f64| BalloonInWinds::new(config, d, winds).margin(req, &active, l);
    let n = 16;
    let scan: Vec<(f64, f64)> = (0..=n)
        .map(|k| {
            let d = d_min + (d_max - d_min) * k as f64 / n as f64;
            (d, margin(d))
        })
        .collect();
    let k = (0..scan.len())
        .max_by(|&a, &b| scan[a].1.total_cmp(&scan[b].1))
        .unwrap_or(0);
    let (lo, hi) = (scan[k.saturating_sub(1)].0, scan[(k + 1).min(n)].0);
    let f = |d: f64| -> std::result::Result<f64, std::convert::Infallible> { Ok(-margin(d)) };
    match minimise::brent(f, lo, hi, 0.1 * d_step.min(1e-3), 60) {
        Ok(m) if -m.value > scan[k].1 => Best {
            margin: -m.value,
            secondary: m.x,
        },
        _ => Best {
            margin: scan[k].1,
            secondary: scan[k].0,
        },
    }
}

/// The smallest secondary variable at primary `p` that still meets every requirement (from the
/// feasible `feasible` down, by bisection to the primary's tolerance).
fn shortest_secondary(
    config: &Config,
    req: &Requirements,
    winds: &[f64],
    p: f64,
    feasible: f64,
) -> f64 {
    let active = req.active();
    match req.objective {
        Objective::Diameter => {
            // the margin is continuous in L: a Brent–Dekker root where it turns positive, then
            // bisection keeps the feasible side
            let balloon = BalloonInWinds::new(config, p, winds);
            let margin = |l: f64| balloon.margin(req, &active, l);
            if margin(0.0) >= 0.0 {
                return 0.0;
            }
            let f =
                |l: f64| -> std::result::Result<f64, std::convert::Infallible> { Ok(margin(l)) };
            let lo = match root::brent_to(f, 0.0, feasible, 1e-6, 0.0, 60) {
                Ok(r) if r.x < feasible && margin(r.x) < 0.0 => r.x,
                Ok(r) if r.x <= feasible => {
                    // feasible already: step down to the first infeasible point below it
                    let mut x = (r.x - 1e-6).max(0.0);
                    let mut step = 1e-6;
                    while x > 0.0 && margin(x) >= 0.0 {
                        step *= 4.0;
                        x = (x - step).max(0.0);
                    }
                    if margin(x) >= 0.0 {
                        return x;
                    }
                    return bisect_down(|l| margin(l) >= 0.0, x, r.x, 1e-6);
                }
                _ => 0.0,
            };
            bisect_down(|l| margin(l) >= 0.0, lo, feasible, 1e-6)
        }
        Objective::Length => {
            let ok = |d: f64| BalloonInWinds::new(config, d, winds).margin(req, &active, p) >= 0.0;
            bisect_down(ok, 0.0, feasible, DIAMETER_TOL_M)
        }
    }
}

/// The smallest x in [lo, hi] with ok(x), given ok(hi): lo itself if ok(lo), else bisection
/// (assumes one change from not ok to ok).
fn bisect_down(ok: impl Fn(f64) -> bool, lo: f64, hi: f64, tol: f64) -> f64 {
    if ok(lo) {
        return lo;
    }
    let (mut lo, mut hi) = (lo, hi);
    while hi - lo > tol.max(1e-15 * hi) {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

//! Many released lengths of one balloon at once, as the design sweep needs them: each length's
//! path parameter u (L(u) = l, H = D/2 + (H_max − D/2)(1 − (1 − u)²)) is predicted from the
//! lengths solved before it (cubic inverse interpolation) and finished by secant steps along
//! the predicted slope, Brent–Dekker ([`crate::numerics::root::zero`]) on the bracket where
//! they stall; the march at the root is kept, not redone. A smooth L(u) makes the prediction
//! good to a small part of the spacing, so a length costs about 2 marches instead of the ~11
//! of a cold Brent search on [u_prev, 1].
//!
//! A measured profile's L(u) is smooth only between its levels: where the balloon passes one,
//! the wind's slope at the balloon jumps and so does L's. A cubic through the lengths below a
//! level predicts the next one beyond it with the old slope (metres off, 3–4 marches where 1–2
//! do), so there each prediction keeps to the piece that holds the length, from the reach's
//! fold samples and the lengths solved in that piece, the piece's lower end extrapolated from
//! the one below ([`predict_on_pieces`]).

use std::cell::RefCell;

use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::interpolate::lagrange;
use crate::numerics::root;
use crate::tether::{March, TetherSolution};

use super::{march_below_top, path_altitude, Reach};

/// Tolerance of the root in u, as in [`super::at_length`].
const U_TOLERANCE: f64 = 1e-13;

/// The equilibria at released lengths `lengths_m` (ascending, each within the reach) of the
/// balloon `model` whose reach is `reach`, without nodes: one result per length, in order.
pub fn at_lengths(model: &Model, reach: &Reach, lengths_m: &[f64]) -> Vec<Result<TetherSolution>> {
    let lo = 0.5 * model.diameter_m();
    let top = &reach.top;
    // solved (l, u) pairs so far, for the prediction; L(0) = 0 and L(1) = L_max bound it
    let mut solved: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    // a measured profile's jet can fold the path: each length's root is then the first one,
    // the branch that paying out tether from the ground reaches (from the reach's samples)
    let samples = reach.samples.as_ref();
    // a measured profile's levels kink L(u) where the balloon passes them: predictions keep
    // to one piece, from the samples and solved lengths in it
    let kinks = kinks(model, lo, top.max_altitude_m);
    let mut known: Vec<(f64, f64)> = samples.map_or_else(Vec::new, |s| s.points().to_vec());
    lengths_m
        .iter()
        .map(|&l| {
            crate::error::non_negative("tether_length_m", l)?;
            if l > top.max_length_m {
                return Err(Error::LengthBeyondMax {
                    length_m: l,
                    max_length_m: top.max_length_m,
                });
            }
            if l >= reach.reach_m {
                return Ok(reach.top_solution.clone());
            }
            let mut u_lo = solved.last().map_or(0.0, |p| p.1);
            let mut u_hi = 1.0;
            let mut others = false;
            if let Some((a, b, o)) = samples.and_then(|s| s.bracket(l)) {
                (u_lo, u_hi, others) = (u_lo.max(a), b, o);
            }
            let at = |u: f64| -> Result<(f64, Option<TetherSolution>)> {
                let h = path_altitude(lo, top.max_altitude_m, u);
                Ok(match march_below_top(model, reach.method, h, false, 0.0)? {
                    March::Grounded(s) => (s.continuous_length_m - l, Some(s)),
                    March::Infeasible(_) => (top.max_length_m - l, None),
                })
            };
            let (u, s) = if l == 0.0 {
                (0.0, at(0.0)?.1)
            } else {
                let u_prev = solved.last().map_or(0.0, |p| p.1);
                let (guess, slope) = (!kinks.is_empty())
                    .then(|| predict_on_pieces(&kinks, &known, l, u_prev))
                    .flatten()
                    .unwrap_or_else(|| predict(&solved, l, top.max_length_m));
                solve(&at, l, guess.clamp(u_lo, u_hi), slope, (u_lo, u_hi))?
            };
            solved.push((l, u));
            if !kinks.is_empty() {
                let i = known.partition_point(|p| p.0 < u);
                if known.get(i).is_none_or(|p| p.0 != u) {
                    known.insert(i, (u, l));
                }
            }
            s.map(|s| TetherSolution {
                other_equilibria: others,
                ..s
            })
            .ok_or_else(|| Error::NoConvergence {
                what: format!("profile at tether_length_m = {l}"),
                detail: format!(
                    "no equilibrium at H = {:.3} m",
                    path_altitude(lo, top.max_altitude_m, u)
                ),
            })
        })
        .collect()
}

/// The path parameters u where the balloon's centre passes a level of a measured profile
/// between the ground (`lo`, D/2) and H_max (`top_m`), ascending: the wind's slope there
/// changes, and so does L(u)'s. None for the power law.
fn kinks(model: &Model, lo: f64, top_m: f64) -> Vec<f64> {
    model
        .balloon_wind
        .levels_m()
        .iter()
        .filter(|&&h| h > lo && h < top_m)
        .map(|&h| 1.0 - (1.0 - (h - lo) / (top_m - lo)).max(0.0).sqrt())
        .collect()
}

/// u at length `l` and du/dl there on the smooth piece of L(u) that holds it, from `known`
/// (u, L) points (ascending in u; the reach's samples and the lengths solved so far) and the
/// `kinks` between pieces: from the piece of `u_prev` (the last solved length's), each
/// piece's upper end L(u_k) is extrapolated (cubic in u through its four points nearest the
/// kink); past it the next piece starts from that end. Inside the piece, cubic inverse
/// interpolation through the four points nearest `l`. None where a piece has fewer than two
/// points or L does not rise through them (a fold): [`predict`] then, across kinks.
fn predict_on_pieces(
    kinks: &[f64],
    known: &[(f64, f64)],
    l: f64,
    u_prev: f64,
) -> Option<(f64, f64)> {
    let mut p = kinks.partition_point(|&k| k <= u_prev);
    let mut start: Option<(f64, f64)> = None;
    while p <= kinks.len() {
        let a = if p == 0 { 0.0 } else { kinks[p - 1] };
        let b = kinks.get(p).copied().unwrap_or(1.0);
        let mut pts: Vec<(f64, f64)> = start.into_iter().collect();
        pts.extend(
            known
                .iter()
                .filter(|q| q.0 >= a && q.0 <= b && start.is_none_or(|s| q.0 > s.0)),
        );
        if pts.len() < 2 || pts.windows(2).any(|w| w[1].1 <= w[0].1 || w[1].0 <= w[0].0) {
            return None;
        }
        if p < kinks.len() {
            let i = pts.len().saturating_sub(4);
            let end = lagrange(&pts[i..], b);
            if !end.0.is_finite() {
                return None;
            }
            if l > end.0 {
                start = Some((b, end.0));
                p += 1;
                continue;
            }
        }
        let flipped: Vec<(f64, f64)> = pts.iter().map(|&(u, v)| (v, u)).collect();
        let i = flipped
            .partition_point(|q| q.0 < l)
            .saturating_sub(2)
            .min(flipped.len().saturating_sub(4));
        let (u, slope) = lagrange(&flipped[i..(i + 4).min(flipped.len())], l);
        return (u.is_finite() && slope.is_finite() && slope > 0.0)
            .then_some((u.clamp(a, b), slope));
    }
    None
}

/// u at length `l` and du/dl there, by inverse interpolation (cubic) through the last four
/// solved (l, u) pairs (fewer and (L_max, 1) at first).
fn predict(solved: &[(f64, f64)], l: f64, max_length_m: f64) -> (f64, f64) {
    let n = solved.len();
    let mut pts: Vec<(f64, f64)> = solved[n.saturating_sub(4)..].to_vec();
    if pts.len() < 4 {
        pts.push((max_length_m, 1.0));
    }
    // Lagrange in l through the points (distinct lengths), and its derivative
    let through = |x: f64| {
        let mut u = 0.0;
        for (i, &(li, ui)) in pts.iter().enumerate() {
            let mut w = 1.0;
            for (j, &(lj, _)) in pts.iter().enumerate() {
                if i != j {
                    w *= (x - lj) / (li - lj);
                }
            }
            u += w * ui;
        }
        u
    };
    let dl = 1e-6 * max_length_m.max(1.0);
    let (u, slope) = (through(l), (through(l + dl) - through(l - dl)) / (2.0 * dl));
    if u.is_finite() && slope.is_finite() && slope > 0.0 {
        (u, slope)
    } else {
        (l / max_length_m, 1.0 / max_length_m)
    }
}

/// The root of `at` (residual L(u) − l and the march) from `guess`: secant steps, the first
/// along the predicted slope du/dl, until the residual is below 1e-10 of the length (the
/// sweep's rows then agree with a bracketed Brent search to ~5e-10, tested); a step that leaves the
/// bracket [u_lo, u_hi] or a residual that will not shrink (the march's own noise) hands over to
/// Brent–Dekker on the bracket of evaluated points, to the tolerance of
/// [`super::at_length`]. The march at the root is the one evaluated there.
fn solve(
    at: &impl Fn(f64) -> Result<(f64, Option<TetherSolution>)>,
    l: f64,
    guess: f64,
    slope: f64,
    (u_lo, u_hi): (f64, f64),
) -> Result<(f64, Option<TetherSolution>)> {
    let kept: RefCell<Vec<(f64, f64, Option<TetherSolution>)>> =
        RefCell::new(Vec::with_capacity(8));
    let failure: RefCell<Option<Error>> = RefCell::new(None);
    let eval = |u: f64| -> f64 {
        if let Some(&(_, r, _)) = kept.borrow().iter().find(|k| k.0.to_bits() == u.to_bits()) {
            return r;
        }
        match at(u) {
            Ok((r, s)) => {
                kept.borrow_mut().push((u, r, s));
                r
            }
            Err(e) => {
                failure.borrow_mut().get_or_insert(e);
                f64::NAN
            }
        }
    };
    let solution = |u: f64| {
        kept.borrow()
            .iter()
            .find(|k| k.0.to_bits() == u.to_bits())
            .and_then(|k| k.2.clone())
    };
    let fail = || failure.borrow_mut().take();
    let close_enough = 1e-10 * l.max(1.0);
    // the bracket: u_lo lies below the root (a shorter length's root), u_hi (1, or the end of
    // the first crossing's bracket on a folded path) at or above it
    let (mut below, mut above) = ((u_lo, f64::NAN), (u_hi, f64::NAN));
    let (mut u0, mut r0) = (guess, eval(guess));
    let mut u1 = guess - r0 * slope;
    for _ in 0..8 {
        if let Some(e) = fail() {
            return Err(e);
        }
        if r0.abs() <= close_enough {
            return Ok((u0, solution(u0)));
        }
        if r0 < 0.0 {
            below = (u0, r0);
        } else {
            above = (u0, r0);
        }
        if !(u1.is_finite() && u1 > below.0 && u1 < above.0) {
            break;
        }
        let r1 = eval(u1);
        if !r1.is_finite() || r1.abs() >= r0.abs() {
            if r1.is_finite() {
                if r1 < 0.0 {
                    below = (u1, r1)
                } else {
                    above = (u1, r1)
                }
            }
            break;
        }
        let u2 = u1 - r1 * (u1 - u0) / (r1 - r0);
        (u0, r0, u1) = (u1, r1, u2);
    }
    if let Some(e) = fail() {
        return Err(e);
    }
    if r0.abs() <= close_enough {
        return Ok((u0, solution(u0)));
    }
    // Brent–Dekker on the bracket, its ends evaluated if they were not
    let (a, b) = (below.0, above.0);
    let (ra, rb) = (
        if below.1.is_nan() { eval(a) } else { below.1 },
        if above.1.is_nan() { eval(b) } else { above.1 },
    );
    if let Some(e) = fail() {
        return Err(e);
    }
    let (u, _, _) =
        root::zero(eval, a, b, ra, rb, U_TOLERANCE, 200).ok_or_else(|| Error::NoConvergence {
            what: format!("altitude for tether_length_m = {l}"),
            detail: format!("no root of L(u) = l between u = {a} and {b}"),
        })?;
    if let Some(e) = fail() {
        return Err(e);
    }
    Ok((u, solution(u)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::tether::Method;

    #[test]
    fn lengths_solved_together_equal_each_solved_alone() {
        // the sweep's walk against the bracketed Brent search of `at_length`, cell by cell, on
        // the power law and on a measured table (levels 60–140 m apart, the predictions kept
        // to one piece between them)
        let mut table = Config::default();
        table.wind.profile = crate::config::WindProfileKind::Table;
        table.wind.heights_m = (0..40).map(|k| (100 * k + 40 * (k % 2)) as f64).collect();
        table.wind.speeds_m_per_s = (0..40)
            .map(|k| 2.0 + 0.3 * k as f64 + (k % 3) as f64)
            .collect();
        for (d, base) in [2.7, 5.0, 9.3]
            .into_iter()
            .flat_map(|d| [(d, Config::default()), (d, table.clone())])
        {
            let m = Model::new(&base.with_diameter_m(d)).unwrap();
            let reach = super::super::reach(&m, Method::Continuous, None).unwrap();
            let lengths: Vec<f64> = (0..=20)
                .map(|j| reach.top.max_length_m * j as f64 / 20.0)
                .collect();
            let together = at_lengths(&m, &reach, &lengths);
            let mut u_lo = 0.0;
            for (k, (&l, s)) in lengths.iter().zip(together).enumerate() {
                let s = s.unwrap();
                let (alone, u) = super::super::at_length(&m, &reach, l, u_lo, 0.0).unwrap();
                u_lo = u;
                let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs()).max(1e-300);
                for (name, a, b) in [
                    ("altitude", s.altitude_m, alone.altitude_m),
                    ("drift", s.drift_m, alone.drift_m),
                    ("tension", s.tension_top_n, alone.tension_top_n),
                    ("length", s.released_length_m, alone.released_length_m),
                ] {
                    let close = rel(a, b) <= 1e-9 || (a - b).abs() <= 1e-12;
                    assert!(close, "D {d} m, cell {k}: {name} {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn a_prediction_past_a_kink_keeps_to_the_piece_beyond_it() {
        // L(u) smooth on either side of a kink at u = 0.3 where its slope triples; samples at
        // k/32, lengths solved up to just below the kink, the next length just above it
        let kink = 0.3;
        let length = |u: f64| {
            if u < kink {
                u + u * u
            } else {
                kink + kink * kink + 3.0 * (u - kink) + (u - kink).powi(2)
            }
        };
        let mut known: Vec<(f64, f64)> = (0..=32)
            .map(|k| k as f64 / 32.0)
            .map(|u| (u, length(u)))
            .collect();
        let rows = [0.27, 0.28, 0.29, 0.298];
        let solved: Vec<(f64, f64)> = rows.iter().map(|&u| (length(u), u)).collect();
        for &u in &rows {
            let i = known.partition_point(|p| p.0 < u);
            known.insert(i, (u, length(u)));
        }
        let truth = 0.31;
        let l = length(truth);
        let (guess, slope) = predict_on_pieces(&[kink], &known, l, 0.298).unwrap();
        let (across, _) = predict(&solved, l, length(1.0));
        assert!(
            (guess - truth).abs() < 1e-4,
            "on the piece: {guess} vs {truth}"
        );
        assert!(
            (across - truth).abs() > 10.0 * (guess - truth).abs(),
            "across the kink: {across}"
        );
        // du/dl on the piece beyond: 1 / (3 + 2 (u − kink))
        assert!((slope - 1.0 / (3.0 + 2.0 * (truth - kink))).abs() < 1e-3 * slope);
        // below the kink the piece below answers, and a fold (L falling) gives no prediction
        let (below, _) = predict_on_pieces(&[kink], &known, length(0.295), 0.29).unwrap();
        assert!((below - 0.295).abs() < 1e-6, "{below}");
        let mut folded = known.clone();
        let i = folded.partition_point(|p| p.0 < 0.35);
        folded.insert(i, (0.35, 0.0));
        assert!(predict_on_pieces(&[kink], &folded, l, 0.298).is_none());
    }

    #[test]
    fn a_length_beyond_the_reach_is_an_error_for_that_length_only() {
        let m = Model::new(&Config::default()).unwrap();
        let reach = super::super::reach(&m, Method::Continuous, None).unwrap();
        let out = at_lengths(&m, &reach, &[100.0, reach.top.max_length_m + 1.0, -1.0]);
        assert!(out[0].is_ok());
        assert!(matches!(out[1], Err(Error::LengthBeyondMax { .. })));
        assert!(matches!(out[2], Err(Error::InvalidParameter { .. })));
    }
}

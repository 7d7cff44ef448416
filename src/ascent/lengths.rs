//! Many released lengths of one balloon at once, as the design sweep needs them: each length's
//! path parameter u (L(u) = l, H = D/2 + (H_max − D/2)(1 − (1 − u)²)) is predicted from the
//! lengths solved before it (quadratic inverse interpolation), bracketed tightly around the
//! prediction and finished by Brent–Dekker ([`crate::numerics::root::zero`]) to the same
//! tolerance as [`super::at_length`]; the march at the root is kept, not redone. A smooth
//! L(u) makes the prediction good to a small part of the spacing, so a length costs 3–5
//! marches instead of the ~11 of a cold Brent search on [u_prev, 1].

use std::cell::RefCell;

use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::root;
use crate::tether::{March, TetherSolution};

use super::{march, path_altitude, Reach};

/// Tolerance of the root in u, as in [`super::at_length`].
const U_TOLERANCE: f64 = 1e-13;

/// The equilibria at released lengths `lengths_m` (ascending, each within the reach) of the
/// balloon `model` whose reach is `reach`, without nodes: one result per length, in order.
pub fn at_lengths(model: &Model, reach: &Reach, lengths_m: &[f64]) -> Vec<Result<TetherSolution>> {
    let lo = 0.5 * model.diameter_m();
    let top = &reach.top;
    // solved (l, u) pairs so far, for the prediction; L(0) = 0 and L(1) = L_max bound it
    let mut solved: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    let mut last_error = 1e-3;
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
            let u_lo = solved.last().map_or(0.0, |p| p.1);
            let at = |u: f64| -> Result<(f64, Option<TetherSolution>)> {
                let h = path_altitude(lo, top.max_altitude_m, u);
                Ok(match march(model, reach.method, h, false, 0.0)? {
                    March::Grounded(s) => (s.continuous_length_m - l, Some(s)),
                    March::Infeasible(_) => (top.max_length_m - l, None),
                })
            };
            let (u, s) = if l == 0.0 {
                (0.0, at(0.0)?.1)
            } else {
                let guess = predict(&solved, l, top.max_length_m).clamp(u_lo, 1.0);
                let (u, s) = solve(&at, l, guess, u_lo, last_error)?;
                last_error = (u - guess).abs().max(1e-12);
                (u, s)
            };
            solved.push((l, u));
            s.ok_or_else(|| Error::NoConvergence {
                what: format!("profile at tether_length_m = {l}"),
                detail: format!(
                    "no equilibrium at H = {} m",
                    path_altitude(lo, top.max_altitude_m, u)
                ),
            })
        })
        .collect()
}

/// u at length `l` by inverse interpolation through the last three solved (l, u) pairs (the
/// last two and (L_max, 1) at first).
fn predict(solved: &[(f64, f64)], l: f64, max_length_m: f64) -> f64 {
    let n = solved.len();
    let pts: Vec<(f64, f64)> = if n >= 3 {
        solved[n - 3..].to_vec()
    } else {
        let mut p = solved.to_vec();
        p.push((max_length_m, 1.0));
        p
    };
    // Lagrange in l through the points (distinct, ascending lengths)
    let mut u = 0.0;
    for (i, &(li, ui)) in pts.iter().enumerate() {
        let mut w = 1.0;
        for (j, &(lj, _)) in pts.iter().enumerate() {
            if i != j {
                w *= (l - lj) / (li - lj);
            }
        }
        u += w * ui;
    }
    if u.is_finite() {
        u
    } else {
        l / max_length_m
    }
}

/// The root of `at` (residual L(u) − l and the march) from `guess`: a bracket widened from the
/// expected error `scale` until the residual changes sign (within [u_lo, 1]), then
/// Brent–Dekker with both ends known; the march at the root is the one evaluated there.
fn solve(
    at: &impl Fn(f64) -> Result<(f64, Option<TetherSolution>)>,
    l: f64,
    guess: f64,
    u_lo: f64,
    scale: f64,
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
    let failed = || failure.borrow().is_some();
    let r0 = eval(guess);
    if r0 == 0.0 && !failed() {
        let s = kept.borrow_mut().pop().and_then(|k| k.2);
        return Ok((guess, s));
    }
    // walk away from the guess on the side the residual points to
    let (mut a, mut ra) = (guess, r0);
    let mut step = 4.0 * scale.max(1e-10);
    let (b, rb) = loop {
        let b = if ra < 0.0 {
            (a + step).min(1.0)
        } else {
            (a - step).max(u_lo)
        };
        let rb = eval(b);
        if failed() || !rb.is_finite() || rb == 0.0 || (rb > 0.0) != (ra > 0.0) {
            break (b, rb);
        }
        if b <= u_lo || b >= 1.0 {
            break (b, rb); // the bracket's own end: zero() reports the best point
        }
        (a, ra) = (b, rb);
        step *= 4.0;
    };
    if let Some(e) = failure.borrow_mut().take() {
        return Err(e);
    }
    let (u, _) =
        root::zero(eval, a, b, ra, rb, U_TOLERANCE, 200).ok_or_else(|| Error::NoConvergence {
            what: format!("altitude for tether_length_m = {l}"),
            detail: format!("no root of L(u) = l between u = {a} and {b}"),
        })?;
    if let Some(e) = failure.borrow_mut().take() {
        return Err(e);
    }
    let s = kept
        .borrow()
        .iter()
        .find(|k| k.0.to_bits() == u.to_bits())
        .and_then(|k| k.2.clone());
    Ok((u, s))
}

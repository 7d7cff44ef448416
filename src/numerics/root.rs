//! Bracketing scalar root finding through argmin's `BrentRoot`.
//!
//! The function may fail (return `Err`); the first failure aborts the search and is returned
//! unchanged, so a physics error inside a root search surfaces with its own message.

use argmin::core::{Executor, State, TerminationReason, TerminationStatus};
use std::cell::RefCell;

use super::problem::Cost;
use super::SolveError;

/// A converged root.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    /// The abscissa.
    pub x: f64,
    /// |f(x)|.
    pub residual: f64,
    /// Brent iterations taken.
    pub iterations: u64,
}

/// Root of `f` in `[lo, hi]` to absolute tolerance `tol` in x (argmin `BrentRoot`; its
/// effective tolerance is 2ε|x| + tol/2).
///
/// # Errors
/// [`SolveError::NotBracketed`] without a sign change, [`SolveError::Function`] when `f` fails,
/// [`SolveError::NotConverged`] after `max_iters`.
pub fn brent<F, E>(f: F, lo: f64, hi: f64, tol: f64, max_iters: u64) -> Result<Root, SolveError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    let failure = RefCell::new(None);
    let problem = Cost::new(|x: &f64| f(*x), &failure);
    let solver = argmin::solver::brent::BrentRoot::new(lo, hi, tol);
    let run = Executor::new(problem, solver)
        .configure(|s| s.max_iters(max_iters))
        .run();
    let result = match run {
        Ok(r) => r,
        Err(e) => {
            if let Some(inner) = failure.into_inner() {
                return Err(SolveError::Function(inner));
            }
            // argmin evaluates the ends itself; only a failed search pays for them again, to
            // tell a missing bracket (with its values) from another failure.
            let f_lo = f(lo).map_err(SolveError::Function)?;
            let f_hi = f(hi).map_err(SolveError::Function)?;
            if !(f_lo.is_finite() && f_hi.is_finite())
                || (f_lo.signum() == f_hi.signum() && f_lo != 0.0 && f_hi != 0.0)
            {
                return Err(SolveError::NotBracketed { f_lo, f_hi });
            }
            return Err(SolveError::NotConverged(e.to_string()));
        }
    };
    let state = result.state();
    match state.get_termination_status() {
        TerminationStatus::Terminated(TerminationReason::SolverConverged) => {
            match state.get_best_param().or(state.get_param()) {
                Some(&x) => Ok(Root {
                    x,
                    residual: state.get_best_cost(),
                    iterations: state.get_iter(),
                }),
                None => Err(SolveError::NotConverged("no parameter".into())),
            }
        }
        other => Err(SolveError::NotConverged(format!(
            "{other:?} after {} iterations",
            state.get_iter()
        ))),
    }
}

/// Root of `f` on [a, b] by Brent–Dekker (Brent 1973, *Algorithms for Minimization without
/// Derivatives*, ch. 4, `zero`): inverse quadratic interpolation and secant steps, safeguarded
/// by bisection, to |c − b|/2 ≤ 2ε|b| + `tol`/2. The caller passes f(a) and f(b), so a bracket
/// known from elsewhere costs no evaluation, and nothing is allocated: for inner loops such as
/// event location. The iteration is step for step that of argmin's `BrentRoot` (which
/// [`brent`] runs), and so is the answer — the iterate with the smallest |f| (the first of
/// equals), b counted from the start — so the two agree to the last bit.
///
/// Returns the root and the evaluations spent, or None when f(a) and f(b) have the same sign
/// or `max_iters` iterations do not converge.
pub fn zero(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
    max_iters: usize,
) -> Option<(f64, usize)> {
    if fa * fb > 0.0 {
        return None;
    }
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (b, fb);
    let (mut d, mut e) = (f64::NAN, f64::NAN);
    let mut best = (b, fb.abs());
    for it in 0..max_iters {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, fa) = (b, fb);
            (b, fb) = (c, fc);
            (c, fc) = (a, fa);
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol1 || fb == 0.0 {
            if fb.abs() < best.1 {
                best = (b, fb.abs());
            }
            return Some((best.0, it));
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let (min1, min2) = (3.0 * m * q - (tol1 * q).abs(), (e * q).abs());
            if 2.0 * p < if min1 < min2 { min1 } else { min2 } {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = d;
            }
        } else {
            d = m;
            e = d;
        }
        (a, fa) = (b, fb);
        b = if d.abs() > tol1 {
            b + d
        } else {
            b + if m >= 0.0 { tol1.abs() } else { -tol1.abs() }
        };
        fb = f(b);
        if !fb.is_finite() {
            return None;
        }
        if fb.abs() < best.1 {
            best = (b, fb.abs());
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn ok(f: impl Fn(f64) -> f64) -> impl Fn(f64) -> Result<f64, ()> {
        move |x| Ok(f(x))
    }

    #[test]
    fn zero_finds_roots_from_known_ends_without_evaluating_them() {
        let calls = std::cell::Cell::new(0);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            x * x - 2.0
        };
        let (x, n) = zero(f, 0.0, 2.0, -2.0, 2.0, 1e-14, 100).unwrap();
        assert_relative_eq!(x, 2f64.sqrt(), max_relative = 1e-14);
        assert_eq!(n, calls.get());
        assert!(n < 12, "{n} evaluations");
        // either bracket order, a root at an end, no sign change, a kink (bisection keeps it safe)
        let (y, _) = zero(|x| x * x - 2.0, 2.0, 0.0, 2.0, -2.0, 1e-14, 100).unwrap();
        assert_relative_eq!(y, x, max_relative = 1e-14);
        assert_eq!(
            zero(|x| x, 0.0, 1.0, 0.0, 1.0, 1e-12, 10).map(|r| r.0),
            Some(0.0)
        );
        assert_eq!(zero(|x| x * x + 1.0, -1.0, 1.0, 2.0, 2.0, 1e-12, 10), None);
        let kink = |x: f64| (x - 0.3).abs().sqrt().copysign(x - 0.3);
        let (k, _) = zero(kink, 0.0, 1.0, kink(0.0), kink(1.0), 1e-12, 200).unwrap();
        assert!((k - 0.3).abs() < 1e-11, "{k}");
    }

    #[test]
    fn zero_is_argmins_brent_to_the_last_bit() {
        // the same iteration as `brent` (argmin's BrentRoot): identical roots, not just close
        type Case = (fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 4] = [
            (|x| x * x - 2.0, 0.0, 2.0, 1e-13),
            (|x| x.exp() - 3.0, -1.0, 4.0, 1e-9),
            (|x| (x - 0.25).powi(3), 0.0, 1.0, 1e-12),
            (|x| x.cos() - x, 0.0, 1.5, 1e-10),
        ];
        for (k, (f, lo, hi, tol)) in cases.into_iter().enumerate() {
            let ours = zero(f, lo, hi, f(lo), f(hi), tol, 200).unwrap().0;
            let theirs = brent(ok(f), lo, hi, tol, 200).unwrap().x;
            assert_eq!(
                ours.to_bits(),
                theirs.to_bits(),
                "case {k}: {ours} vs {theirs}"
            );
        }
    }

    #[test]
    fn finds_sqrt_two_and_is_symmetric_in_the_bracket() {
        let a = brent(ok(|x| x * x - 2.0), 0.0, 2.0, 1e-13, 100).unwrap();
        assert_relative_eq!(a.x, 2f64.sqrt(), max_relative = 1e-12);
        let b = brent(ok(|x| x * x - 2.0), 2.0, 0.0, 1e-13, 100).unwrap();
        assert_relative_eq!(b.x, a.x, max_relative = 1e-12);
    }

    #[test]
    fn missing_bracket_reports_both_ends() {
        match brent(ok(|x| x * x + 1.0), -1.0, 1.0, 1e-10, 100) {
            Err(SolveError::NotBracketed { f_lo, f_hi }) => assert_eq!((f_lo, f_hi), (2.0, 2.0)),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn function_failure_is_returned_unchanged() {
        let r = brent(
            |x: f64| if x > 0.5 { Err("boom") } else { Ok(x - 0.7) },
            0.0,
            0.4,
            1e-10,
            100,
        );
        assert!(matches!(r, Err(SolveError::NotBracketed { .. })));
        let r = brent(
            |x: f64| {
                if x > 0.6 && x < 0.9 {
                    Err("boom")
                } else {
                    Ok(x - 0.75)
                }
            },
            0.0,
            1.0,
            1e-10,
            100,
        );
        assert_eq!(r, Err(SolveError::Function("boom")));
    }
}

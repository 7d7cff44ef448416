//! Bracketing scalar root finding: Brent–Dekker, written here step for step as argmin's
//! `BrentRoot` (a test checks the two agree to the last bit and in iteration count), because
//! the root searches sit in the innermost loops — the tether's ground event, every cell of the
//! design sweep, every evaluation of a query — where argmin's per-call set-up (its executor,
//! state and counters) cost a tenth of a database build. argmin keeps the minimisers
//! ([`super::minimise`]).
//!
//! The function may fail (return `Err`); the first failure aborts the search and is returned
//! unchanged, so a physics error inside a root search surfaces with its own message.

use std::cell::RefCell;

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

/// Root of `f` in `[lo, hi]` to absolute tolerance `tol` in x, by Brent–Dekker ([`zero`]:
/// the iteration of argmin's `BrentRoot`, to the last bit, without its per-call set-up; its
/// effective tolerance is 2ε|x| + tol/2). The root is the evaluated point with the smallest
/// |f|.
///
/// # Errors
/// [`SolveError::NotBracketed`] without a sign change (or with a non-finite end),
/// [`SolveError::Function`] when `f` fails, [`SolveError::NotConverged`] for a non-finite value
/// inside or after `max_iters`.
pub fn brent<F, E>(f: F, lo: f64, hi: f64, tol: f64, max_iters: u64) -> Result<Root, SolveError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    brent_to(f, lo, hi, tol, 0.0, max_iters)
}

/// [`brent`] that also stops at the first iterate with |f| ≤ `ftol`, where the caller knows
/// how small a residual is small enough (a drift or a length to 1e-7 m, say): that saves the
/// last iterations, which only shrink the bracket to `tol`. `ftol` = 0 is [`brent`].
///
/// # Errors
/// As [`brent`].
pub fn brent_to<F, E>(
    f: F,
    lo: f64,
    hi: f64,
    tol: f64,
    ftol: f64,
    max_iters: u64,
) -> Result<Root, SolveError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    let (f_lo, f_hi) = (
        f(lo).map_err(SolveError::Function)?,
        f(hi).map_err(SolveError::Function)?,
    );
    if !(f_lo.is_finite() && f_hi.is_finite()) || f_lo * f_hi > 0.0 {
        return Err(SolveError::NotBracketed { f_lo, f_hi });
    }
    let failure: RefCell<Option<E>> = RefCell::new(None);
    let non_finite: std::cell::Cell<Option<(f64, f64)>> = std::cell::Cell::new(None);
    let g = |x: f64| match f(x) {
        Ok(v) if v.is_finite() => v,
        Ok(v) => {
            non_finite.set(Some((x, v)));
            f64::NAN
        }
        Err(e) => {
            failure.borrow_mut().get_or_insert(e);
            f64::NAN
        }
    };
    let iters = usize::try_from(max_iters).unwrap_or(usize::MAX);
    match zero_to(g, lo, hi, f_lo, f_hi, tol, ftol, iters) {
        // the converging iteration evaluates nothing: argmin counts it
        Some((x, residual, evaluations)) => Ok(Root {
            x,
            residual,
            iterations: evaluations as u64 + 1,
        }),
        None => Err(if let Some(e) = failure.into_inner() {
            SolveError::Function(e)
        } else if let Some((x, v)) = non_finite.get() {
            SolveError::NotConverged(format!("f({x}) = {v}"))
        } else {
            SolveError::NotConverged(format!("MaxItersReached after {max_iters} iterations"))
        }),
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
/// Returns the root, |f| there and the evaluations spent, or None when f(a) and f(b) have the
/// same sign, f is not finite at an iterate, or `max_iters` iterations do not converge.
pub fn zero(
    f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
    max_iters: usize,
) -> Option<(f64, f64, usize)> {
    zero_to(f, a, b, fa, fb, tol, 0.0, max_iters)
}

/// [`zero`] that also stops at an iterate with |f| ≤ `ftol` (see [`brent_to`]).
#[allow(clippy::too_many_arguments)]
pub fn zero_to(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    tol: f64,
    ftol: f64,
    max_iters: usize,
) -> Option<(f64, f64, usize)> {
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
        if m.abs() <= tol1 || fb.abs() <= ftol {
            if fb.abs() < best.1 {
                best = (b, fb.abs());
            }
            return Some((best.0, best.1, it));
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
        let (x, _, n) = zero(f, 0.0, 2.0, -2.0, 2.0, 1e-14, 100).unwrap();
        assert_relative_eq!(x, 2f64.sqrt(), max_relative = 1e-14);
        assert_eq!(n, calls.get());
        assert!(n < 12, "{n} evaluations");
        // either bracket order, a root at an end, no sign change, a kink (bisection keeps it safe)
        let (y, _, _) = zero(|x| x * x - 2.0, 2.0, 0.0, 2.0, -2.0, 1e-14, 100).unwrap();
        assert_relative_eq!(y, x, max_relative = 1e-14);
        assert_eq!(
            zero(|x| x, 0.0, 1.0, 0.0, 1.0, 1e-12, 10).map(|r| r.0),
            Some(0.0)
        );
        assert_eq!(zero(|x| x * x + 1.0, -1.0, 1.0, 2.0, 2.0, 1e-12, 10), None);
        let kink = |x: f64| (x - 0.3).abs().sqrt().copysign(x - 0.3);
        let (k, _, _) = zero(kink, 0.0, 1.0, kink(0.0), kink(1.0), 1e-12, 200).unwrap();
        assert!((k - 0.3).abs() < 1e-11, "{k}");
    }

    #[test]
    fn zero_is_argmins_brent_to_the_last_bit() {
        // the same iteration as argmin's BrentRoot: identical roots and iteration counts
        use argmin::core::{CostFunction, Executor, State};
        struct P(fn(f64) -> f64);
        impl CostFunction for P {
            type Param = f64;
            type Output = f64;
            fn cost(&self, x: &f64) -> Result<f64, argmin::core::Error> {
                Ok((self.0)(*x))
            }
        }
        type Case = (fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 4] = [
            (|x| x * x - 2.0, 0.0, 2.0, 1e-13),
            (|x| x.exp() - 3.0, -1.0, 4.0, 1e-9),
            (|x| (x - 0.25).powi(3), 0.0, 1.0, 1e-12),
            (|x| x.cos() - x, 0.0, 1.5, 1e-10),
        ];
        for (k, (f, lo, hi, tol)) in cases.into_iter().enumerate() {
            let ours = brent(ok(f), lo, hi, tol, 200).unwrap();
            let run = Executor::new(P(f), argmin::solver::brent::BrentRoot::new(lo, hi, tol))
                .configure(|s| s.max_iters(200))
                .run()
                .unwrap();
            let theirs = *run.state().get_best_param().unwrap();
            assert_eq!(
                ours.x.to_bits(),
                theirs.to_bits(),
                "case {k}: {} vs {theirs}",
                ours.x
            );
            assert_eq!(ours.iterations, run.state().get_iter(), "case {k}");
            assert_eq!(ours.residual, run.state().get_best_cost(), "case {k}");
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

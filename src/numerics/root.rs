//! Bracketing scalar root finding through argmin's `BrentRoot`.
//!
//! The function may fail (return `Err`); the first failure aborts the search and is returned
//! unchanged, so a physics error inside a root search surfaces with its own message.

use argmin::core::{CostFunction, Executor, State, TerminationReason, TerminationStatus};
use std::cell::RefCell;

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

/// Why a root search failed.
#[derive(Debug, Clone, PartialEq)]
pub enum RootError<E> {
    /// f(lo) and f(hi) have the same sign.
    NotBracketed {
        /// f at the lower end.
        f_lo: f64,
        /// f at the upper end.
        f_hi: f64,
    },
    /// The iteration limit was reached or the solver stopped for another reason.
    NotConverged(String),
    /// The function itself failed.
    Function(E),
}

struct Problem<'a, F, E> {
    f: F,
    failure: &'a RefCell<Option<E>>,
}

impl<F, E> CostFunction for Problem<'_, F, E>
where
    F: Fn(f64) -> Result<f64, E>,
{
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, argmin::core::Error> {
        match (self.f)(*x) {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(v) => Err(argmin::core::Error::msg(format!("f({x}) = {v}"))),
            Err(e) => {
                *self.failure.borrow_mut() = Some(e);
                Err(argmin::core::Error::msg("function failed"))
            }
        }
    }
}

/// Root of `f` in `[lo, hi]` to absolute tolerance `tol` in x (argmin `BrentRoot`; its
/// effective tolerance is 2ε|x| + tol/2).
///
/// # Errors
/// [`RootError::NotBracketed`] without a sign change, [`RootError::Function`] when `f` fails,
/// [`RootError::NotConverged`] after `max_iters`.
pub fn brent<F, E>(f: F, lo: f64, hi: f64, tol: f64, max_iters: u64) -> Result<Root, RootError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    let failure = RefCell::new(None);
    let problem = Problem {
        f: &f,
        failure: &failure,
    };
    let solver = argmin::solver::brent::BrentRoot::new(lo, hi, tol);
    let run = Executor::new(problem, solver)
        .configure(|s| s.max_iters(max_iters))
        .run();
    let result = match run {
        Ok(r) => r,
        Err(e) => {
            if let Some(inner) = failure.into_inner() {
                return Err(RootError::Function(inner));
            }
            // argmin evaluates the ends itself; only a failed search pays for them again, to
            // tell a missing bracket (with its values) from another failure.
            let f_lo = f(lo).map_err(RootError::Function)?;
            let f_hi = f(hi).map_err(RootError::Function)?;
            if !(f_lo.is_finite() && f_hi.is_finite())
                || (f_lo.signum() == f_hi.signum() && f_lo != 0.0 && f_hi != 0.0)
            {
                return Err(RootError::NotBracketed { f_lo, f_hi });
            }
            return Err(RootError::NotConverged(e.to_string()));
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
                None => Err(RootError::NotConverged("no parameter".into())),
            }
        }
        other => Err(RootError::NotConverged(format!(
            "{other:?} after {} iterations",
            state.get_iter()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn ok(f: impl Fn(f64) -> f64) -> impl Fn(f64) -> Result<f64, ()> {
        move |x| Ok(f(x))
    }

    #[test]
    fn a_window_around_a_good_guess_finds_the_minimum_and_a_bad_one_is_widened() {
        let calls = std::cell::Cell::new(0u64);
        let f = |x: f64| -> Result<f64, ()> {
            calls.set(calls.get() + 1);
            Ok((x - 0.3).powi(2) + 1.0)
        };
        let cold = brent_minimum(f, 0.0, 1.0, 1e-8, 100).unwrap();
        let cold_calls = calls.replace(0);
        let warm = brent_minimum_near(f, 0.0, 1.0, Some(0.31), 0.05, 1e-8, 100).unwrap();
        assert!(calls.replace(0) <= cold_calls, "a window costs no more");
        // the guess is off by more than the window: the minimum would sit on its edge
        let far = brent_minimum_near(f, 0.0, 1.0, Some(0.8), 0.05, 1e-8, 100).unwrap();
        for m in [cold, warm, far] {
            assert_relative_eq!(m.x, 0.3, epsilon = 1e-6);
        }
        // a minimum on the interval's own end is kept from the window
        let end = brent_minimum_near(f, 0.32, 1.0, Some(0.33), 0.05, 1e-8, 100).unwrap();
        assert_relative_eq!(end.x, 0.32, epsilon = 1e-6);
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
            Err(RootError::NotBracketed { f_lo, f_hi }) => assert_eq!((f_lo, f_hi), (2.0, 2.0)),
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
        assert!(matches!(r, Err(RootError::NotBracketed { .. })));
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
        assert_eq!(r, Err(RootError::Function("boom")));
    }
}

/// The error of a failed argmin run: the function's own error if it failed, else argmin's.
fn solver_failure<E>(failure: RefCell<Option<E>>, e: argmin::core::Error) -> RootError<E> {
    match failure.into_inner() {
        Some(inner) => RootError::Function(inner),
        None => RootError::NotConverged(e.to_string()),
    }
}

/// A located minimum over the unit square.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SquareMinimum {
    /// The minimiser, inside [0, 1]².
    pub point: [f64; 2],
    /// f there.
    pub value: f64,
    /// Iterations taken.
    pub iterations: u64,
}

/// A located minimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Minimum {
    /// The abscissa.
    pub x: f64,
    /// f(x).
    pub value: f64,
    /// Iterations taken.
    pub iterations: u64,
}

/// Minimum of `f` on `[lo, hi]` to absolute tolerance `tol` in x by argmin's `BrentOpt`
/// (golden section with parabolic steps); the function must be finite on the interval (return a
/// large value for infeasible points).
///
/// # Errors
/// [`RootError::Function`] when `f` fails, [`RootError::NotConverged`] otherwise.
pub fn brent_minimum<F, E>(
    f: F,
    lo: f64,
    hi: f64,
    tol: f64,
    max_iters: u64,
) -> Result<Minimum, RootError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    let failure = RefCell::new(None);
    let problem = Problem {
        f,
        failure: &failure,
    };
    // argmin's tolerance is eps·|x| + t; the caller's `tol` is absolute in x
    let solver = argmin::solver::brent::BrentOpt::new(lo, hi).set_tolerance(1e-12, tol);
    let run = Executor::new(problem, solver)
        .configure(|s| s.max_iters(max_iters))
        .run();
    match run {
        Ok(r) => {
            let s = r.state();
            match s.get_best_param() {
                Some(&x) => Ok(Minimum {
                    x,
                    value: s.get_best_cost(),
                    iterations: s.get_iter(),
                }),
                None => Err(RootError::NotConverged("no parameter".into())),
            }
        }
        Err(e) => Err(solver_failure(failure, e)),
    }
}

/// [`brent_minimum`] on [`lo`, `hi`], first on the window ±`half_width` around `guess` (e.g.
/// the vertex of a parabola through gridded values): kept if its minimum is inside the window
/// (or on an end it shares with [`lo`, `hi`]), else the search is redone on all of [`lo`, `hi`].
///
/// # Errors
/// As [`brent_minimum`].
pub fn brent_minimum_near<F, E>(
    f: F,
    lo: f64,
    hi: f64,
    guess: Option<f64>,
    half_width: f64,
    tol: f64,
    max_iters: u64,
) -> Result<Minimum, RootError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    let mut spent = 0;
    if let Some(g) = guess.filter(|g| (lo..=hi).contains(g)) {
        let (a, b) = ((g - half_width).max(lo), (g + half_width).min(hi));
        if b - a > 4.0 * tol {
            let m = brent_minimum(&f, a, b, tol, max_iters)?;
            let inside = |end: f64, outer: f64| end == outer || (m.x - end).abs() > 2.0 * tol;
            if inside(a, lo) && inside(b, hi) {
                return Ok(m);
            }
            spent = m.iterations;
        }
    }
    let mut m = brent_minimum(&f, lo, hi, tol, max_iters)?;
    m.iterations += spent;
    Ok(m)
}

/// Minimum of `f` over the unit square [0, 1]² by argmin's Nelder–Mead, started from `start`
/// (the caller maps its box onto the square; `f` sees points clamped into it).
///
/// # Errors
/// [`RootError::Function`] when `f` fails, [`RootError::NotConverged`] otherwise.
pub fn nelder_mead_unit_square<F, E>(
    f: F,
    start: [f64; 2],
    step: f64,
    max_iters: u64,
) -> Result<SquareMinimum, RootError<E>>
where
    F: Fn([f64; 2]) -> Result<f64, E>,
{
    struct Square<'a, F, E> {
        f: F,
        failure: &'a RefCell<Option<E>>,
    }
    impl<F, E> CostFunction for Square<'_, F, E>
    where
        F: Fn([f64; 2]) -> Result<f64, E>,
    {
        type Param = Vec<f64>;
        type Output = f64;
        fn cost(&self, p: &Vec<f64>) -> Result<f64, argmin::core::Error> {
            let q = [p[0].clamp(0.0, 1.0), p[1].clamp(0.0, 1.0)];
            // outside the square: the clamped value plus a slope back towards it
            let outside = (p[0] - q[0]).abs() + (p[1] - q[1]).abs();
            match (self.f)(q) {
                Ok(v) if v.is_finite() => Ok(v * (1.0 + outside)),
                Ok(v) => Err(argmin::core::Error::msg(format!("f = {v}"))),
                Err(e) => {
                    *self.failure.borrow_mut() = Some(e);
                    Err(argmin::core::Error::msg("function failed"))
                }
            }
        }
    }
    let failure = RefCell::new(None);
    let simplex = vec![
        vec![start[0], start[1]],
        vec![(start[0] + step).min(1.0), start[1]],
        vec![start[0], (start[1] + step).min(1.0)],
    ];
    let solver = argmin::solver::neldermead::NelderMead::new(simplex)
        .with_sd_tolerance(1e-12)
        .map_err(|e| RootError::NotConverged(e.to_string()))?;
    let run = Executor::new(
        Square {
            f,
            failure: &failure,
        },
        solver,
    )
    .configure(|s| s.max_iters(max_iters))
    .run();
    match run {
        Ok(r) => {
            let s = r.state();
            match s.get_best_param() {
                Some(p) => Ok(SquareMinimum {
                    point: [p[0].clamp(0.0, 1.0), p[1].clamp(0.0, 1.0)],
                    value: s.get_best_cost(),
                    iterations: s.get_iter(),
                }),
                None => Err(RootError::NotConverged("no parameter".into())),
            }
        }
        Err(e) => Err(solver_failure(failure, e)),
    }
}

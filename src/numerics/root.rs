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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn ok(f: impl Fn(f64) -> f64) -> impl Fn(f64) -> Result<f64, ()> {
        move |x| Ok(f(x))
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

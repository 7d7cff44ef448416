//! Minimisation through argmin: Brent's method on an interval (golden section with parabolic
//! steps), started on a window around a guess when one is known, and Nelder–Mead over the unit
//! square. As for roots, the function may fail and its error comes back unchanged.

use argmin::core::{Executor, State};
use std::cell::RefCell;

use super::problem::{solver_failure, Cost};
use super::SolveError;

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
/// [`SolveError::Function`] when `f` fails, [`SolveError::NotConverged`] otherwise.
pub fn brent<F, E>(
    f: F,
    lo: f64,
    hi: f64,
    tol: f64,
    max_iters: u64,
) -> Result<Minimum, SolveError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    let failure = RefCell::new(None);
    let problem = Cost::new(|x: &f64| f(*x), &failure);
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
                None => Err(SolveError::NotConverged("no parameter".into())),
            }
        }
        Err(e) => Err(solver_failure(failure, e)),
    }
}

/// [`brent`] on [`lo`, `hi`], first on the window ±`half_width` around `guess` (e.g.
/// the vertex of a parabola through gridded values): kept if its minimum is inside the window
/// (or on an end it shares with [`lo`, `hi`]), else the search is redone on all of [`lo`, `hi`].
///
/// # Errors
/// As [`brent`].
pub fn brent_near<F, E>(
    f: F,
    lo: f64,
    hi: f64,
    guess: Option<f64>,
    half_width: f64,
    tol: f64,
    max_iters: u64,
) -> Result<Minimum, SolveError<E>>
where
    F: Fn(f64) -> Result<f64, E>,
{
    let mut spent = 0;
    if let Some(g) = guess.filter(|g| (lo..=hi).contains(g)) {
        let (a, b) = ((g - half_width).max(lo), (g + half_width).min(hi));
        if b - a > 4.0 * tol {
            let m = brent(&f, a, b, tol, max_iters)?;
            let inside = |end: f64, outer: f64| end == outer || (m.x - end).abs() > 2.0 * tol;
            if inside(a, lo) && inside(b, hi) {
                return Ok(m);
            }
            spent = m.iterations;
        }
    }
    let mut m = brent(&f, lo, hi, tol, max_iters)?;
    m.iterations += spent;
    Ok(m)
}

/// Minimum of `f` over the unit square [0, 1]² by argmin's Nelder–Mead, started from `start`
/// (the caller maps its box onto the square; `f` sees points clamped into it).
///
/// # Errors
/// [`SolveError::Function`] when `f` fails, [`SolveError::NotConverged`] otherwise.
pub fn nelder_mead_unit_square<F, E>(
    f: F,
    start: [f64; 2],
    step: f64,
    max_iters: u64,
) -> Result<SquareMinimum, SolveError<E>>
where
    F: Fn([f64; 2]) -> Result<f64, E>,
{
    let failure = RefCell::new(None);
    let simplex = vec![
        vec![start[0], start[1]],
        vec![(start[0] + step).min(1.0), start[1]],
        vec![start[0], (start[1] + step).min(1.0)],
    ];
    let solver = argmin::solver::neldermead::NelderMead::new(simplex)
        .with_sd_tolerance(1e-12)
        .map_err(|e| SolveError::NotConverged(e.to_string()))?;
    // outside the square: the clamped value plus a slope back towards it
    let cost = |p: &Vec<f64>| -> Result<f64, E> {
        let q = [p[0].clamp(0.0, 1.0), p[1].clamp(0.0, 1.0)];
        let outside = (p[0] - q[0]).abs() + (p[1] - q[1]).abs();
        Ok(f(q)? * (1.0 + outside))
    };
    let run = Executor::new(Cost::new(cost, &failure), solver)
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
                None => Err(SolveError::NotConverged("no parameter".into())),
            }
        }
        Err(e) => Err(solver_failure(failure, e)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_window_around_a_good_guess_finds_the_minimum_and_a_bad_one_is_widened() {
        let calls = std::cell::Cell::new(0u64);
        let f = |x: f64| -> Result<f64, ()> {
            calls.set(calls.get() + 1);
            Ok((x - 0.3).powi(2) + 1.0)
        };
        let cold = brent(f, 0.0, 1.0, 1e-8, 100).unwrap();
        let cold_calls = calls.replace(0);
        let warm = brent_near(f, 0.0, 1.0, Some(0.31), 0.05, 1e-8, 100).unwrap();
        assert!(calls.replace(0) <= cold_calls, "a window costs no more");
        // the guess is off by more than the window: the minimum would sit on its edge
        let far = brent_near(f, 0.0, 1.0, Some(0.8), 0.05, 1e-8, 100).unwrap();
        for m in [cold, warm, far] {
            assert_relative_eq!(m.x, 0.3, epsilon = 1e-6);
        }
        // a minimum on the interval's own end is kept from the window
        let end = brent_near(f, 0.32, 1.0, Some(0.33), 0.05, 1e-8, 100).unwrap();
        assert_relative_eq!(end.x, 0.32, epsilon = 1e-6);
    }

    #[test]
    fn nelder_mead_finds_a_minimum_inside_the_square() {
        let f =
            |p: [f64; 2]| -> Result<f64, ()> { Ok((p[0] - 0.3).powi(2) + (p[1] - 0.6).powi(2)) };
        let m = nelder_mead_unit_square(f, [0.5, 0.5], 0.25, 200).unwrap();
        assert_relative_eq!(m.point[0], 0.3, epsilon = 1e-4);
        assert_relative_eq!(m.point[1], 0.6, epsilon = 1e-4);
    }
}

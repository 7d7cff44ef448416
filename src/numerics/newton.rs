//! Damped Newton–Raphson for a nonlinear system R(u) = 0 with a backtracking line search
//! (Armijo on ‖R‖), to ‖R‖ ≤ tolerance · ‖P‖ with ‖P‖ the load scale the system reports. The
//! outcome is data: converged (with the iterations and the residual history) or failed (with
//! why and the history). Nothing here knows about cables.

use super::linear;

/// A system Newton can solve.
pub trait System {
    /// The state: unknowns and whatever the system keeps with them.
    type State: Clone;

    /// The residual R of `state`, the load scale ‖P‖, and, if `jacobian`, ∂R/∂u (row-major);
    /// None where the system cannot be evaluated.
    fn residual(
        &self,
        state: &Self::State,
        jacobian: bool,
    ) -> Option<(Vec<f64>, f64, Option<Vec<f64>>)>;

    /// `state` with its unknowns moved by `alpha · du`; None where it has no solution.
    fn moved(&self, state: &Self::State, du: &[f64], alpha: f64) -> Option<Self::State>;
}

/// Newton's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Iterations allowed.
    pub max_iterations: usize,
    /// Convergence: ‖R‖ ≤ tolerance · ‖P‖.
    pub tolerance: f64,
    /// ‖R‖/‖P‖ at which a line search that finds no decrease counts as converged (rounding
    /// noise of the residual).
    pub round_off_floor: f64,
}

/// Why Newton stopped without converging.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NewtonFailure {
    /// The residual or the Jacobian could not be evaluated.
    Unevaluable,
    /// The residual is not finite.
    NonFinite,
    /// The Jacobian is singular.
    Singular,
    /// No step length decreased the residual.
    NoDecrease,
    /// The iteration limit was reached.
    MaxIterations,
}

/// How Newton ended.
#[derive(Debug, Clone, PartialEq)]
pub enum NewtonOutcome<S> {
    /// ‖R‖ met the tolerance (or the round-off floor).
    Converged {
        /// The solution.
        state: S,
        /// Iterations taken.
        iterations: usize,
        /// ‖R‖ at each iteration.
        history: Vec<f64>,
    },
    /// It did not.
    Failed {
        /// Why.
        reason: NewtonFailure,
        /// ‖R‖ at each iteration.
        history: Vec<f64>,
    },
}

/// Solve `system` from `start`.
pub fn solve<S: System>(
    system: &S,
    start: S::State,
    opt: &NewtonOptions,
) -> NewtonOutcome<S::State> {
    let mut history = Vec::new();
    let fail = |reason, history| NewtonOutcome::Failed { reason, history };
    let mut state = start;
    for it in 0..=opt.max_iterations {
        let Some((r, load, jac)) = system.residual(&state, true) else {
            return fail(NewtonFailure::Unevaluable, history);
        };
        let rn = linear::norm(&r);
        history.push(rn);
        if !rn.is_finite() {
            return fail(NewtonFailure::NonFinite, history);
        }
        if rn <= opt.tolerance * load.max(1e-300) {
            return NewtonOutcome::Converged {
                state,
                iterations: it,
                history,
            };
        }
        if it == opt.max_iterations {
            break;
        }
        let Some(mut jac) = jac else {
            return fail(NewtonFailure::Unevaluable, history);
        };
        let mut du: Vec<f64> = r.iter().map(|v| -v).collect();
        if linear::solve_in_place(&mut jac, &mut du).is_err() {
            return fail(NewtonFailure::Singular, history);
        }
        let mut alpha = 1.0;
        let accepted = loop {
            let trial = system.moved(&state, &du, alpha).and_then(|s2| {
                let rn2 = system
                    .residual(&s2, false)
                    .map(|(r2, _, _)| linear::norm(&r2))?;
                (rn2.is_finite() && rn2 < (1.0 - 1e-4 * alpha) * rn).then_some(s2)
            });
            match trial {
                Some(s2) => break Some(s2),
                None if alpha > 1.0 / 1024.0 => alpha *= 0.5,
                None => break None,
            }
        };
        match accepted {
            Some(s2) => state = s2,
            // No decrease possible: converged if already at the round-off floor, failed
            // otherwise.
            None if rn <= opt.round_off_floor * load => {
                return NewtonOutcome::Converged {
                    state,
                    iterations: it,
                    history,
                }
            }
            None => return fail(NewtonFailure::NoDecrease, history),
        }
    }
    fail(NewtonFailure::MaxIterations, history)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// R(u) = (u₀² − 2, u₁ − u₀), root (√2, √2).
    struct Quadratic;

    impl System for Quadratic {
        type State = Vec<f64>;
        fn residual(
            &self,
            u: &Vec<f64>,
            jacobian: bool,
        ) -> Option<(Vec<f64>, f64, Option<Vec<f64>>)> {
            let r = vec![u[0] * u[0] - 2.0, u[1] - u[0]];
            let jac = jacobian.then(|| vec![2.0 * u[0], 0.0, -1.0, 1.0]);
            Some((r, 2.0, jac))
        }
        fn moved(&self, u: &Vec<f64>, du: &[f64], alpha: f64) -> Option<Vec<f64>> {
            Some(u.iter().zip(du).map(|(a, d)| a + alpha * d).collect())
        }
    }

    const OPT: NewtonOptions = NewtonOptions {
        max_iterations: 50,
        tolerance: 1e-12,
        round_off_floor: 1e-15,
    };

    #[test]
    fn converges_quadratically_on_a_smooth_system() {
        match solve(&Quadratic, vec![1.0, 0.0], &OPT) {
            NewtonOutcome::Converged {
                state,
                iterations,
                history,
            } => {
                assert!(
                    (state[0] - 2f64.sqrt()).abs() < 1e-12 && (state[1] - state[0]).abs() < 1e-12
                );
                assert!(iterations <= 8, "{iterations}");
                // quadratic: each late residual is far below the previous one
                let n = history.len();
                assert!(history[n - 2] < 1e-3 * history[n - 3], "{history:?}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_singular_jacobian_is_a_typed_failure() {
        // at u₀ = 0 the Jacobian's first row vanishes
        match solve(&Quadratic, vec![0.0, 0.0], &OPT) {
            NewtonOutcome::Failed { reason, history } => {
                assert_eq!(reason, NewtonFailure::Singular);
                assert_eq!(history.len(), 1);
            }
            other => panic!("{other:?}"),
        }
    }
}

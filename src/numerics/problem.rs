//! What the solvers share: the error of a failed search ([`SolveError`]) and the one adapter
//! that hands a fallible function to argmin, keeping the function's own error so that a physics
//! failure inside a search comes back unchanged.

use argmin::core::CostFunction;
use std::cell::RefCell;
use std::marker::PhantomData;

/// Why a root search or a minimisation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveError<E> {
    /// f(lo) and f(hi) have the same sign (root searches only).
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

impl<E: std::fmt::Display> std::fmt::Display for SolveError<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveError::NotBracketed { f_lo, f_hi } => write!(
                f,
                "no sign change to bracket a root (f = {f_lo:.4e} and {f_hi:.4e} at the ends)"
            ),
            SolveError::NotConverged(why) => write!(f, "{why}"),
            SolveError::Function(e) => write!(f, "{e}"),
        }
    }
}

impl SolveError<crate::error::Error> {
    /// The library error: the function's own, or [`crate::error::Error::NoConvergence`] naming `what`
    /// failed to converge.
    pub fn into_error(self, what: &str) -> crate::error::Error {
        match self {
            SolveError::Function(inner) => inner,
            other => crate::error::Error::NoConvergence {
                what: what.into(),
                detail: other.to_string(),
            },
        }
    }
}

/// A fallible function of `P` as an argmin cost: a non-finite value or a failure stops the
/// solver, the failure kept in `failure` for the caller.
pub(super) struct Cost<'a, P, F, E> {
    f: F,
    failure: &'a RefCell<Option<E>>,
    param: PhantomData<fn(&P)>,
}

impl<'a, P, F, E> Cost<'a, P, F, E> {
    pub(super) fn new(f: F, failure: &'a RefCell<Option<E>>) -> Self {
        Self {
            f,
            failure,
            param: PhantomData,
        }
    }
}

impl<P: std::fmt::Debug, F, E> CostFunction for Cost<'_, P, F, E>
where
    F: Fn(&P) -> Result<f64, E>,
{
    type Param = P;
    type Output = f64;
    fn cost(&self, p: &P) -> Result<f64, argmin::core::Error> {
        match (self.f)(p) {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(v) => Err(argmin::core::Error::msg(format!("f({p:?}) = {v}"))),
            Err(e) => {
                *self.failure.borrow_mut() = Some(e);
                Err(argmin::core::Error::msg("function failed"))
            }
        }
    }
}

/// The error of a failed argmin run: the function's own error if it failed, else argmin's.
pub(super) fn solver_failure<E>(
    failure: RefCell<Option<E>>,
    e: argmin::core::Error,
) -> SolveError<E> {
    match failure.into_inner() {
        Some(inner) => SolveError::Function(inner),
        None => SolveError::NotConverged(e.to_string()),
    }
}

//! Physics-free numerics: bracketing roots ([`root`], argmin's Brent) and minimisation
//! ([`minimise`], argmin's Brent and Nelder–Mead) with one adapter and one error type
//! ([`SolveError`]), an adaptive Dormand–Prince 5(4) integrator with dense output and terminal
//! events ([`ode`]), Gauss–Legendre quadrature ([`quadrature`]), a damped Newton iteration
//! ([`newton`]), dense linear solves ([`linear`]), Lagrange interpolation ([`interpolate`]) and a
//! small cache of recent evaluations ([`recent`]). Nothing here knows about balloons.

pub mod interpolate;
pub mod linear;
pub mod minimise;
pub mod newton;
pub mod ode;
mod problem;
pub mod quadrature;
pub mod recent;
pub mod root;

pub use problem::SolveError;

//! Physics-free numerics: bracketing roots (argmin's Brent) and an adaptive Dormand–Prince
//! 5(4) integrator with dense output and terminal events, a small cache of recent evaluations. Nothing here knows about balloons.

pub mod linear;
pub mod ode;
pub mod recent;
pub mod root;

//! Physics-free numerics: bracketing roots (argmin's Brent) and an adaptive Dormand–Prince
//! 5(4) integrator with dense output and terminal events. Nothing here knows about balloons.

pub mod linear;
pub mod ode;
pub mod root;

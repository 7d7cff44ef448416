//! # aerostat
//!
//! Quasi-static model of a tethered spherical helium balloon in a power-law wind, after
//! Ni, Zhu, Dou, Song & An, *Predicting the ascent of high-altitude tethered spherical
//! balloons*, Aerospace Science and Technology (2025), doi 10.1016/j.ast.2025.111087
//! ("the paper"; equation numbers in the docs are the paper's).
//!
//! Layers, inside out:
//! - physics: [`atmosphere`] (Eqs 1–6), [`drag`] (Eqs 12, 13, 21, 22), [`balloon`]
//!   (Eqs 7–11), [`tether`] (segment method, Eqs 14–25), [`continuum`] (the K → 0 ODE),
//!   [`fem`] (elastic catenary finite elements, Eqs 27–37);
//! - numerics: [`numerics`] (Brent roots via argmin, Dormand–Prince 5(4), dense linear solve);
//! - model: [`model`] (one resolved design), [`ascent`] (ascent path, maximum altitude,
//!   profile at a given released length), [`verify`] (the three tether models compared);
//! - edges: the `aerostat` binary (`cli`), which alone prints.
//!
//! Conventions: SI units everywhere, the unit in every name. Heights h and the balloon
//! altitude H are above the ground anchor (the atmosphere adds `site.ground_altitude_m`);
//! x is downwind from the anchor; the unstretched arc length s runs from the balloon
//! attachment point (H − D/2) down to the anchor; θ is measured from the vertical.

// Units are written in brackets, `[m]`, `[N]`, `[Pa]`, as in the paper; rustdoc would take each
// for a link to an item of that name.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod ascent;
pub mod atmosphere;
pub mod balloon;
pub mod config;
pub mod continuum;
pub mod design;
pub mod drag;
pub mod error;
pub mod fem;
pub mod model;
pub mod numerics;
pub mod query;
pub mod store;
pub mod sweep;
pub mod tether;
pub mod units;
pub mod verify;

pub use config::Config;
pub use error::{Error, Result};
pub use model::Model;
pub use tether::{Method, TetherSolution};

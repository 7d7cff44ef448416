//! # aerostat
//!
//! Quasi-static model of a tethered spherical helium balloon in a power-law wind, after
//! Ni, Zhu, Dou, Song & An, *Predicting the ascent of high-altitude tethered spherical
//! balloons*, Aerospace Science and Technology (2025), doi 10.1016/j.ast.2025.111087
//! ("the paper"; equation numbers in the docs are the paper's).
//!
//! Layers, inside out (ARCHITECTURE.md has the map; `tests/layers.rs` holds this list, the
//! map and the code to the same layers):
//! - foundation: [`error`], [`units`], [`cancel`] (the stop flag long loops check),
//!   [`numerics`] (roots and minimisation via argmin, Dormand–Prince 5(4), Gauss–Legendre,
//!   damped Newton, dense linear solve — no physics), [`input`] (files aerostat did not write,
//!   read within bounds);
//! - physics: [`atmosphere`] (Eqs 1–6), [`drag`] (Eqs 12, 13, 21, 22), [`balloon`]
//!   (Eqs 7–11), [`body`] (a lifting body's coefficients and trim);
//! - measured inputs: [`measured`] (wind profiles, soundings, IGRA 2 files, sets of profiles,
//!   read into levels above the ground);
//! - parameters: [`config`] (one struct per physical object, `Default` = Table 1, TOML; the
//!   parameter table; measured winds), [`limits`];
//! - model: [`model`] (one resolved design: its forces, stresses and safety factor);
//! - tether: [`tether`] (segment method, Eqs 14–25; [`tether::continuum`], the K → 0 ODE; the
//!   3-D marches), [`fem`] (elastic catenary finite elements, Eqs 27–37);
//! - one design: [`design`] (its record), [`ascent`] (ascent path, maximum altitude, profile at
//!   a given released length), [`verify`] (the three tether models compared);
//! - many designs: [`sweep`] (the D × L grid, in parallel, at one wind or at each of a wind
//!   axis), [`envelope`] (one design across wind speeds);
//! - files: [`store`] (the Parquet database), [`output`] (atomic writes), `explore` (SQL over
//!   the database and result files; feature `polars`);
//! - inverse design: [`query`] (isolines, intersections, nearest designs, batches),
//!   [`robust`] (the design that holds over a range of winds), [`climate`] (one design in
//!   every profile of a set; the availability design);
//! - requests: [`request`] (one type per command, checked on construction, one method that
//!   answers);
//! - front ends: the `aerostat` binary (`cli`, `main`), which alone prints; this crate's root
//!   (`lib`, its re-exports); the Python package (`python/`).
//!
//! # Example
//! A forward solve, a small design database, and one inverse-design question:
//!
//! ```
//! use aerostat::{Config, Engine, Method, Model, Query, Status, SweepGrid, Target};
//!
//! # fn main() -> aerostat::Result<()> {
//! // The paper's Table 1 balloon (D = 5 m) in the default wind.
//! let config = Config::default();
//! let model = Model::new(&config)?;
//! let ascent = aerostat::ascent(&model, Method::Continuous)?;
//! assert!((ascent.summary.max_altitude_m - 1052.15).abs() < 0.01);
//! let at_1000 = aerostat::profile(&model, Method::Continuous, 1000.0, Default::default(), 0.0)?;
//! assert!((at_1000.altitude_m - 863.5).abs() < 0.1);
//!
//! // A small database: D = 4 … 6 m every 0.5 m, 11 lengths each.
//! let dir = std::env::temp_dir().join(format!("aerostat-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).map_err(|e| aerostat::Error::io(e.to_string()))?;
//! let path = dir.join("small.parquet");
//! let grid = SweepGrid { d_min_m: 4.0, d_max_m: 6.0, d_step_m: 0.5, length_samples: 11 };
//! aerostat::build_database(&config, &grid, None, &path, &|| {})?;
//!
//! // Which design drifts 478 m at 864 m altitude? (Table 1 at L ≈ 1000 m.)
//! let table = aerostat::load_database(&path)?;
//! let engine = Engine::new(&table, &config)?;
//! let target = Target { drift_m: Some(478.0), altitude_m: Some(864.0), ..Default::default() };
//! let answer = engine.answer(&Query { target, ..Default::default() })?;
//! assert_eq!(answer.status, Status::Exact);
//! let best = answer.solutions[0];
//! assert!((best.diameter_m - 5.0).abs() < 0.05 && (best.tether_length_m - 1000.0).abs() < 10.0);
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok(())
//! # }
//! ```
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
pub mod body;
pub mod cancel;
pub mod climate;
pub mod config;
pub mod design;
pub mod drag;
pub mod envelope;
pub mod error;
#[cfg(feature = "polars")]
pub mod explore;
pub mod fem;
pub mod input;
pub mod limits;
pub mod measured;
pub mod model;
pub mod numerics;
pub mod output;
pub mod query;
pub mod request;
pub mod robust;
pub mod store;
pub mod sweep;
pub mod tether;
pub mod units;
pub mod verify;

pub use ascent::{ascent, profile, Ascent, AscentSummary, Lookup, MaxAltitude, Reach};
pub use config::Config;
pub use design::{Column, Design, DesignRow};
pub use error::{Error, Result};
pub use model::Model;
pub use query::batch::{run as run_batch, BatchRow, Targets};
pub use query::{Answer, Engine, Given, Limits, Metric, Query, Question, Solution, Status, Target};
pub use store::{build as build_database, load as load_database, DesignTable};
pub use sweep::{Shard, SweepGrid};
pub use tether::{Method, TetherSolution};
pub use verify::{compare as verify, Comparison};

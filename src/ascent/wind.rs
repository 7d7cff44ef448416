//! One balloon in one wind: "this design at this wind speed, free or grounded" — the one
//! place the envelope, the wind-axis sweep and the robust search evaluate a design at a
//! reference speed of a wind axis.

use serde::Serialize;

use crate::config::Config;
use crate::error::Result;
use crate::model::Model;
use crate::tether::{Method, TetherSolution};

use super::{at_length, at_lengths, grounded_at, reach, Reach};

/// How the tether hangs at one wind speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Hang {
    /// All of the released tether hangs between the anchor and the balloon (L ≤ L_max).
    Free,
    /// L > L_max: the balloon is at H_max and part of the tether lies on the ground.
    Grounded,
}

impl Hang {
    /// `free` or `grounded`, as in the outputs' `status` column.
    pub fn name(self) -> &'static str {
        match self {
            Hang::Free => "free",
            Hang::Grounded => "grounded",
        }
    }
}

/// The balloon of a configuration at one reference wind speed, with its reach there (the
/// continuous method's H_max and L_max).
#[derive(Debug, Clone)]
pub struct InWind {
    /// Reference wind speed [m/s] ([`crate::config::Wind::at_reference_speed`]).
    pub wind_speed_m_per_s: f64,
    /// The resolved balloon in this wind.
    pub model: Model,
    /// Its reach in this wind.
    pub reach: Reach,
}

impl InWind {
    /// The balloon of `config` (its diameter, its profile's shape) at reference speed
    /// `wind_speed_m_per_s`.
    ///
    /// # Errors
    /// A bad speed, the balloon's own errors (too small to lift itself, tether too heavy) or
    /// a solver failure of the reach.
    pub fn new(config: &Config, wind_speed_m_per_s: f64) -> Result<Self> {
        let model = Model::new(&config.at_wind_speed(wind_speed_m_per_s)?)?;
        let reach = reach(&model, Method::Continuous, None)?;
        Ok(Self {
            wind_speed_m_per_s,
            model,
            reach,
        })
    }

    /// The balloon of `config` in its wind as given (a measured profile unscaled; its
    /// `wind_speed_m_per_s` the speed at the reference height): a site's measured profile,
    /// where a calm at the reference height must not stop the rest of the profile.
    ///
    /// # Errors
    /// As [`InWind::new`].
    pub fn as_given(config: &Config) -> Result<Self> {
        let model = Model::new(config)?;
        let reach = reach(&model, Method::Continuous, None)?;
        Ok(Self {
            wind_speed_m_per_s: config.wind.speed_at_reference_m_per_s(),
            model,
            reach,
        })
    }

    /// The state on `length_m` of tether: free up to L_max, grounded beyond
    /// ([`grounded_at`]); `node_spacing_m` > 0 records the tether's nodes.
    ///
    /// # Errors
    /// A solver failure of the free equilibrium.
    pub fn at(&self, length_m: f64, node_spacing_m: f64) -> Result<(Hang, TetherSolution)> {
        let (model, reach) = (&self.model, &self.reach);
        if length_m > reach.top.max_length_m {
            self.check_grounded(length_m)?;
            let top = if node_spacing_m > 0.0 {
                let s = at_length(model, reach, reach.top.max_length_m, 0.0, node_spacing_m)?;
                Reach {
                    top_solution: s.0,
                    ..reach.clone()
                }
            } else {
                reach.clone()
            };
            return Ok((Hang::Grounded, grounded_at(model, &top, length_m)));
        }
        let (s, _) = at_length(model, reach, length_m, 0.0, node_spacing_m)?;
        Ok((Hang::Free, s))
    }

    /// The states on ascending lengths `lengths_m`, the free ones solved together
    /// ([`at_lengths`], about 2 marches a length), grounded beyond L_max.
    pub fn at_lengths(&self, lengths_m: &[f64]) -> Vec<Result<(Hang, TetherSolution)>> {
        let free = lengths_m.partition_point(|&l| l <= self.reach.top.max_length_m);
        let mut out: Vec<Result<(Hang, TetherSolution)>> =
            at_lengths(&self.model, &self.reach, &lengths_m[..free])
                .into_iter()
                .map(|s| s.map(|s| (Hang::Free, s)))
                .collect();
        out.extend(lengths_m[free..].iter().map(|&l| {
            self.check_grounded(l)?;
            Ok((Hang::Grounded, grounded_at(&self.model, &self.reach, l)))
        }));
        out
    }

    /// A lifting body whose ascent ended where it lost its trim cannot rest at H_max with
    /// tether on the ground: more tether than L_max has it dive.
    ///
    /// # Errors
    /// [`crate::error::Error::NoStableTrim`] (at the trim's ceiling) for such a body beyond L_max.
    fn check_grounded(&self, length_m: f64) -> Result<()> {
        let top = &self.reach.top;
        if top.limit != super::AscentLimit::NoStableTrim || length_m <= top.max_length_m {
            return Ok(());
        }
        let h = top.max_altitude_m + 1e-3;
        match self.model.trim_at(h) {
            Err(e) => Err(e),
            Ok(_) => Err(crate::error::Error::NoStableTrim {
                wind_speed_m_per_s: self.model.balloon_wind.speed_m_per_s(h),
                altitude_m: h,
                alpha_min_deg: self.model.config.body.alpha_range_deg().0,
                alpha_max_deg: self.model.config.body.alpha_range_deg().1,
            }),
        }
    }
}

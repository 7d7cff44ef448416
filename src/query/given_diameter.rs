//! D and X\* or H\* given: a root on the ascent path of that balloon (Brent in H); out of
//! reach, the nearest end of the path (usually L_max, or the length limit); under a stress
//! limit the free answer breaks, a search along the ascent.

use crate::ascent::{self, Reach};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numerics::root;
use crate::tether::Method;
use crate::tether::TetherSolution;

use super::evaluate::{Line, DRIFT_RESIDUAL_M};
use super::{invalid, Engine, Found, Given, Query, Status};

impl<'a> Engine<'a> {
    pub(super) fn given_diameter(&self, q: &Query, d: f64, given: Given) -> Result<Found> {
        if let Some(m) = q.constraints.max_diameter_m {
            if d > m {
                return Err(invalid("diameter_m", d, &format!("≤ max_diameter_m = {m}")));
            }
        }
        let model = self.model(d)?;
        let reach = ascent::reach(&model, Method::Continuous, None)?;
        let lo = 0.5 * d;
        let (h_top, top) = line_top(&model, &reach, q)?;
        let target = given.target();
        if target >= given.of(&top) {
            return Ok((
                Status::of_miss(target - given.of(&top)),
                vec![self.solution(d, &top, q, 1)],
            ));
        }
        if let Given::Altitude(hh) = given {
            if target <= lo {
                let s = ascent::at_length(&model, &reach, 0.0, 0.0, 0.0)?.0;
                return Ok((
                    Status::of_miss(target - lo),
                    vec![self.solution(d, &s, q, 1)],
                ));
            }
            let s = self
                .at_altitude(d, hh)?
                .ok_or_else(|| Error::NoConvergence {
                    what: "altitude query".into(),
                    detail: format!("no equilibrium at H = {hh} m"),
                })?;
            return Ok((Status::Exact, vec![self.solution(d, &s, q, 1)]));
        }
        let line = Line::new(|hh| self.at_altitude(d, hh));
        let f = |hh: f64| line.value(hh, f64::NAN, |s| s.drift_m - target);
        let r = root::brent_to(f, lo, h_top, 1e-10, DRIFT_RESIDUAL_M, 100)
            .map_err(|e| e.into_error("drift root in H"))?;
        let s = line.at(r.x)?.ok_or_else(|| Error::NoConvergence {
            what: "drift query".into(),
            detail: format!("no equilibrium at H = {:.3} m", r.x),
        })?;
        Ok((
            Status::Exact,
            vec![self.solution(d, &s, q, r.iterations + 2)],
        ))
    }

    /// [`Self::given_diameter`] under a stress limit: the ascent of balloon `d` sampled at 33
    /// altitudes up to its top (L_max or the length limit).
    pub(super) fn diameter_line_limited(&self, q: &Query, d: f64, given: Given) -> Result<Found> {
        let model = self.model(d)?;
        let reach = ascent::reach(&model, Method::Continuous, None)?;
        let (h_top, top) = line_top(&model, &reach, q)?;
        let lo = 0.5 * d;
        let miss = |s: &TetherSolution| given.miss(s);
        let eval = |hh: f64| -> Result<Option<(f64, TetherSolution)>> {
            if hh >= h_top {
                return Ok(Some((d, top.clone())));
            }
            Ok(self.at_altitude(d, hh)?.map(|s| (d, s)))
        };
        let mut samples = Vec::with_capacity(33);
        for k in 0..=32 {
            let hh = lo + (h_top - lo) * k as f64 / 32.0;
            if let Some((_, s)) = eval(hh)? {
                samples.push((hh, miss(&s), self.stress_pa(&s)));
            }
        }
        self.limited_line(q, &samples, eval, miss)
    }
}

/// The top of balloon `model`'s line in a D-given query: (H, solution) at L_max, or at the
/// length limit of `q` if that is shorter.
fn line_top(model: &Model, reach: &Reach, q: &Query) -> Result<(f64, TetherSolution)> {
    match q.constraints.max_length_m {
        Some(lm) if lm < reach.top.max_length_m => {
            let (s, _) = ascent::at_length(model, reach, lm, 0.0, 0.0)?;
            Ok((s.altitude_m, s))
        }
        _ => Ok((reach.top.max_altitude_m, reach.top_solution.clone())),
    }
}

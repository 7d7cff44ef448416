//! The design sweep: every balloon diameter D of a grid, every released length L from 0 to
//! that diameter's L_max, evaluated with the continuous method, in parallel over diameters.
//!
//! Grid: D_i = d_min + i·Δd (i = 0 … n_d − 1, up to d_max), and for each diameter the
//! normalised length u_j = L / L_max(D) = j/(n_u − 1), so that the grid is rectangular in
//! (D, u) whatever L_max(D) is; L is stored too. The row with u = 1 is the diameter's maximum
//! (H_max, L_max, X at L_max). Rows are ordered by D then L and do not depend on the thread
//! count. A cell that fails is a row with status = the error message and no values; the sweep
//! does not abort.
//!
//! Shards: `Shard { index: I, count: N }` (1-based) takes the diameter blocks b ≡ I − 1 (mod N)
//! of `SHARD_BLOCK` consecutive diameters, so N machines each get a similar spread of sizes.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::ascent::{self, Hang, InWind, Reach};
use crate::config::Config;
use crate::design::{DesignRow, WindCell};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::tether::Method;
use crate::tether::TetherSolution;

/// Consecutive diameters per shard block.
pub const SHARD_BLOCK: usize = 8;

/// The (D, u) grid of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepGrid {
    /// Smallest diameter [m].
    pub d_min_m: f64,
    /// Largest diameter [m] (included when on the step).
    pub d_max_m: f64,
    /// Diameter step [m].
    pub d_step_m: f64,
    /// Samples of u = L/L_max in [0, 1], both ends included.
    pub length_samples: usize,
}

impl SweepGrid {
    /// Check the grid's ranges.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the flag-like field.
    pub fn validate(&self) -> Result<()> {
        crate::error::positive("d_min_m", self.d_min_m)?;
        crate::error::positive("d_step_m", self.d_step_m)?;
        if !(self.d_max_m.is_finite() && self.d_max_m >= self.d_min_m) {
            return Err(Error::InvalidParameter {
                field: "d_max_m".into(),
                value: self.d_max_m,
                expected: format!("finite and ≥ d_min_m = {}", self.d_min_m),
            });
        }
        if self.diameter_count() > 100_000 {
            return Err(Error::InvalidParameter {
                field: "d_step_m".into(),
                value: self.d_step_m,
                expected: format!(
                    "≥ {:.3e} m, for at most 100000 diameters from d_min_m = {} to d_max_m = {}",
                    (self.d_max_m - self.d_min_m) / 99_999.0,
                    self.d_min_m,
                    self.d_max_m
                ),
            });
        }
        if !(2..=100_000).contains(&self.length_samples) {
            return Err(Error::InvalidParameter {
                field: "length_samples".into(),
                value: self.length_samples as f64,
                expected: "an integer within [2, 100000]".into(),
            });
        }
        Ok(())
    }

    /// Number of diameters (`usize::MAX` for a step too small to count them by).
    pub fn diameter_count(&self) -> usize {
        let steps = ((self.d_max_m - self.d_min_m) / self.d_step_m + 1e-9).floor();
        if steps < 0.0 {
            0 // d_max below d_min (validate refuses it)
        } else if steps < 1e15 {
            steps as usize + 1
        } else {
            usize::MAX
        }
    }

    /// Diameter `i` [m], rounded to 1e-9 m so that it prints as written.
    pub fn diameter(&self, i: usize) -> f64 {
        ((self.d_min_m + i as f64 * self.d_step_m) * 1e9).round() / 1e9
    }

    /// All diameters [m].
    pub fn diameters(&self) -> Vec<f64> {
        (0..self.diameter_count())
            .map(|i| self.diameter(i))
            .collect()
    }

    /// u_j = j/(n_u − 1).
    pub fn fractions(&self) -> Vec<f64> {
        let n = self.length_samples;
        (0..n).map(|j| j as f64 / (n - 1) as f64).collect()
    }
}

/// The smallest diameter on a `step_m` grid whose balloon flies (net lift at the ground
/// positive and able to carry one altitude step of tether) — 2.63 m for Table 1 [m].
///
/// # Errors
/// As [`Model::min_diameter_m`].
pub fn smallest_flying_diameter_m(config: &Config, step_m: f64) -> Result<f64> {
    crate::error::positive("d_step_m", step_m)?;
    let model = Model::new(config)?;
    let mut d = (model.min_diameter_m()? / step_m - 1e-9).ceil() * step_m;
    for _ in 0..10_000 {
        let mut c = config.clone();
        c.balloon.diameter_m = (d * 1e9).round() / 1e9;
        if ascent::check_flies(&Model::new(&c)?).is_ok() {
            return Ok(c.balloon.diameter_m);
        }
        d += step_m;
    }
    Err(Error::NoConvergence {
        what: "smallest flying diameter".into(),
        detail: "none within 10000 steps".into(),
    })
}

/// One shard of N (1-based index).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// I in 1..=N.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Shard {
    /// Parse "I/N".
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] unless 1 ≤ I ≤ N.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = || Error::InvalidParameter {
            field: format!("shard \"{text}\""),
            value: f64::NAN,
            expected: "I/N with integers 1 ≤ I ≤ N".into(),
        };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// Whether diameter index `i` belongs to this shard.
    pub fn holds(&self, i: usize) -> bool {
        (i / SHARD_BLOCK) % self.count == self.index - 1
    }
}

/// The row of a solved cell: the grid's D, u and the L asked for (the solution's own L agrees
/// to the root tolerance), and the design.
fn row(model: &Model, u: f64, l: f64, s: &TetherSolution) -> DesignRow {
    DesignRow {
        diameter_m: model.diameter_m(),
        tether_length_m: l,
        length_fraction: u,
        outcome: Ok(model.design(s)),
        wind: None,
    }
}

fn failed(d: f64, u: f64, l: f64, e: &Error) -> DesignRow {
    DesignRow {
        diameter_m: d,
        tether_length_m: l,
        length_fraction: u,
        outcome: Err(e.status()),
        wind: None,
    }
}

/// All rows of one diameter.
pub fn diameter_rows(config: &Config, d: f64, fractions: &[f64]) -> Vec<DesignRow> {
    let c = config.with_diameter_m(d);
    let reach: Result<(Model, Reach)> = Model::new(&c).and_then(|m| {
        let r = ascent::reach(&m, Method::Continuous, None)?;
        Ok((m, r))
    });
    let (model, reach) = match reach {
        Ok(x) => x,
        Err(e) => return fractions.iter().map(|&u| failed(d, u, 0.0, &e)).collect(),
    };
    let lengths: Vec<f64> = fractions
        .iter()
        .map(|&u| {
            if u >= 1.0 {
                reach.top.max_length_m
            } else {
                u * reach.top.max_length_m
            }
        })
        .collect();
    let solutions = ascent::at_lengths(&model, &reach, &lengths);
    fractions
        .iter()
        .zip(&lengths)
        .zip(solutions)
        .map(|((&u, &l), s)| match s {
            Ok(s) => row(&model, u, l, &s),
            Err(e) => failed(d, u, l, &e),
        })
        .collect()
}

/// The rows of one diameter at each wind speed of a wind axis (`None` for the winds `wanted`
/// leaves out). The lengths are common to every wind: u_j · L*, with L* the largest L_max of
/// this balloon over all the speeds, so that each (D, L) has a row at every wind; where L
/// exceeds that wind's L_max the row is the grounded state ([`ascent::grounded_at`], status
/// `grounded`).
pub fn diameter_rows_in_winds(
    config: &Config,
    d: f64,
    fractions: &[f64],
    speeds_m_per_s: &[f64],
    wanted: &dyn Fn(usize) -> bool,
) -> Vec<Option<Vec<DesignRow>>> {
    let config = config.with_diameter_m(d);
    let reaches: Vec<Result<InWind>> = speeds_m_per_s
        .iter()
        .map(|&v| InWind::new(&config, v))
        .collect();
    let longest = reaches
        .iter()
        .filter_map(|r| r.as_ref().ok())
        .map(|w| w.reach.top.max_length_m)
        .fold(f64::NAN, f64::max);
    let longest = if longest.is_nan() { 0.0 } else { longest };
    let lengths: Vec<f64> = fractions
        .iter()
        .map(|&u| if u >= 1.0 { longest } else { u * longest })
        .collect();
    reaches
        .iter()
        .zip(speeds_m_per_s)
        .enumerate()
        .map(|(w, (reach, &v))| {
            if !wanted(w) {
                return None;
            }
            let balloon = match reach {
                Ok(x) => x,
                Err(e) => {
                    return Some(
                        fractions
                            .iter()
                            .zip(&lengths)
                            .map(|(&u, &l)| DesignRow {
                                wind: Some(WindCell {
                                    wind_speed_m_per_s: v,
                                    max_length_m: f64::NAN,
                                    max_altitude_m: f64::NAN,
                                    max_drift_m: f64::NAN,
                                    grounded: false,
                                }),
                                ..failed(d, u, l, e)
                            })
                            .collect(),
                    )
                }
            };
            let (model, top) = (&balloon.model, &balloon.reach.top);
            let cell = |grounded: bool| WindCell {
                wind_speed_m_per_s: v,
                max_length_m: top.max_length_m,
                max_altitude_m: top.max_altitude_m,
                max_drift_m: top.drift_at_max_length_m,
                grounded,
            };
            let rows = fractions
                .iter()
                .zip(&lengths)
                .zip(balloon.at_lengths(&lengths))
                .map(|((&u, &l), s)| match s {
                    Ok((hang, s)) => DesignRow {
                        wind: Some(cell(hang == Hang::Grounded)),
                        ..row(model, u, l, &s)
                    },
                    Err(e) => DesignRow {
                        wind: Some(cell(false)),
                        ..failed(d, u, l, &e)
                    },
                })
                .collect();
            Some(rows)
        })
        .collect()
}

/// The sweep of a database with a wind axis: every diameter of `grid` at every reference
/// wind speed of `speeds_m_per_s` (see [`diameter_rows_in_winds`]), in parallel over
/// diameters. Rows come back sorted by wind, then D, then L. A shard takes the (wind,
/// diameter block) pairs k = w · n_blocks + b with k ≡ I − 1 (mod N).
///
/// Stopped early when this thread's [`crate::cancel`] token is cancelled (checked before each
/// diameter).
///
/// # Errors
/// [`Error::InvalidParameter`] for a bad grid, config or speed; [`Error::Cancelled`].
pub fn run_in_winds(
    config: &Config,
    grid: &SweepGrid,
    speeds_m_per_s: &[f64],
    shard: Option<Shard>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<DesignRow>> {
    config.validate()?;
    grid.validate()?;
    for &v in speeds_m_per_s {
        config.at_wind_speed(v)?;
    }
    let fractions = grid.fractions();
    let blocks = grid.diameter_count().div_ceil(SHARD_BLOCK);
    let holds = |w: usize, i: usize| {
        shard.is_none_or(|s| (w * blocks + i / SHARD_BLOCK) % s.count == s.index - 1)
    };
    let indices: Vec<usize> = (0..grid.diameter_count())
        .filter(|&i| (0..speeds_m_per_s.len()).any(|w| holds(w, i)))
        .collect();
    let token = crate::cancel::current();
    let per_diameter: Vec<Vec<Option<Vec<DesignRow>>>> = indices
        .par_iter()
        .map(|&i| {
            crate::cancel::within(token.as_ref(), || {
                if crate::cancel::requested() {
                    return Vec::new();
                }
                let rows = diameter_rows_in_winds(
                    config,
                    grid.diameter(i),
                    &fractions,
                    speeds_m_per_s,
                    &|w| holds(w, i),
                );
                progress();
                rows
            })
        })
        .collect();
    cancelled()?;
    let mut out = Vec::new();
    for w in 0..speeds_m_per_s.len() {
        for rows in &per_diameter {
            if let Some(r) = &rows[w] {
                out.extend(r.iter().cloned());
            }
        }
    }
    Ok(out)
}

/// Run the sweep (or one shard of it) on the current rayon pool; `progress` is called once per
/// finished diameter from the worker threads. Rows come back sorted by D then L.
///
/// Stopped early when this thread's [`crate::cancel`] token is cancelled (checked before each
/// diameter).
///
/// # Errors
/// [`Error::InvalidParameter`] for a bad grid or config; [`Error::Cancelled`].
pub fn run(
    config: &Config,
    grid: &SweepGrid,
    shard: Option<Shard>,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<DesignRow>> {
    config.validate()?;
    grid.validate()?;
    let fractions = grid.fractions();
    let indices: Vec<usize> = (0..grid.diameter_count())
        .filter(|&i| shard.is_none_or(|s| s.holds(i)))
        .collect();
    let token = crate::cancel::current();
    let blocks: Vec<Vec<DesignRow>> = indices
        .par_iter()
        .map(|&i| {
            crate::cancel::within(token.as_ref(), || {
                if crate::cancel::requested() {
                    return Vec::new();
                }
                let rows = diameter_rows(config, grid.diameter(i), &fractions);
                progress();
                rows
            })
        })
        .collect();
    cancelled()?;
    Ok(blocks.into_iter().flatten().collect())
}

/// [`Error::Cancelled`] once this thread's [`crate::cancel`] token is cancelled.
fn cancelled() -> Result<()> {
    if crate::cancel::requested() {
        return Err(Error::Cancelled("the sweep was interrupted".into()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Column;

    fn grid() -> SweepGrid {
        SweepGrid {
            d_min_m: 4.0,
            d_max_m: 4.2,
            d_step_m: 0.1,
            length_samples: 5,
        }
    }

    #[test]
    fn a_cancelled_sweep_stops_with_an_error_and_an_uncancelled_token_changes_nothing() {
        let c = Config::default();
        let stop = crate::cancel::Token::new();
        stop.cancel();
        crate::cancel::scope(&stop, || {
            assert!(matches!(
                run(&c, &grid(), None, &|| {}),
                Err(Error::Cancelled(_))
            ));
            assert!(matches!(
                run_in_winds(&c, &grid(), &[2.0, 3.0], None, &|| {}),
                Err(Error::Cancelled(_))
            ));
        });
        let go = crate::cancel::Token::new();
        let rows = crate::cancel::scope(&go, || run(&c, &grid(), None, &|| {})).unwrap();
        assert_eq!(rows, run(&c, &grid(), None, &|| {}).unwrap());
        assert_eq!(rows.len(), 3 * 5);
    }

    #[test]
    fn grid_counts_include_both_ends() {
        let g = SweepGrid {
            d_min_m: 2.63,
            d_max_m: 10.0,
            d_step_m: 0.01,
            length_samples: 101,
        };
        assert_eq!(g.diameter_count(), 738);
        assert_eq!(g.diameter(737), 10.0);
        assert_eq!(g.diameter(1), 2.64);
        assert_eq!(g.fractions()[100], 1.0);
    }

    #[test]
    fn table_1_sweep_starts_at_2_63_m() {
        assert_eq!(
            smallest_flying_diameter_m(&Config::default(), 0.01).unwrap(),
            2.63
        );
    }

    #[test]
    fn shards_partition_the_diameters() {
        let shards: Vec<Shard> = (1..=3)
            .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
            .collect();
        for i in 0..100 {
            assert_eq!(
                shards.iter().filter(|s| s.holds(i)).count(),
                1,
                "diameter {i}"
            );
        }
        assert!(
            Shard::parse("0/3").is_err()
                && Shard::parse("4/3").is_err()
                && Shard::parse("x").is_err()
        );
    }

    #[test]
    fn rows_end_at_the_maximum_and_start_on_the_ground() {
        let rows = run(&Config::default(), &grid(), None, &|| {}).unwrap();
        assert_eq!(rows.len(), 15);
        let first = &rows[0];
        assert_eq!(first.tether_length_m, 0.0);
        assert_eq!(first.value(Column::AltitudeM), Some(2.0)); // centre at D/2
        let last = &rows[4];
        assert_eq!(last.length_fraction, 1.0);
        let top = ascent::max_altitude(
            &Model::new(&Config {
                balloon: crate::config::Balloon {
                    diameter_m: 4.0,
                    ..Default::default()
                },
                ..Default::default()
            })
            .unwrap(),
            Method::Continuous,
        )
        .unwrap();
        assert_eq!(last.tether_length_m, top.max_length_m);
        assert!(rows.iter().all(|r| r.status() == "ok"));
    }

    #[test]
    fn a_diameter_that_cannot_fly_gives_failed_rows_not_an_abort() {
        let g = SweepGrid {
            d_min_m: 2.0,
            d_max_m: 3.0,
            d_step_m: 1.0,
            length_samples: 3,
        };
        let rows = run(&Config::default(), &g, None, &|| {}).unwrap();
        assert_eq!(rows.len(), 6);
        assert!(
            rows[0].status().contains("net lift") && rows[0].value(Column::AltitudeM).is_none()
        );
        assert_eq!(rows[3].status(), "ok");
    }
}

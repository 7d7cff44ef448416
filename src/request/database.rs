//! The requests answered from a design database: building it, one inverse-design question,
//! a batch of them.

use std::path::Path;

use crate::config::{Config, Overrides, WindSpec};
use crate::error::{Error, Result};
use crate::query::{self, batch, Answer, Engine, Limits, Metric, Target};
use crate::store::{self, Built, DesignTable};
use crate::sweep::{self, Shard, SweepGrid};

use super::Names;

/// The diameter axis of a database as asked: the smallest diameter may be left to the
/// balloon (the smallest that flies, rounded up to the step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    /// Smallest diameter [m] (None: the smallest that flies).
    pub d_min_m: Option<f64>,
    /// Largest diameter [m].
    pub d_max_m: f64,
    /// Diameter step [m].
    pub d_step_m: f64,
    /// Samples of u = L/L_max(D) per diameter.
    pub length_samples: usize,
}

impl GridSpec {
    /// The default database's grid (`aerostat build` without grid flags).
    pub const DEFAULT: GridSpec = GridSpec {
        d_min_m: None,
        d_max_m: 10.0,
        d_step_m: 0.01,
        length_samples: 101,
    };

    /// The grid for `config`, checked.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a bad grid, the balloon's errors when the smallest
    /// diameter is left to it.
    pub fn grid(&self, config: &Config) -> Result<SweepGrid> {
        let d_min_m = match self.d_min_m {
            Some(d) => d,
            None => sweep::smallest_flying_diameter_m(config, self.d_step_m)?,
        };
        let grid = SweepGrid {
            d_min_m,
            d_max_m: self.d_max_m,
            d_step_m: self.d_step_m,
            length_samples: self.length_samples,
        };
        grid.validate()?;
        Ok(grid)
    }
}

/// `aerostat build`: the sweep over D × L (and wind speeds) written to a database.
#[derive(Debug, Clone)]
pub struct Build {
    /// The resolved design (its diameter is swept).
    pub config: Config,
    /// The grid.
    pub grid: SweepGrid,
    /// The reference wind speeds of a wind axis (None: a single-wind database).
    pub wind_axis_m_per_s: Option<Vec<f64>>,
    /// One shard of the sweep.
    pub shard: Option<Shard>,
    /// Worker threads (None: one per core).
    pub threads: Option<usize>,
}

impl Build {
    /// Most worker threads.
    pub const MAX_THREADS: usize = 1024;

    /// The request, checked: the thread count, the design, the grid, the speeds.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field as `names` spells it, the design's and
    /// the grid's errors.
    pub fn new(
        design: &Overrides,
        grid: &GridSpec,
        winds: Option<(&WindSpec, usize)>,
        shard: Option<Shard>,
        threads: Option<usize>,
        names: Names,
    ) -> Result<Self> {
        if let Some(n) = threads {
            if !(1..=Self::MAX_THREADS).contains(&n) {
                return Err(Error::InvalidQuestion(format!(
                    "{} = {n} is invalid: must be within [1, {}]",
                    names.field("threads"),
                    Self::MAX_THREADS
                )));
            }
        }
        let config = design.resolve()?;
        Self::of(config, grid, winds, shard, threads)
    }

    /// The request for a resolved design (a database built on demand: the default one, a
    /// robust design's seeds).
    ///
    /// # Errors
    /// The grid's errors and the speeds'.
    pub fn of(
        config: Config,
        grid: &GridSpec,
        winds: Option<(&WindSpec, usize)>,
        shard: Option<Shard>,
        threads: Option<usize>,
    ) -> Result<Self> {
        let grid = grid.grid(&config)?;
        let wind_axis_m_per_s = match winds {
            Some((spec, samples)) => Some(spec.speeds(samples)?),
            None => None,
        };
        Ok(Self {
            config,
            grid,
            wind_axis_m_per_s,
            shard,
            threads,
        })
    }

    /// Diameters this build computes (a wind-axis shard computes every diameter that has
    /// one of its (wind, block) pairs).
    pub fn diameters(&self) -> usize {
        match self.wind_axis_m_per_s {
            Some(_) => self.grid.diameter_count(),
            None => (0..self.grid.diameter_count())
                .filter(|&i| self.shard.is_none_or(|s| s.holds(i)))
                .count(),
        }
    }

    /// Build the database at `path` (its folder made if missing), on a pool of
    /// [`Build::threads`] threads, `progress` called once per diameter, stopped early once
    /// this thread's [`crate::cancel`] token is cancelled.
    ///
    /// # Errors
    /// [`Error::Io`] when the folder or the file cannot be written or the threads cannot be
    /// started; the sweep's errors; [`Error::Cancelled`].
    pub fn answer(&self, path: &Path, progress: &(dyn Fn() + Sync)) -> Result<Built> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| Error::io_from(format!("cannot create {}: {e}", dir.display()), e))?;
        }
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(n) = self.threads {
            pool = pool.num_threads(n);
        }
        let pool = pool
            .build()
            .map_err(|e| Error::io_from(format!("cannot start the worker threads: {e}"), e))?;
        // the pool's threads are not this one: the calling thread's cancel token goes with
        // the work (a server's time limit stops a seed build as it stops the model)
        let token = crate::cancel::current();
        pool.install(|| {
            crate::cancel::within(token.as_ref(), || {
                store::build_in_winds(
                    &self.config,
                    &self.grid,
                    self.wind_axis_m_per_s.as_deref(),
                    self.shard,
                    path,
                    progress,
                )
            })
        })
    }
}

/// `aerostat query`: one inverse-design question, answered from a database.
#[derive(Debug, Clone)]
pub struct Query {
    /// The resolved design (without a diameter: the database sweeps it).
    pub config: Config,
    /// The question.
    pub query: query::Query,
}

impl Query {
    /// The request, checked: no diameter in the design, the design, two of the four targets,
    /// the limits.
    ///
    /// # Errors
    /// As [`Overrides::check_swept`], the design's errors, [`query::Query::validate_as`].
    pub fn new(
        design: &Overrides,
        target: Target,
        limits: Limits,
        metric: Metric,
        names: Names,
    ) -> Result<Self> {
        design.check_swept("query", names)?;
        Self::of(design.resolve()?, target, limits, metric, names)
    }

    /// The request for a resolved design (Python's: the database's own parameters).
    ///
    /// # Errors
    /// As [`query::Query::validate_as`].
    pub fn of(
        config: Config,
        target: Target,
        limits: Limits,
        metric: Metric,
        names: Names,
    ) -> Result<Self> {
        let query = query::Query {
            target,
            constraints: limits,
            metric,
        };
        query.validate_as(names)?;
        Ok(Self { config, query })
    }

    /// The answer from `table`, built with `config` (the request's design, or the database's
    /// at a speed of its wind axis).
    ///
    /// # Errors
    /// [`Error::NoFeasibleDesign`], a solver failure, a table too small.
    pub fn answer(&self, config: &Config, table: &DesignTable) -> Result<Answer> {
        Engine::new(table, config)?.answer(&self.query)
    }
}

/// `aerostat batch`: a target list answered row by row; the limits and metric apply to every
/// row that gives none of its own.
#[derive(Debug, Clone)]
pub struct Batch {
    /// The resolved design (without a diameter: the database sweeps it).
    pub config: Config,
    /// Limits of rows without their own.
    pub limits: Limits,
    /// Distance measure for the nearest design.
    pub metric: Metric,
}

impl Batch {
    /// The request, checked: no diameter, the design, the default limits.
    ///
    /// # Errors
    /// As [`Overrides::check_swept`], the design's errors, [`Limits::validate`].
    pub fn new(design: &Overrides, limits: Limits, metric: Metric, names: Names) -> Result<Self> {
        design.check_swept("batch", names)?;
        Self::of(design.resolve()?, limits, metric)
    }

    /// The request for a resolved design (Python's: the database's own parameters).
    ///
    /// # Errors
    /// As [`Limits::validate`].
    pub fn of(config: Config, limits: Limits, metric: Metric) -> Result<Self> {
        // the flags' limits apply to every row that gives none: wrong, they are an error up front
        limits.validate()?;
        Ok(Self {
            config,
            limits,
            metric,
        })
    }

    /// The rows of `targets`, answered by `engine` on rayon's pool in input order.
    pub fn answer(&self, engine: &Engine, targets: &batch::Targets) -> Vec<batch::BatchRow> {
        batch::run(engine, targets, self.limits, self.metric)
    }
}

//! The flag groups several commands share: the design parameters, the database grid, the
//! inverse-design limits and metric, the database path. Every dimensional flag carries its SI
//! unit in its name.

use clap::builder::TypedValueParser as _;
use clap::{Args, FromArgMatches, ValueEnum};
use std::path::PathBuf;

use aerostat::config::{Config, ModelProfile, Overrides, WindFormat, PARAMETERS};
use aerostat::measured::profiles::{Filters, ProfileSet};
use aerostat::query::{Limits, Metric};
use aerostat::request::Names;
use aerostat::robust::{Objective, Place, Requirements};
use aerostat::Method;

/// Solver method flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Adaptive ODE for the continuum (K → 0) tether; fast, the default.
    Continuous,
    /// The paper's segment march with segment length K.
    Segments,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Continuous => Method::Continuous,
            MethodArg::Segments => Method::Segments,
        }
    }
}

/// Model profile flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ModelArg {
    /// What the authors' HATASIM tool computes (the paper's published numbers).
    Hatasim,
    /// The paper's equations exactly as printed.
    Paper,
}

/// The design: a TOML file, the files and choices, and the numeric flags that override it, one
/// for each row of [`PARAMETERS`] (the table defines them; [`DesignArgs`] adds them to clap).
#[derive(Debug, Clone)]
pub struct DesignArgs {
    /// The files and choices.
    pub files: DesignFiles,
    /// The numeric flags given, by their place in [`PARAMETERS`].
    numbers: Vec<(usize, f64)>,
}

/// The design flags that are files or choices.
#[derive(Debug, Args, Clone)]
pub struct DesignFiles {
    /// TOML file with any of [balloon], [tether], [wind], [site], [numerics], [model].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Model profile [default: hatasim, or the config's].
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// A measured wind profile, replacing the power law: a CSV with columns
    /// height_m,speed_m_per_s[,direction_deg] (heights above ground), a University of Wyoming
    /// TEXT:LIST sounding (the page or its table, knots or m/s) or TEXT:CSV answer, an
    /// SPC/SHARPpy %RAW% sounding or an IGRA 2 file of one sounding (heights above sea level,
    /// measured from --ground-altitude-m when given, else from the sounding's surface, which
    /// becomes the ground altitude). Linear between levels, the end speeds beyond them.
    #[arg(long, value_name = "FILE")]
    pub wind_profile: Option<PathBuf>,
    /// The format of --wind-profile (default: detected from its content).
    #[arg(
        long,
        value_name = "FORMAT",
        value_parser = clap::builder::PossibleValuesParser::new(WindFormat::NAMES)
            .try_map(|name| name.parse::<WindFormat>())
    )]
    pub wind_format: Option<WindFormat>,
    /// A lifting body (kite-balloon, streamlined aerostat) instead of the sphere: a CSV of its
    /// coefficients against the angle of attack, alpha_deg,lift_coefficient,
    /// moment_coefficient[,drag_coefficient] (forces on V^(2/3), moments on V about the centre
    /// of volume; no drag column: the sphere's drag law). The diameter is then the
    /// equivalent-sphere diameter (6V/π)^(1/3). README "Beyond the sphere".
    #[arg(long, value_name = "FILE")]
    pub body: Option<PathBuf>,
}

impl DesignArgs {
    /// The numeric flags after `cmd`'s, in the table's order.
    fn numeric_flags(cmd: clap::Command) -> clap::Command {
        PARAMETERS.iter().fold(cmd, |cmd, p| {
            cmd.arg(
                clap::Arg::new(p.keyword)
                    .long(p.keyword.replace('_', "-"))
                    .value_name(p.value_name)
                    .help(p.help())
                    .allow_hyphen_values(true)
                    .value_parser(clap::value_parser!(f64)),
            )
        })
    }

    fn read_numbers(&mut self, m: &clap::ArgMatches) {
        for (i, p) in PARAMETERS.iter().enumerate() {
            if let Ok(Some(&v)) = m.try_get_one::<f64>(p.keyword) {
                self.numbers.retain(|(j, _)| *j != i);
                self.numbers.push((i, v));
            }
        }
    }

    /// The value given the numeric flag of `keyword`, if any.
    pub fn number(&self, keyword: &str) -> Option<f64> {
        self.numbers
            .iter()
            .find(|(i, _)| PARAMETERS[*i].keyword == keyword)
            .map(|(_, v)| *v)
    }

    /// The configuration: defaults, then the file, then the flags.
    pub fn config(&self) -> anyhow::Result<Config> {
        Ok(self.overrides().resolve()?)
    }

    /// The flags as the library's [`Overrides`].
    pub fn overrides(&self) -> Overrides {
        let f = &self.files;
        let mut o = Overrides {
            config_file: f.config.clone(),
            model: f.model.map(|m| match m {
                ModelArg::Hatasim => ModelProfile::Hatasim,
                ModelArg::Paper => ModelProfile::Paper,
            }),
            wind_profile: f.wind_profile.clone(),
            wind_format: f.wind_format,
            body: f.body.clone(),
            ..Overrides::default()
        };
        for &(i, v) in &self.numbers {
            // every keyword of the table is an override's
            let _ = o.set(PARAMETERS[i].keyword, v);
        }
        o
    }

    /// The configuration of a command that answers from the database, which sweeps the
    /// diameter: `--diameter-m` means nothing there and is refused, pointing to `--d-m`.
    pub fn swept_config(&self, command: &str) -> anyhow::Result<Config> {
        self.overrides().check_swept(command, Names::Flags)?;
        self.config()
    }
}

impl FromArgMatches for DesignArgs {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut design = Self {
            files: DesignFiles::from_arg_matches(m)?,
            numbers: Vec::new(),
        };
        design.read_numbers(m);
        Ok(design)
    }

    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        self.files.update_from_arg_matches(m)?;
        self.read_numbers(m);
        Ok(())
    }
}

impl Args for DesignArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        Self::numeric_flags(DesignFiles::augment_args(cmd))
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::numeric_flags(DesignFiles::augment_args_for_update(cmd))
    }
}

/// The database grid and output (shared by `build` and the commands that build on demand).
#[derive(Debug, Args, Clone)]
pub struct GridArgs {
    /// Smallest diameter [m] (default: the smallest that flies, rounded up to the step: 2.63
    /// for Table 1).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub d_min_m: Option<f64>,
    /// Largest diameter [m].
    #[arg(
        long,
        value_name = "M",
        default_value_t = 10.0,
        allow_hyphen_values = true
    )]
    pub d_max_m: f64,
    /// Diameter step [m].
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.01,
        allow_hyphen_values = true
    )]
    pub d_step_m: f64,
    /// Samples of the normalised length u = L/L_max(D) in [0, 1] per diameter.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 101
    )]
    pub length_samples: usize,
}

/// Metric flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum MetricArg {
    /// Euclidean distance in metres.
    Euclidean,
    /// Each quantity relative to its target.
    Relative,
}

/// The stress, safety-factor, diameter and length limits (`query`, `batch`, `design`,
/// `design-batch`, `plot design`): the library's [`Limits`].
#[derive(Debug, Clone, Args)]
pub struct LimitArgs {
    /// Largest tether stress [Pa].
    #[arg(long, value_name = "PA", allow_hyphen_values = true)]
    pub max_stress_pa: Option<f64>,
    /// Smallest safety factor [-].
    #[arg(long, value_name = "SF", allow_hyphen_values = true)]
    pub min_safety_factor: Option<f64>,
    /// Largest balloon diameter [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_diameter_m: Option<f64>,
    /// Largest released tether length [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_length_m: Option<f64>,
}

impl LimitArgs {
    /// The library's limits.
    pub fn limits(&self) -> Limits {
        Limits {
            max_stress_pa: self.max_stress_pa,
            min_safety_factor: self.min_safety_factor,
            max_diameter_m: self.max_diameter_m,
            max_length_m: self.max_length_m,
        }
    }
}

/// Limits shared by `query` and `batch` (batch rows may override them).
#[derive(Debug, Args, Clone)]
pub struct ConstraintArgs {
    /// The limits.
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Distance measure for the nearest design.
    #[arg(long, value_enum, default_value = "euclidean")]
    pub metric: MetricArg,
}

/// The database shared by `query` and `batch`.
#[derive(Debug, Args, Clone)]
pub struct DbArgs {
    /// Database file or directory of shards (the default one is built if missing).
    #[arg(long, value_name = "PATH", default_value = "data/design.parquet")]
    pub db: PathBuf,
    /// Rebuild the database with this query's parameters first.
    #[arg(long)]
    pub rebuild: bool,
}

impl ConstraintArgs {
    /// The library's constraints and metric.
    pub fn resolve(&self) -> (Limits, Metric) {
        (
            self.limits.limits(),
            match self.metric {
                MetricArg::Euclidean => Metric::Euclidean,
                MetricArg::Relative => Metric::Relative,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The design flags are the library's design keywords, in order ([`Overrides::keywords`],
    /// which the Python API takes), and each numeric one sets its parameter.
    #[test]
    fn the_design_flags_are_the_library_keywords() {
        let cmd = DesignArgs::augment_args(clap::Command::new("design"));
        let ids: Vec<String> = cmd
            .get_arguments()
            .map(|a| a.get_id().as_str().to_owned())
            .collect();
        assert_eq!(ids, Overrides::keywords().collect::<Vec<_>>());
        for p in PARAMETERS {
            let m = DesignArgs::augment_args(clap::Command::new("design"))
                .try_get_matches_from(["design", &p.flag(), "-0.5"])
                .unwrap();
            let o = DesignArgs::from_arg_matches(&m).unwrap().overrides();
            assert_eq!(o.number(p.keyword), Some(-0.5), "{}", p.keyword);
            assert_eq!(o.numbers().count(), 1);
        }
    }
}

/// The requirements of a design, as `climate` checks them and `design` meets them (the
/// query's are [`ConstraintArgs`]).
#[derive(Debug, Args, Clone)]
pub struct DesignConstraintArgs {
    /// Lowest allowed altitude [m above ground], at every wind.
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub min_altitude_m: Option<f64>,
    /// Highest allowed altitude [m above ground].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_altitude_m: Option<f64>,
    /// Smallest allowed drift [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub min_drift_m: Option<f64>,
    /// Largest allowed drift [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_drift_m: Option<f64>,
    /// The cleared box, west edge: the balloon east of the anchor by at least this, at every
    /// wind [m] (negative: west of the anchor).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub min_east_m: Option<f64>,
    /// The cleared box, east edge: the balloon at most this east of the anchor [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_east_m: Option<f64>,
    /// The cleared box, south edge: the balloon north of the anchor by at least this [m]
    /// (negative: south of the anchor).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub min_north_m: Option<f64>,
    /// The cleared box, north edge: the balloon at most this north of the anchor [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_north_m: Option<f64>,
    /// The limits.
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Accept a design whose tether grounds (L > L_max) at some wind of the range (or in
    /// some profile).
    #[arg(long)]
    pub allow_grounded: bool,
}

impl DesignConstraintArgs {
    /// The library's requirements over [a, b], minimising `objective`.
    pub fn resolve(&self, a: f64, b: f64, objective: Objective) -> Requirements {
        Requirements {
            wind_min_m_per_s: a,
            wind_max_m_per_s: b,
            min_altitude_m: self.min_altitude_m,
            max_altitude_m: self.max_altitude_m,
            min_drift_m: self.min_drift_m,
            max_drift_m: self.max_drift_m,
            limits: self.limits.limits(),
            place: Place {
                min_east_m: self.min_east_m,
                max_east_m: self.max_east_m,
                min_north_m: self.min_north_m,
                max_north_m: self.max_north_m,
            },
            allow_grounded: self.allow_grounded,
            objective,
        }
    }
}

/// A set of measured profiles and the filters that select from it.
#[derive(Debug, Args, Clone, Default)]
pub struct ProfileSetArgs {
    /// A site's measured profiles: a folder of sounding files (any format --wind-profile
    /// reads), an IGRA 2 station file, or a long table (CSV or Parquet: profile_id, height_m,
    /// speed_m_per_s[, direction_deg][, weight][, time]).
    #[arg(long, value_name = "SOURCE")]
    pub profiles: Option<PathBuf>,
    /// Keep profiles from this day on (UTC).
    #[arg(long, value_name = "YYYY-MM-DD", requires = "profiles")]
    pub from: Option<String>,
    /// Keep profiles up to this day (inclusive).
    #[arg(long, value_name = "YYYY-MM-DD", requires = "profiles")]
    pub to: Option<String>,
    /// Keep profiles at these hours (UTC), e.g. 0,12.
    #[arg(long, value_name = "H,H", requires = "profiles")]
    pub hours: Option<String>,
    /// Keep profiles in these months, e.g. 6-8 or 12,1,2.
    #[arg(long, value_name = "M-M", requires = "profiles")]
    pub months: Option<String>,
    /// NOAA's IGRA 2 station list (igra2-station-list.txt): each station's elevation is the
    /// ground of its soundings (unless --ground-altitude-m gives one).
    #[arg(long, value_name = "FILE", requires = "profiles")]
    pub stations: Option<PathBuf>,
}

impl ProfileSetArgs {
    /// The set, checked (None without --profiles).
    pub fn set(&self) -> aerostat::Result<Option<ProfileSet>> {
        let Some(path) = &self.profiles else {
            return Ok(None);
        };
        let filters = Filters::parse(
            self.from.as_deref(),
            self.to.as_deref(),
            self.hours.as_deref(),
            self.months.as_deref(),
            ["--from", "--to", "--hours", "--months"],
        )?;
        Ok(Some(
            ProfileSet::open(path, filters)?.with_stations(self.stations.as_deref())?,
        ))
    }
}

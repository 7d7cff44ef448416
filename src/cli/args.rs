//! Command-line arguments ("low" args: parse and validate only). Every dimensional flag
//! carries its SI unit in its name.

use clap::builder::TypedValueParser as _;
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;

use aerostat::config::{Config, ModelProfile, Overrides, WindFormat};
use aerostat::query::{Constraints, Metric};
use aerostat::Method;

/// Design tethered spherical helium balloons (Ni et al. 2025 quasi-static model).
#[derive(Debug, Parser)]
#[command(name = "aerostat", version, about, long_about = None)]
pub struct Cli {
    /// What to compute.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The ascent as tether is paid out: path, maximum altitude, tensions.
    ///
    /// Example: aerostat ascent --diameter-m 6 --wind-speed-m-per-s 4 --out path.csv
    Ascent(AscentArgs),
    /// The equilibrium at one released tether length: altitude, drift, tether nodes.
    ///
    /// Example: aerostat profile --length-m 1000 --json
    Profile(ProfileArgs),
    /// Cross-check one length with the segment, continuous and finite-element models.
    ///
    /// Example: aerostat verify --length-m 1000 --elements 40 --json
    Verify(VerifyArgs),
    /// Build the design database: a parallel sweep over diameter × tether length into Parquet.
    ///
    /// Example: aerostat build --d-max-m 10 --out data/design.parquet --threads 2
    Build(BuildArgs),
    /// Inverse design: give two of drift, altitude, diameter, length; get the other two.
    ///
    /// Example: aerostat query --x-m 4000 --h-m 4000
    Query(QueryArgs),
    /// Inverse design for every row of a CSV target list.
    ///
    /// Example: aerostat batch queries/paper.csv -o results.csv
    Batch(BatchArgs),
    /// One design (D, L) across a range of wind speeds: altitude, drift, tension, grounding.
    ///
    /// Example: aerostat envelope --d-m 8.4164 --l-m 6027.86 --wind-m-per-s 1:8
    Envelope(super::envelope::EnvelopeArgs),
    /// Robust inverse design: the smallest balloon (or shortest tether) meeting every
    /// requirement at every wind speed of a range.
    ///
    /// Example: aerostat design --wind-m-per-s 2:5 --min-altitude-m 3000 --max-stress-pa 90e6
    Design(super::design::DesignCommandArgs),
    /// Robust designs for every row of a CSV of requirement sets.
    ///
    /// Example: aerostat design-batch queries/robust.csv -o robust-results.csv
    DesignBatch(super::design::DesignBatchArgs),
    /// SQL over the design database (table `design`) and result files (needs the `polars`
    /// feature: cargo install --path . --features polars).
    ///
    /// Example: aerostat sql "SELECT * FROM design WHERE altitude_m > 3000 ORDER BY diameter_m LIMIT 5"
    Sql(super::sql::SqlArgs),
    /// Figures (SVG or PNG by the extension of --out).
    #[command(subcommand)]
    Plot(PlotCommand),
    /// The commands over HTTP on this machine: GET /api/COMMAND?flag=value answers with the
    /// command's --json document.
    ///
    /// Example: aerostat serve --port 8787   (then: curl 'http://127.0.0.1:8787/api/profile?length_m=1000')
    Serve(super::serve::ServeArgs),
    /// Print the resolved parameters as TOML (a starting point for --config).
    Config(DesignArgs),
}

/// `aerostat plot …`.
#[derive(Debug, Subcommand)]
pub enum PlotCommand {
    /// Drift and altitude against L, tension along the tether, ascent path coloured by stress.
    Ascent(PlotAscentArgs),
    /// Filled maps of X(D, L) and H(D, L) with isolines and the L_max(D) boundary.
    Map(PlotMapArgs),
    /// The X = X* and H = H* isolines in the (D, L) plane and the answer.
    Query(PlotQueryArgs),
    /// Segment, continuous and finite-element tether shapes overlaid.
    Verify(PlotVerifyArgs),
    /// One design across wind speeds: altitude, drift, tension, and the tether at four speeds.
    Envelope(super::plot::PlotEnvelopeArgs),
    /// A robust design in the (D, L) plane: each requirement's boundary at its worst wind, the
    /// feasible region, the answer.
    Design(super::plot::PlotDesignArgs),
}

/// `aerostat plot ascent`.
#[derive(Debug, Args)]
pub struct PlotAscentArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "ascent.svg")]
    pub out: PathBuf,
    /// Released lengths whose tether is drawn, comma-separated, "max" for L_max.
    #[arg(
        long,
        value_name = "M,…",
        allow_hyphen_values = true,
        default_value = "1000,max"
    )]
    pub lengths_m: String,
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
}

/// `aerostat plot map`.
#[derive(Debug, Args)]
pub struct PlotMapArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "map.png")]
    pub out: PathBuf,
    /// Database.
    #[command(flatten)]
    pub db: DbArgs,
    /// The design parameters (must match the database's).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// `aerostat plot query`.
#[derive(Debug, Args)]
pub struct PlotQueryArgs {
    /// Target drift X [m].
    #[arg(long = "x-m", value_name = "M", allow_hyphen_values = true)]
    pub x_m: f64,
    /// Target altitude H [m].
    #[arg(long = "h-m", value_name = "M", allow_hyphen_values = true)]
    pub h_m: f64,
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "query.svg")]
    pub out: PathBuf,
    /// Database.
    #[command(flatten)]
    pub db: DbArgs,
    /// The design parameters (must match the database's).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// `aerostat plot verify`.
#[derive(Debug, Args)]
pub struct PlotVerifyArgs {
    /// Released length [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub length_m: f64,
    /// Finite elements.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 40
    )]
    pub elements: usize,
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "verify.svg")]
    pub out: PathBuf,
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
}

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

/// The design: a TOML file and flags that override it.
#[derive(Debug, Args, Clone)]
pub struct DesignArgs {
    /// TOML file with any of [balloon], [tether], [wind], [site], [numerics], [model].
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Model profile [default: hatasim, or the config's].
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
    /// Balloon diameter D [m] (Table 1: 5).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub diameter_m: Option<f64>,
    /// Envelope mass [kg] (Table 1: 5).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub envelope_mass_kg: Option<f64>,
    /// Payload mass [kg] (Table 1: 5).
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    pub payload_mass_kg: Option<f64>,
    /// Tether diameter d [m] (Table 1: 0.006).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub tether_diameter_m: Option<f64>,
    /// Tether density [kg/m³] (Table 1: 970).
    #[arg(long, value_name = "KG_PER_M3", allow_hyphen_values = true)]
    pub tether_density_kg_per_m3: Option<f64>,
    /// Tether Young's modulus [Pa] (Table 1: 95e9).
    #[arg(long, value_name = "PA", allow_hyphen_values = true)]
    pub elastic_modulus_pa: Option<f64>,
    /// Tether failure strength for the safety factor [Pa] (1.06e9).
    #[arg(long, value_name = "PA", allow_hyphen_values = true)]
    pub failure_strength_pa: Option<f64>,
    /// Reference wind speed v_ref [m/s] (Table 1: 3).
    #[arg(long, value_name = "M_PER_S", allow_hyphen_values = true)]
    pub wind_speed_m_per_s: Option<f64>,
    /// Reference height of the wind [m above ground] (Table 1: 10).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub reference_height_m: Option<f64>,
    /// Wind shear exponent α [-] (Table 1: 0.2).
    #[arg(long, value_name = "ALPHA", allow_hyphen_values = true)]
    pub shear_exponent: Option<f64>,
    /// A measured wind profile, replacing the power law: a CSV with columns
    /// height_m,speed_m_per_s[,direction_deg] (heights above ground), a University of Wyoming
    /// TEXT:LIST sounding (the page or its table) or an SPC/SHARPpy %RAW% sounding (heights
    /// above sea level, knots: converted; the station elevation becomes the ground altitude).
    /// Linear between levels, the end speeds beyond them.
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
    /// Ground altitude above sea level [m] (Table 1: 0).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub ground_altitude_m: Option<f64>,
    /// Segment length K of the segment method [m] (Table 1: 0.1).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub segment_length_m: Option<f64>,
    /// Initial altitude step of the stepped ascent [m] (Table 1: 1).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub initial_step_m: Option<f64>,
    /// Step factor after an infeasible altitude [-] (Table 1: 0.01).
    #[arg(long, value_name = "FACTOR", allow_hyphen_values = true)]
    pub step_factor: Option<f64>,
    /// Smallest altitude step of the stepped ascent [m] (0.01).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub min_step_m: Option<f64>,
    /// Ground threshold ε of the segment stop rule [m] (Table 1: 0.001).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub ground_tolerance_m: Option<f64>,
    /// Relative tolerance of the ODE integrator [-] (1e-8).
    #[arg(long, value_name = "RTOL", allow_hyphen_values = true)]
    pub ode_relative_tolerance: Option<f64>,
    /// Interpolation tolerance of the continuous ascent path [m] (0.05).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub path_tolerance_m: Option<f64>,
}

impl DesignArgs {
    /// The configuration: defaults, then the file, then the flags.
    pub fn config(&self) -> anyhow::Result<Config> {
        Ok(self.overrides().resolve()?)
    }

    /// The flags as the library's [`Overrides`].
    pub fn overrides(&self) -> Overrides {
        Overrides {
            config_file: self.config.clone(),
            model: self.model.map(|m| match m {
                ModelArg::Hatasim => ModelProfile::Hatasim,
                ModelArg::Paper => ModelProfile::Paper,
            }),
            diameter_m: self.diameter_m,
            envelope_mass_kg: self.envelope_mass_kg,
            payload_mass_kg: self.payload_mass_kg,
            tether_diameter_m: self.tether_diameter_m,
            tether_density_kg_per_m3: self.tether_density_kg_per_m3,
            elastic_modulus_pa: self.elastic_modulus_pa,
            failure_strength_pa: self.failure_strength_pa,
            wind_speed_m_per_s: self.wind_speed_m_per_s,
            reference_height_m: self.reference_height_m,
            shear_exponent: self.shear_exponent,
            wind_profile: self.wind_profile.clone(),
            wind_format: self.wind_format,
            ground_altitude_m: self.ground_altitude_m,
            segment_length_m: self.segment_length_m,
            initial_step_m: self.initial_step_m,
            step_factor: self.step_factor,
            min_step_m: self.min_step_m,
            ground_tolerance_m: self.ground_tolerance_m,
            ode_relative_tolerance: self.ode_relative_tolerance,
            path_tolerance_m: self.path_tolerance_m,
        }
    }

    /// The configuration of a command that answers from the database, which sweeps the
    /// diameter: `--diameter-m` means nothing there and is refused, pointing to `--d-m`.
    pub fn swept_config(&self, command: &str) -> anyhow::Result<Config> {
        if let Some(d) = self.diameter_m {
            anyhow::bail!(
                "--diameter-m = {d} does not apply to `aerostat {command}`: the database sweeps the diameter; give it to the question as --d-m {d}"
            );
        }
        self.config()
    }
}

/// `aerostat ascent`.
#[derive(Debug, Args)]
pub struct AscentArgs {
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Tether solver.
    #[arg(long, value_enum, default_value = "continuous")]
    pub method: MethodArg,
    /// Write the path as CSV to this file.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print {"summary": …, "path": […]} as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `aerostat profile`.
#[derive(Debug, Args)]
pub struct ProfileArgs {
    /// Released (unstretched) tether length L [m], within [0, L_max].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub length_m: f64,
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Tether solver.
    #[arg(long, value_enum, default_value = "continuous")]
    pub method: MethodArg,
    /// HATASIM compatibility: take the stepped-ascent step whose length is nearest instead of
    /// solving for the exact length (segments only).
    #[arg(long)]
    pub nearest_step: bool,
    /// Node spacing of the continuous method's node table [m] (segments: every segment).
    #[arg(
        long,
        value_name = "M",
        allow_hyphen_values = true,
        default_value_t = 1.0
    )]
    pub node_spacing_m: f64,
    /// Write the node table as CSV to this file.
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print {"summary": …, "nodes": […]} as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// `aerostat verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Released (unstretched) tether length L [m], within (0, L_max].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub length_m: f64,
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
    /// Finite elements (equal unstretched lengths), 1–2000.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 40
    )]
    pub elements: usize,
    /// Start the FE Newton iteration from the vertical hanging tether instead of the continuous
    /// solution (slower; the same equilibrium).
    #[arg(long)]
    pub vertical_start: bool,
    /// Print {"methods": {...}, "max_shape_gap_m": …, "max_tension_gap_percent": …} as JSON.
    #[arg(long)]
    pub json: bool,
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

/// `aerostat build`.
#[derive(Debug, Args)]
pub struct BuildArgs {
    /// The design (everything but the diameter, which the grid sweeps).
    #[command(flatten)]
    pub design: DesignArgs,
    /// The grid.
    #[command(flatten)]
    pub grid: GridArgs,
    /// Output Parquet file (a shard defaults to data/design.shard-I-of-N.parquet).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Build only shard I of N (interleaved blocks of 8 diameters), e.g. 2/8.
    #[arg(long, value_name = "I/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub threads: Option<usize>,
    /// A wind axis: the reference wind speeds [m/s] to build at, A:B (--wind-samples evenly
    /// spaced) or a list 1,2,5,8 — every (D, L) row at each (column wind_speed_m_per_s).
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub wind_m_per_s: Option<String>,
    /// Speeds of an A:B wind axis.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 8
    )]
    pub wind_samples: usize,
}

/// Metric flag.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum MetricArg {
    /// Euclidean distance in metres.
    Euclidean,
    /// Each quantity relative to its target.
    Relative,
}

/// Constraints shared by `query` and `batch` (batch rows may override them).
#[derive(Debug, Args, Clone)]
pub struct ConstraintArgs {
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
    pub fn resolve(&self) -> (Constraints, Metric) {
        (
            Constraints {
                max_stress_pa: self.max_stress_pa,
                min_safety_factor: self.min_safety_factor,
                max_diameter_m: self.max_diameter_m,
                max_length_m: self.max_length_m,
            },
            match self.metric {
                MetricArg::Euclidean => Metric::Euclidean,
                MetricArg::Relative => Metric::Relative,
            },
        )
    }
}

/// `aerostat query`.
#[derive(Debug, Args)]
pub struct QueryArgs {
    /// Target drift X [m].
    #[arg(long = "x-m", value_name = "M", allow_hyphen_values = true)]
    pub x_m: Option<f64>,
    /// Target altitude H [m above ground].
    #[arg(long = "h-m", value_name = "M", allow_hyphen_values = true)]
    pub h_m: Option<f64>,
    /// Given balloon diameter D [m].
    #[arg(long = "d-m", value_name = "M", allow_hyphen_values = true)]
    pub d_m: Option<f64>,
    /// Given released tether length L [m].
    #[arg(long = "l-m", value_name = "M", allow_hyphen_values = true)]
    pub l_m: Option<f64>,
    /// Constraints.
    #[command(flatten)]
    pub constraints: ConstraintArgs,
    /// Database.
    #[command(flatten)]
    pub db: DbArgs,
    /// The design parameters (must match the database's).
    #[command(flatten)]
    pub design: DesignArgs,
    /// Print {"status", "solutions": [...], "target"} as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `aerostat batch`.
#[derive(Debug, Args)]
pub struct BatchArgs {
    /// CSV with a header: id (optional), drift_m, altitude_m, diameter_m, tether_length_m (two
    /// non-empty per row), optional max_stress_pa, min_safety_factor, max_diameter_m,
    /// max_length_m.
    pub targets: PathBuf,
    /// Output: .csv, .parquet or .json (default: CSV on stdout).
    #[arg(long, short = 'o', value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Print the results as a JSON array on stdout.
    #[arg(long)]
    pub json: bool,
    /// Continue an interrupted batch: keep the complete rows of FILE.csv.partial (checked to be
    /// this target list's first rows, made with the same inputs) and answer only the rest.
    #[arg(long)]
    pub resume: bool,
    /// Constraints for rows that give none.
    #[command(flatten)]
    pub constraints: ConstraintArgs,
    /// Database.
    #[command(flatten)]
    pub db: DbArgs,
    /// The design parameters (must match the database's).
    #[command(flatten)]
    pub design: DesignArgs,
}

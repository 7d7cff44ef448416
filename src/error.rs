//! The library's error type: every variant names the input, its value and the valid range.

use thiserror::Error;

/// Everything that can go wrong in the library. Messages name the field, its value and unit,
/// and what would be valid, so that the CLI can print them unchanged.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A parameter outside its valid range (negative, zero, NaN, infinite, …).
    #[error("{}", invalid_text(field, *value, expected))]
    InvalidParameter {
        /// Dotted name of the field, e.g. `balloon.diameter_m`.
        field: String,
        /// The offending value.
        value: f64,
        /// The valid range in words, e.g. `finite and > 0`.
        expected: String,
    },
    /// An altitude outside the troposphere (the only layer of the ISA model used here).
    #[error("altitude {altitude_m:.1} m above sea level is outside the troposphere model: must be within [{min_m}, {max_m}] m")]
    AltitudeOutOfRange {
        /// The altitude asked for [m above sea level].
        altitude_m: f64,
        /// Lowest accepted [m above sea level].
        min_m: f64,
        /// Highest accepted [m above sea level].
        max_m: f64,
    },
    /// The balloon cannot lift itself at the ground.
    #[error("net lift {net_lift_n:.1} N at ground: balloon.diameter_m = {} is too small, D must be ≥ {min_diameter_m:.2} m for {mass_kg} kg of envelope and payload", number(*diameter_m))]
    BalloonTooSmall {
        /// Net lift at the ground, buoyancy minus weight [N].
        net_lift_n: f64,
        /// The diameter asked for [m].
        diameter_m: f64,
        /// The smallest diameter with positive net lift at the ground [m].
        min_diameter_m: f64,
        /// Envelope plus payload mass [kg].
        mass_kg: f64,
    },
    /// The tether is too heavy (or dragged too hard) for the balloon to rise one step.
    #[error("tether too heavy to leave the ground: net lift {net_lift_n:.1} N at ground carries {:.3} m of tether weighing {weight_per_length_n_per_m:.4} N/m (tether.diameter_m and tether.density_kg_per_m3), less than one altitude step (numerics.initial_step_m = {} m); use a lighter tether or a larger balloon", net_lift_n / weight_per_length_n_per_m, number(*step_m))]
    TetherTooHeavy {
        /// Net lift at the ground [N].
        net_lift_n: f64,
        /// The altitude step the balloon cannot make [m].
        step_m: f64,
        /// Tether weight per unstretched metre [N/m].
        weight_per_length_n_per_m: f64,
    },
    /// A released tether length beyond what the balloon can carry.
    #[error("tether_length_m = {} is beyond reach: L_max for this balloon is {max_length_m:.1} m (valid range [0, {max_length_m:.1}] m)", number(*length_m))]
    LengthBeyondMax {
        /// The length asked for [m].
        length_m: f64,
        /// The largest released length with an equilibrium [m].
        max_length_m: f64,
    },
    /// A lifting body with no statically stable trim within its table's angles.
    #[error("no_stable_trim: the body (body.alpha_deg, body.moment_coefficient) has no statically stable trim in a wind of {wind_speed_m_per_s:.3} m/s at {altitude_m:.2} m above ground: its pitching moment about the confluence point has no zero with dM/dα < 0 within the table's angles [{alpha_min_deg}, {alpha_max_deg}]° (the table is not extrapolated)")]
    NoStableTrim {
        /// Wind speed at the balloon [m/s].
        wind_speed_m_per_s: f64,
        /// Centre height [m above ground].
        altitude_m: f64,
        /// The table's first angle [deg].
        alpha_min_deg: f64,
        /// The table's last angle [deg].
        alpha_max_deg: f64,
    },
    /// A numerical method failed to converge; `what` says which and why.
    #[error("{what} did not converge: {detail}")]
    NoConvergence {
        /// The method or problem that failed.
        what: String,
        /// Residuals, iteration counts or the solver's own message.
        detail: String,
    },
    /// A valid question that no design answers: nothing within the constraints.
    #[error("no feasible design: {reason}")]
    NoFeasibleDesign {
        /// Which constraints nothing meets, and what to relax.
        reason: String,
    },
    /// A configuration file that cannot be read or parsed (the reader's or parser's error
    /// kept as the source).
    #[error("config: {0}")]
    Config(String, #[source] Option<Cause>),
    /// A file that cannot be read or written (the I/O, CSV or Parquet error kept as the
    /// source).
    #[error("{0}")]
    Io(String, #[source] Option<Cause>),
    /// A question that is not well posed as a whole (not two of the four targets given); the
    /// message names what was given.
    #[error("{0}")]
    InvalidQuestion(String),
    /// A design database that is missing, corrupt, or does not match the question (the
    /// Parquet or Arrow reader's error kept as the source).
    #[error("database {0}")]
    Database(String, #[source] Option<Cause>),
    /// A design database built with other parameters than the question's: the question's
    /// fault, not the file's (the message names each parameter that differs).
    #[error("database {0}")]
    DatabaseMismatch(String),
    /// A SQL statement that does not parse or run over the registered tables (feature
    /// `polars`, [`crate::explore`]); the message is polars' own, which quotes the offending part.
    #[error("sql: {0}")]
    Sql(String),
    /// Work stopped on request (an interrupt) before it finished; nothing was written.
    #[error("cancelled: {0}")]
    Cancelled(String),
}

/// How a front end spells the fields a message names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Names {
    /// Command-line flags: `--node-spacing-m`, `--method segments`.
    Flags,
    /// Python keywords: `node_spacing_m`, `method="segments"`.
    Keywords,
}

impl Names {
    /// The field `snake_name` (`node_spacing_m`) as this front end writes it.
    pub fn field(self, snake_name: &str) -> String {
        match self {
            Names::Flags => format!("--{}", snake_name.replace('_', "-")),
            Names::Keywords => snake_name.to_owned(),
        }
    }

    /// A target of an inverse design (`drift_m`, `altitude_m`, `diameter_m`,
    /// `tether_length_m`) as this front end writes it: the command line's `--x-m`, `--h-m`,
    /// `--d-m`, `--l-m`.
    pub fn target(self, snake_name: &str) -> String {
        match (self, snake_name) {
            (Names::Flags, "drift_m") => "--x-m".into(),
            (Names::Flags, "altitude_m") => "--h-m".into(),
            (Names::Flags, "diameter_m") => "--d-m".into(),
            (Names::Flags, "tether_length_m") => "--l-m".into(),
            _ => self.field(snake_name),
        }
    }

    /// The field `snake_name` set to the choice `value` (`--method segments`,
    /// `method="segments"`).
    pub fn choice(self, snake_name: &str, value: &str) -> String {
        match self {
            Names::Flags => format!("{} {value}", self.field(snake_name)),
            Names::Keywords => format!("{snake_name}=\"{value}\""),
        }
    }
}

impl Error {
    /// The bare status of a row that failed with this error: `no_stable_trim` for a body
    /// without a stable trim, otherwise the message.
    pub fn status(&self) -> String {
        match self {
            Error::NoStableTrim { .. } => "no_stable_trim".into(),
            other => other.to_string(),
        }
    }

    /// The message as a sentence of its own, for a reason beside other text (a profile's
    /// skip reason): a config error's without its `config: ` prefix.
    pub fn reason(&self) -> String {
        match self {
            Error::Config(message, _) => message.clone(),
            other => other.to_string(),
        }
    }

    /// [`Error::Io`] with `message` (which names the file and says what went wrong).
    pub fn io(message: impl Into<String>) -> Self {
        Error::Io(message.into(), None)
    }

    /// [`Error::Io`] with `message`, which already quotes `cause`, kept as the source.
    pub fn io_from(
        message: impl Into<String>,
        cause: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Error::Io(message.into(), Some(Cause::new(cause)))
    }

    /// [`Error::Config`] with `message`.
    pub fn config(message: impl Into<String>) -> Self {
        Error::Config(message.into(), None)
    }

    /// [`Error::Config`] with `message`, which already quotes `cause`, kept as the source.
    pub fn config_from(
        message: impl Into<String>,
        cause: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Error::Config(message.into(), Some(Cause::new(cause)))
    }

    /// [`Error::Database`] with `message`.
    pub fn database(message: impl Into<String>) -> Self {
        Error::Database(message.into(), None)
    }

    /// [`Error::Database`] with `message`, which already quotes `cause`, kept as the source.
    pub fn database_from(
        message: impl Into<String>,
        cause: impl std::error::Error + Send + Sync + 'static,
    ) -> Self {
        Error::Database(message.into(), Some(Cause::new(cause)))
    }
}

/// The error underneath one of the library's (an I/O, CSV, Parquet, Arrow or TOML error),
/// kept so that a program can look at it ([`std::error::Error::source`]: the next source is
/// the original error itself, to downcast). The library's message already quotes it, so a
/// printer of the whole chain skips a cause its message ends with (as the CLI's does).
#[derive(Debug, Clone)]
pub struct Cause(std::sync::Arc<dyn std::error::Error + Send + Sync>);

impl Cause {
    /// Keep `e`.
    pub fn new(e: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self(std::sync::Arc::new(e))
    }
}

impl std::fmt::Display for Cause {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for Cause {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.0)
    }
}

/// Two causes are equal when they read the same (errors have no equality of their own).
impl PartialEq for Cause {
    fn eq(&self, other: &Self) -> bool {
        self.0.to_string() == other.0.to_string()
    }
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, Error>;

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive(field: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            field: field.to_owned(),
            value,
            expected: "finite and > 0".to_owned(),
        })
    }
}

/// The message of [`Error::InvalidParameter`]: `field = value is invalid: must be …`, or, for
/// a field that quotes the offending text itself (`shard "3/2"`, a cell that is not a number,
/// whose value is NaN as a stand-in), `field is invalid: must be …`.
fn invalid_text(field: &str, value: f64, expected: &str) -> String {
    if value.is_nan() && field.ends_with('"') {
        format!("{field} is invalid: must be {expected}")
    } else {
        format!("{field} = {} is invalid: must be {expected}", number(value))
    }
}

/// `v` as a user would write it: plainly (`4000`, `0.25`), or in exponent form when that is
/// shorter (`5e-324`, `1e300`, where plain digits would run to hundreds of characters).
pub fn number(v: f64) -> String {
    let plain = v.to_string();
    let exponent = format!("{v:e}");
    if exponent.len() + 3 < plain.len() {
        exponent
    } else {
        plain
    }
}

/// Check that `value` is finite and not negative.
pub(crate) fn non_negative(field: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            field: field.to_owned(),
            value,
            expected: "finite and ≥ 0".to_owned(),
        })
    }
}

/// Check that `value` is finite and within `[lo, hi]`.
pub(crate) fn within(field: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            field: field.to_owned(),
            value,
            expected: format!("finite and within [{}, {}]", number(lo), number(hi)),
        })
    }
}

/// Check that `value` is finite and within `(lo, hi]`.
pub(crate) fn within_open(field: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if value.is_finite() && value > lo && value <= hi {
        Ok(())
    } else {
        Err(Error::InvalidParameter {
            field: field.to_owned(),
            value,
            expected: format!("finite and within ({}, {}]", number(lo), number(hi)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quoted_field_does_not_print_its_stand_in_nan() {
        let quoted = Error::InvalidParameter {
            field: "shard \"3/2\"".into(),
            value: f64::NAN,
            expected: "I/N".into(),
        };
        assert_eq!(quoted.to_string(), "shard \"3/2\" is invalid: must be I/N");
        let given = Error::InvalidParameter {
            field: "balloon.diameter_m".into(),
            value: f64::NAN,
            expected: "finite and > 0".into(),
        };
        assert_eq!(
            given.to_string(),
            "balloon.diameter_m = NaN is invalid: must be finite and > 0"
        );
    }

    #[test]
    fn a_kept_cause_is_the_original_error_one_source_down() {
        use std::error::Error as _;
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
        let e = Error::io_from(format!("data/x.csv: cannot read: {io}"), io);
        assert_eq!(e.to_string(), "data/x.csv: cannot read: no such file");
        let cause = e.source().expect("a source");
        assert_eq!(cause.to_string(), "no such file");
        let original = cause.source().expect("the original error");
        let kind = original.downcast_ref::<std::io::Error>().map(|e| e.kind());
        assert_eq!(kind, Some(std::io::ErrorKind::NotFound));
        // clones compare equal, and a message alone has no source
        assert_eq!(e.clone(), e);
        assert!(Error::io("x").source().is_none());
    }
}

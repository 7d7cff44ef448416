//! The requests about one design: its ascent, its equilibrium at one length, the three tether
//! models at one length, and its state across wind speeds.

use crate::ascent::{self, Lookup, ProfileDoc};
use crate::config::{Config, Overrides, WindSpec};
use crate::envelope::{self, EnvelopeDoc};
use crate::error::{number, Error, Result};
use crate::fem::{FemOptions, Start};
use crate::model::Model;
use crate::tether::Method;
use crate::verify::{self, Comparison};

use super::Names;

/// An answer and the configuration it was computed with (the reports and CSV outputs record
/// the configuration).
#[derive(Debug, Clone)]
pub struct Answered<T> {
    /// The resolved design.
    pub config: Config,
    /// What the request asked for.
    pub answer: T,
}

/// `aerostat ascent`: the ascent path as tether is paid out and the maximum altitude.
#[derive(Debug, Clone)]
pub struct Ascent {
    /// The design.
    pub design: Overrides,
    /// Tether method.
    pub method: Method,
}

impl Ascent {
    /// The ascent ([`ascent::ascent`]).
    ///
    /// # Errors
    /// The design's errors (a bad parameter, a balloon that cannot lift itself) or a solver
    /// failure.
    pub fn answer(&self) -> Result<Answered<ascent::Ascent>> {
        let config = self.design.resolve()?;
        let model = Model::new(&config)?;
        let answer = ascent::ascent(&model, self.method)?;
        Ok(Answered { config, answer })
    }
}

/// `aerostat profile`: the equilibrium at one released length, with the tether's nodes.
#[derive(Debug, Clone)]
pub struct Profile {
    /// The design.
    pub design: Overrides,
    /// Released tether length L [m].
    pub length_m: f64,
    /// Tether method.
    pub method: Method,
    /// The segment method's nearest whole step instead of the exact length.
    pub lookup: Lookup,
    /// Spacing of the recorded nodes along the tether [m].
    pub node_spacing_m: f64,
}

impl Profile {
    /// Most nodes a profile records.
    pub const MAX_NODES: f64 = 1e6;

    /// The request, checked: the nearest step only for the segment method, the node spacing
    /// finite, > 0 and at most [`Profile::MAX_NODES`] nodes along the length.
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] naming the field as `names` spells it.
    pub fn new(
        design: Overrides,
        length_m: f64,
        method: Method,
        nearest_step: bool,
        node_spacing_m: f64,
        names: Names,
    ) -> Result<Self> {
        if nearest_step && method != Method::Segments {
            return Err(Error::InvalidQuestion(format!(
                "{} applies to {} only (the continuous method solves for the exact length)",
                names.field("nearest_step"),
                names.choice("method", "segments")
            )));
        }
        let fewest_m = length_m / Self::MAX_NODES;
        if !(node_spacing_m.is_finite() && node_spacing_m > 0.0 && node_spacing_m >= fewest_m) {
            return Err(Error::InvalidQuestion(format!(
                "{} = {} is invalid: must be finite, > 0 and ≥ {} m (at most 1000000 nodes \
                 along {} = {} m)",
                names.field("node_spacing_m"),
                number(node_spacing_m),
                number(fewest_m),
                names.field("length_m"),
                number(length_m)
            )));
        }
        let lookup = if nearest_step {
            Lookup::NearestStep
        } else {
            Lookup::Root
        };
        Ok(Self {
            design,
            length_m,
            method,
            lookup,
            node_spacing_m,
        })
    }

    /// The equilibrium ([`ascent::profile`]) and its document.
    ///
    /// # Errors
    /// The design's errors, a length beyond L_max, or a solver failure.
    pub fn answer(&self) -> Result<Answered<ProfileDoc>> {
        let config = self.design.resolve()?;
        let model = Model::new(&config)?;
        let s = ascent::profile(
            &model,
            self.method,
            self.length_m,
            self.lookup,
            self.node_spacing_m,
        )?;
        let answer = ProfileDoc::new(&config, &model, self.method, &s);
        Ok(Answered { config, answer })
    }
}

/// `aerostat verify`: one released length with the segment, continuous and finite-element
/// models (paper §4).
#[derive(Debug, Clone)]
pub struct Verify {
    /// The design.
    pub design: Overrides,
    /// Released tether length L [m].
    pub length_m: f64,
    /// Finite elements along the tether.
    pub elements: usize,
    /// Start the elements from the vertical line instead of the continuous solution.
    pub vertical_start: bool,
}

impl Verify {
    /// The comparison ([`verify::compare`]).
    ///
    /// # Errors
    /// The design's errors, a bad element count or length, or a solver failure.
    pub fn answer(&self) -> Result<Answered<Comparison>> {
        let config = self.design.resolve()?;
        let model = Model::new(&config)?;
        let options = FemOptions {
            elements: self.elements,
            start: if self.vertical_start {
                Start::Vertical
            } else {
                Start::Continuous
            },
            ..Default::default()
        };
        let answer = verify::compare(&model, self.length_m, &options)?;
        Ok(Answered { config, answer })
    }
}

/// `aerostat envelope`: one design (D, L) across wind speeds, grounded beyond L_max.
#[derive(Debug, Clone)]
pub struct Envelope {
    /// The design.
    pub design: Overrides,
    /// The diameter D [m] when given apart from the design (`--d-m`).
    pub diameter_m: Option<f64>,
    /// Released tether length L [m].
    pub length_m: f64,
    /// The wind speeds.
    pub winds: WindSpec,
    /// Speeds of a range `A:B`.
    pub samples: usize,
}

/// An envelope and its document.
#[derive(Debug, Clone)]
pub struct EnvelopeAnswer {
    /// The resolved design.
    pub config: Config,
    /// The state at every speed.
    pub envelope: envelope::Envelope,
    /// What `aerostat envelope --json` prints.
    pub doc: EnvelopeDoc,
}

impl Envelope {
    /// The request, checked: the diameter given once.
    ///
    /// # Errors
    /// [`Error::InvalidQuestion`] for a diameter given both apart and in the design.
    pub fn new(
        design: Overrides,
        diameter_m: Option<f64>,
        length_m: f64,
        winds: WindSpec,
        samples: usize,
        names: Names,
    ) -> Result<Self> {
        if let (Some(a), Some(b)) = (diameter_m, design.number("diameter_m")) {
            return Err(Error::InvalidQuestion(format!(
                "{} = {a} and {} = {b}: give the diameter once",
                names.field("d_m"),
                names.field("diameter_m")
            )));
        }
        Ok(Self {
            design,
            diameter_m,
            length_m,
            winds,
            samples,
        })
    }

    /// The design's configuration, with the diameter given apart.
    ///
    /// # Errors
    /// The design's errors.
    pub fn config(&self) -> Result<Config> {
        let config = self.design.resolve()?;
        Ok(match self.diameter_m {
            Some(d) => {
                let c = config.with_diameter_m(d);
                c.validate()?;
                c
            }
            None => config,
        })
    }

    /// The envelope ([`envelope::envelope`]): at least one speed solved.
    ///
    /// # Errors
    /// The design's errors, bad speeds, or no speed solved ([`Error::NoConvergence`] naming
    /// the speeds as given).
    pub fn answer(&self) -> Result<EnvelopeAnswer> {
        let config = self.config()?;
        let speeds = self.winds.speeds(self.samples)?;
        let e = envelope::envelope(&config, self.length_m, &speeds, 0.0)?;
        e.check_solved().map_err(|err| match err {
            Error::NoConvergence { what, detail } => Error::NoConvergence {
                what: format!("{}: {what}", self.winds.as_given()),
                detail,
            },
            other => other,
        })?;
        let doc = EnvelopeDoc::of(&config, &e);
        Ok(EnvelopeAnswer {
            config,
            envelope: e,
            doc,
        })
    }
}

/// `aerostat plot trim`: a lifting body's trim against the wind at the balloon, at one height,
/// and its pitching moment against α at four speeds.
#[derive(Debug, Clone)]
pub struct Trim {
    /// The design (a lifting body's).
    pub design: Overrides,
    /// Height of the balloon centre whose air is used [m above ground].
    pub height_m: f64,
    /// The largest wind speed at the balloon [m/s].
    pub max_wind_m_per_s: f64,
    /// How the front end names the height (a refusal names it).
    height_field: String,
}

/// The trims of a [`Trim`] request.
#[derive(Debug, Clone)]
pub struct TrimSweep {
    /// The wind speeds at the balloon [m/s], 0 to the largest, and the trim at each (None: no
    /// stable trim).
    pub trims: Vec<(f64, Option<crate::body::Trim>)>,
    /// The angles of attack the table covers [deg].
    pub alpha_range_deg: (f64, f64),
    /// At a quarter, half, three quarters and all of the largest speed: the pitching moment
    /// about the confluence point against α.
    pub moments: Vec<MomentCurve>,
}

/// A body's pitching moment against α at one wind speed.
#[derive(Debug, Clone)]
pub struct MomentCurve {
    /// Wind speed at the balloon [m/s].
    pub wind_speed_m_per_s: f64,
    /// (α [deg], moment about the confluence point, nose up [N m]).
    pub points: Vec<(f64, f64)>,
    /// The trim at this speed (None: no stable trim).
    pub trim: Option<crate::body::Trim>,
}

impl Trim {
    /// Speeds of the trim curve, 0 to the largest.
    const SPEEDS: usize = 200;
    /// Angles of each moment curve.
    const ANGLES: usize = 400;

    /// The request, checked.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a speed outside [0.1, 100] m/s or a negative height.
    pub fn new(
        design: Overrides,
        height_m: f64,
        max_wind_m_per_s: f64,
        names: Names,
    ) -> Result<Self> {
        crate::error::within(
            &names.field("max_wind_m_per_s"),
            max_wind_m_per_s,
            0.1,
            100.0,
        )?;
        let height_field = names.field("height_m");
        crate::error::within(
            &height_field,
            height_m,
            0.0,
            crate::units::TROPOPAUSE_ALTITUDE_M - crate::units::LOWEST_GROUND_ALTITUDE_M,
        )?;
        Ok(Self {
            design,
            height_m,
            max_wind_m_per_s,
            height_field,
        })
    }

    /// The trims and moments ([`crate::body::Body::trim`]).
    ///
    /// # Errors
    /// The design's errors, a design without a lifting body, a height above the atmosphere.
    pub fn answer(&self) -> Result<Answered<TrimSweep>> {
        let config = self.design.resolve()?;
        let body = &config.body;
        if !body.is_table() {
            return Err(Error::InvalidQuestion(
                "a trim needs a lifting body: its coefficient table (--body, Python's body) or \
                 a [body] table in the configuration"
                    .into(),
            ));
        }
        let top = crate::units::TROPOPAUSE_ALTITUDE_M - config.site.ground_altitude_m;
        crate::error::within(&self.height_field, self.height_m, 0.0, top)?;
        let model = Model::new(&config)?;
        let (lo, hi) = body.alpha_range_deg();
        let trims = (0..=Self::SPEEDS)
            .map(|k| {
                let v = self.max_wind_m_per_s * k as f64 / Self::SPEEDS as f64;
                let input = model.trim_input(self.height_m, v)?;
                Ok((v, body.trim(&input).ok()))
            })
            .collect::<Result<_>>()?;
        let moments = [0.25, 0.5, 0.75, 1.0]
            .iter()
            .map(|f| {
                let v = f * self.max_wind_m_per_s;
                let input = model.trim_input(self.height_m, v)?;
                let points = (0..=Self::ANGLES)
                    .filter_map(|k| {
                        let alpha = lo + (hi - lo) * k as f64 / Self::ANGLES as f64;
                        body.moment_n_m(&input, alpha).map(|m| (alpha, m))
                    })
                    .collect();
                Ok(MomentCurve {
                    wind_speed_m_per_s: v,
                    points,
                    trim: body.trim(&input).ok(),
                })
            })
            .collect::<Result<_>>()?;
        let answer = TrimSweep {
            trims,
            alpha_range_deg: (lo, hi),
            moments,
        };
        Ok(Answered { config, answer })
    }
}

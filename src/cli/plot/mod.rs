//! `aerostat plot`: the paper's figures as SVG or PNG (by the file extension): the ascent
//! (Fig 8), the design maps (Fig 9), a query's isolines and answer (Fig 14), and the three
//! tether models overlaid (§4). Text uses DejaVu Sans embedded from the `dejavu` crate, so no
//! system font is needed.

use anyhow::{anyhow, bail, Result};
use clap::{Args, Subcommand};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

use super::flags::{DbArgs, DesignArgs};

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
    /// A design's climate: the balloon's place in every profile of a set (plan view, with the
    /// cleared box) and histograms of altitude and drift.
    Climate(super::plot::PlotClimateArgs),
    /// The wind rose of a set of profiles at one height.
    Windrose(super::plot::PlotWindroseArgs),
    /// A lifting body's trim (α, lift, drag) against the wind at the balloon, and its
    /// pitching moment at four speeds with the trim marked.
    Trim(super::plot::PlotTrimArgs),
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

const FONT: &str = "sans-serif";

fn register_font() -> Result<()> {
    static ONCE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *ONCE.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        bail!("the embedded font could not be loaded")
    }
}

/// Draw with an SVG or PNG backend by `path`'s extension, into a temporary sibling renamed
/// into place.
macro_rules! render {
    ($path:expr, $size:expr, |$root:ident| $body:expr) => {{
        $crate::cli::plot::register_font()?;
        let path: &std::path::Path = $path;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        aerostat::output::write_atomically_at(path, |tmp| {
            let draw = || -> Result<()> {
                match ext.as_str() {
                    "svg" => {
                        let $root = SVGBackend::new(tmp, $size).into_drawing_area();
                        $root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
                        $body?;
                        $root.present().map_err(|e| anyhow::anyhow!("{e:?}"))
                    }
                    "png" => {
                        let $root = BitMapBackend::new(tmp, $size).into_drawing_area();
                        $root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e:?}"))?;
                        $body?;
                        $root.present().map_err(|e| anyhow::anyhow!("{e:?}"))
                    }
                    other => Err(anyhow::anyhow!(
                        "unknown image type \"{other}\" (use .svg or .png)"
                    )),
                }
            };
            draw().map_err(|e| crate::cli::message(&e))
        })
    }};
}

mod ascent;
mod climate;
mod map;
mod trim;
mod verify;
mod wind;

pub use ascent::ascent;
pub use climate::{climate, windrose, PlotClimateArgs, PlotWindroseArgs};
pub use map::{map, map_doc, query};
pub use trim::{trim, PlotTrimArgs};
pub use verify::verify;
pub use wind::{design, envelope, PlotDesignArgs, PlotEnvelopeArgs};

/// Draw the figure of `p`: its kind, its file and the command's exit code (`plot query`: 1 when
/// only a nearest design answers, as `aerostat query`).
pub fn draw(p: PlotCommand) -> Result<(&'static str, std::path::PathBuf, u8)> {
    let (kind, out, drawn) = match p {
        PlotCommand::Ascent(a) => ("ascent", a.out.clone(), ascent(a)),
        PlotCommand::Map(a) => ("map", a.out.clone(), map(a)),
        PlotCommand::Query(a) => ("query", a.out.clone(), query(a)),
        PlotCommand::Verify(a) => ("verify", a.out.clone(), verify(a)),
        PlotCommand::Envelope(a) => ("envelope", a.out.clone(), envelope(a)),
        PlotCommand::Design(a) => ("design", a.out.clone(), design(a)),
        PlotCommand::Climate(a) => ("climate", a.out.clone(), climate(a)),
        PlotCommand::Windrose(a) => ("windrose", a.out.clone(), windrose(a)),
        PlotCommand::Trim(a) => ("trim", a.out.clone(), trim(a)),
    };
    Ok((kind, out, drawn?))
}

fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing failed: {e:?}")
}

fn check_out(path: &Path) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if ext != "svg" && ext != "png" {
        bail!(
            "--out {}: unknown image type \"{ext}\" (use .svg or .png)",
            path.display()
        );
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        if !dir.is_dir() {
            bail!(
                "--out {}: no such directory {}",
                path.display(),
                dir.display()
            );
        }
    }
    Ok(())
}

/// Viridis-like colour for t ∈ [0, 1].
fn colour(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * (STOPS.len() - 1) as f64;
    let k = (t.floor() as usize).min(STOPS.len() - 2);
    let w = t - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * w).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn style(size: u32) -> TextStyle<'static> {
    (FONT, size).into_font().into()
}

/// Margin, caption size and y-label width of a panel.
struct Frame {
    margin: u32,
    caption_size: u32,
    y_label_area: u32,
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A captioned chart on `area` with f64 axes over the ranges and labelled axes: the layout
/// every panel shares.
fn chart<'a, DB: DrawingBackend + 'a, S: AsRef<str>>(
    area: &'a DrawingArea<DB, Shift>,
    frame: Frame,
    caption: S,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &str,
    y_desc: &str,
) -> Result<Chart<'a, DB>> {
    let (x, y) = (drawable(x, x_desc)?, drawable(y, y_desc)?);
    let mut c = ChartBuilder::on(area)
        .margin(frame.margin)
        .caption(caption.as_ref(), style(frame.caption_size))
        .x_label_area_size(45)
        .y_label_area_size(frame.y_label_area)
        .build_cartesian_2d(x, y)
        .map_err(err)?;
    c.configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(style(14))
        .axis_desc_style(style(15))
        .draw()
        .map_err(err)?;
    Ok(c)
}

/// `r` if a figure can be drawn over it: finite ends and a finite width (plotters' tick search
/// never ends on an infinite range; a sum of huge weights could give one).
fn drawable(r: std::ops::Range<f64>, axis: &str) -> Result<std::ops::Range<f64>> {
    let ok = r.start.is_finite() && r.end.is_finite() && (r.end - r.start).is_finite();
    if ok {
        Ok(r)
    } else {
        bail!(
            "cannot draw the figure: its axis \"{axis}\" would run from {} to {} (a finite, \
             non-empty range is needed)",
            aerostat::error::number(r.start),
            aerostat::error::number(r.end)
        )
    }
}

/// The series legend of `c` in a framed box at `position`.
fn legend<'a, DB: DrawingBackend + 'a>(
    c: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> Result<()> {
    c.configure_series_labels()
        .position(position)
        .border_style(BLACK)
        .background_style(WHITE)
        .label_font(style(14))
        .draw()
        .map_err(err)
}

/// A vertical colour bar in `area` from `lo` to `hi` with a label.
fn colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    label: &str,
) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .margin_top(40)
        .x_label_area_size(10)
        .y_label_area_size(60)
        .caption(label, style(16))
        .build_cartesian_2d(0.0..1.0, drawable(lo..hi, label)?)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .label_style(style(14))
        .draw()
        .map_err(err)?;
    let n = 100;
    chart
        .draw_series((0..n).map(|k| {
            let (a, b) = (
                lo + (hi - lo) * k as f64 / n as f64,
                lo + (hi - lo) * (k + 1) as f64 / n as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                colour(k as f64 / (n - 1) as f64).filled(),
            )
        }))
        .map_err(err)?;
    Ok(())
}

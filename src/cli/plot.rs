//! `aerostat plot`: the paper's figures as SVG or PNG (by the file extension): the ascent
//! (Fig 8), the design maps (Fig 9), a query's isolines and answer (Fig 14), and the three
//! tether models overlaid (§4). Text uses DejaVu Sans embedded from the `dejavu` crate, so no
//! system font is needed.

use anyhow::{anyhow, bail, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

use aerostat::ascent::{self, Lookup};
use aerostat::design::Column;
use aerostat::query::{Engine, Polyline, Query, Status, Target};
use aerostat::store::DesignTable;
use aerostat::tether::Node;
use aerostat::{Method, Model};

use super::args::{PlotAscentArgs, PlotMapArgs, PlotQueryArgs, PlotVerifyArgs};
use super::database;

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
        register_font()?;
        let path: &Path = $path;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        aerostat::store::write_atomically_at(path, |tmp| {
            let draw = || -> Result<()> {
                match ext.as_str() {
                    "svg" => {
                        let $root = SVGBackend::new(tmp, $size).into_drawing_area();
                        $root.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
                        $body?;
                        $root.present().map_err(|e| anyhow!("{e:?}"))
                    }
                    "png" => {
                        let $root = BitMapBackend::new(tmp, $size).into_drawing_area();
                        $root.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
                        $body?;
                        $root.present().map_err(|e| anyhow!("{e:?}"))
                    }
                    other => Err(anyhow!("unknown image type \"{other}\" (use .svg or .png)")),
                }
            };
            draw().map_err(|e| format!("{e:#}"))
        })
    }};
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
        .build_cartesian_2d(0.0..1.0, lo..hi)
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

fn parse_lengths(text: &str, l_max: f64) -> Result<Vec<f64>> {
    text.split(',')
        .map(|t| match t.trim() {
            "max" => Ok(l_max),
            v => {
                let l: f64 = v
                    .parse()
                    .map_err(|_| anyhow!("--lengths-m: \"{v}\" is not a number or \"max\""))?;
                if !(l > 0.0 && l <= l_max) {
                    bail!("--lengths-m: {l} is outside (0, L_max = {l_max:.1}] m");
                }
                Ok(l)
            }
        })
        .collect()
}

pub fn ascent(a: PlotAscentArgs) -> Result<u8> {
    check_out(&a.out)?;
    let config = a.design.config()?;
    let model = Model::new(&config)?;
    let result = ascent::ascent(&model, Method::Continuous)?;
    let l_max = result.summary.max_length_m;
    let lengths = parse_lengths(&a.lengths_m, l_max)?;
    let profiles: Vec<(f64, Vec<Node>)> = lengths
        .iter()
        .map(|&l| {
            ascent::profile(
                &model,
                Method::Continuous,
                l,
                Lookup::Root,
                (l / 400.0).max(0.5),
            )
            .map(|s| (l, s.nodes))
        })
        .collect::<aerostat::Result<_>>()?;
    let stress_mpa = |n: &Node| model.stress_pa(n.tension_n) / 1e6;
    let (s_lo, s_hi) = profiles
        .iter()
        .flat_map(|(_, ns)| ns.iter().map(stress_mpa))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let path = &result.path;
    let top = path
        .iter()
        .fold(1.0f64, |m, p| m.max(p.altitude_m).max(p.drift_m));
    render!(&a.out, (1650, 560), |root| {
        let title = format!(
            "Ascent of a D = {} m balloon (v_ref = {} m/s, model {})",
            config.balloon.diameter_m, config.wind.reference_speed_m_per_s, result.summary.model
        );
        let root = root.titled(&title, style(22)).map_err(err)?;
        let panels = root.split_evenly((1, 3));
        // (a) X and H against L
        let mut c = chart(
            &panels[0],
            Frame {
                margin: 15,
                caption_size: 18,
                y_label_area: 60,
            },
            "(a) drift and altitude",
            0.0..l_max * 1.02,
            0.0..top * 1.05,
            "released tether length L [m]",
            "[m]",
        )?;
        c.draw_series(LineSeries::new(
            path.iter().map(|p| (p.tether_length_m, p.altitude_m)),
            BLUE.stroke_width(2),
        ))
        .map_err(err)?
        .label("altitude H")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        c.draw_series(LineSeries::new(
            path.iter().map(|p| (p.tether_length_m, p.drift_m)),
            RED.stroke_width(2),
        ))
        .map_err(err)?
        .label("drift X")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(2)));
        legend(&mut c, SeriesLabelPosition::UpperLeft)?;
        // (b) tension along the tether
        let t_hi = profiles
            .iter()
            .flat_map(|(_, ns)| ns.iter().map(|n| n.tension_n))
            .fold(0.0, f64::max);
        let mut c = chart(
            &panels[1],
            Frame {
                margin: 15,
                caption_size: 18,
                y_label_area: 60,
            },
            "(b) tension along the tether",
            0.0..l_max * 1.02,
            0.0..t_hi * 1.1,
            "unstretched length from the anchor [m]",
            "tension [N]",
        )?;
        for (k, (l, nodes)) in profiles.iter().enumerate() {
            let col = Palette99::pick(k).to_rgba();
            c.draw_series(LineSeries::new(
                nodes.iter().map(|n| (l - n.arc_length_m, n.tension_n)),
                col.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!("L = {l:.1} m"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], col.stroke_width(2)));
        }
        legend(&mut c, SeriesLabelPosition::LowerRight)?;
        // (c) path and tether profiles coloured by stress
        let (left, bar) = panels[2].split_horizontally(panels[2].dim_in_pixel().0 - 110);
        let mut c = chart(
            &left,
            Frame {
                margin: 15,
                caption_size: 18,
                y_label_area: 60,
            },
            "(c) ascent path and tether stress",
            0.0..top * 1.05,
            0.0..top * 1.05,
            "drift X [m]",
            "altitude H [m]",
        )?;
        c.draw_series(LineSeries::new(
            path.iter().map(|p| (p.drift_m, p.altitude_m)),
            BLACK.stroke_width(2),
        ))
        .map_err(err)?;
        for (_, nodes) in &profiles {
            c.draw_series(nodes.windows(2).map(|w| {
                let t = (0.5 * (stress_mpa(&w[0]) + stress_mpa(&w[1])) - s_lo)
                    / (s_hi - s_lo).max(1e-12);
                PathElement::new(
                    [
                        (w[0].drift_m, w[0].altitude_m),
                        (w[1].drift_m, w[1].altitude_m),
                    ],
                    colour(t).stroke_width(3),
                )
            }))
            .map_err(err)?;
        }
        colour_bar(&bar, s_lo, s_hi, "stress [MPa]")
    })?;
    println!("aerostat plot ascent → {}", a.out.display());
    Ok(0)
}

/// (D, u) → (D, L) with L_max(D) interpolated between grid diameters.
fn to_dl(table: &DesignTable, p: (f64, f64)) -> (f64, f64) {
    let d = &table.diameters;
    let step = table.meta.grid.d_step_m;
    let x = ((p.0 - d[0]) / step).clamp(0.0, (d.len() - 1) as f64);
    let i = (x.floor() as usize).min(d.len().saturating_sub(2));
    let w = x - i as f64;
    let lmax = if d.len() > 1 {
        table.max_length_m(i) * (1.0 - w) + table.max_length_m(i + 1) * w
    } else {
        table.max_length_m(0)
    };
    (p.0, p.1 * lmax)
}

/// Moving average over 7 points for display: marching squares interpolates linearly inside
/// each grid cell, which draws as a cell-sized zig-zag once u is mapped to L.
fn smooth(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let n = points.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(3), (k + 4).min(n));
            let w = (b - a) as f64;
            let (sx, sy) = points[a..b]
                .iter()
                .fold((0.0, 0.0), |(x, y), p| (x + p.0, y + p.1));
            if k == 0 || k == n - 1 {
                points[k]
            } else {
                (sx / w, sy / w)
            }
        })
        .collect()
}

fn nice_levels(hi: f64, count: usize) -> Vec<f64> {
    let raw = hi / count as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(raw);
    (1..)
        .map(|k| k as f64 * step)
        .take_while(|v| *v < hi)
        .collect()
}

/// One filled map of `column` over (D, L) with labelled isolines and the L_max boundary.
fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    table: &DesignTable,
    engine: &Engine,
    column: Column,
    title: &str,
) -> Result<()> {
    let [v] = table.columns([column])?;
    let (nd, nu) = (table.diameters.len(), table.n_u());
    let hi = v
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    let l_top = (0..nd)
        .map(|i| table.max_length_m(i))
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    let (plot, bar) = area.split_horizontally(area.dim_in_pixel().0 - 110);
    let (d0, d1) = (table.diameters[0], table.diameters[nd - 1]);
    let mut c = chart(
        &plot,
        Frame {
            margin: 15,
            caption_size: 18,
            y_label_area: 70,
        },
        title,
        d0..d1,
        0.0..l_top * 1.03,
        "balloon diameter D [m]",
        "released tether length L [m]",
    )?;
    // cells, subsampled to at most ~180 × 60 quads
    let (si, sj) = (nd.div_ceil(180).max(1), nu.div_ceil(60).max(1));
    let mut quads = Vec::new();
    let mut i = 0;
    while i + 1 < nd {
        let i2 = (i + si).min(nd - 1);
        let mut j = 0;
        while j + 1 < nu {
            let j2 = (j + sj).min(nu - 1);
            // the bottom row reaches a little below L = 0, so no pixel row is left uncovered
            let at = |a: usize, b: usize| {
                (
                    table.diameters[a],
                    if b == 0 {
                        -0.01 * l_top
                    } else {
                        table.tether_length_m[a * nu + b]
                    },
                )
            };
            let mean = 0.25 * (v[i * nu + j] + v[i2 * nu + j] + v[i * nu + j2] + v[i2 * nu + j2]);
            if mean.is_finite() {
                quads.push(Polygon::new(
                    vec![at(i, j), at(i2, j), at(i2, j2), at(i, j2)],
                    colour(mean / hi).filled(),
                ));
            }
            j = j2;
        }
        i = i2;
    }
    c.draw_series(quads).map_err(err)?;
    for level in nice_levels(hi, 8) {
        for line in engine.isolines(column, level)? {
            let pts = smooth(&line.iter().map(|p| to_dl(table, *p)).collect::<Vec<_>>());
            c.draw_series(LineSeries::new(pts.iter().copied(), WHITE.stroke_width(1)))
                .map_err(err)?;
            if pts.len() > 4 {
                let m = pts[pts.len() / 2];
                c.draw_series(std::iter::once(Text::new(
                    format!("{level:.0}"),
                    m,
                    style(13).color(&WHITE),
                )))
                .map_err(err)?;
            }
        }
    }
    c.draw_series(LineSeries::new(
        (0..nd).map(|i| (table.diameters[i], table.max_length_m(i))),
        BLACK.stroke_width(2),
    ))
    .map_err(err)?
    .label("L_max(D)")
    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    legend(&mut c, SeriesLabelPosition::UpperLeft)?;
    colour_bar(&bar, 0.0, hi, "[m]")
}

pub fn map(a: PlotMapArgs) -> Result<u8> {
    check_out(&a.out)?;
    let config = a.design.swept_config("plot map")?;
    let table = database::open(&config, &a.db.db, a.db.rebuild)?;
    let engine = Engine::new(&table, &config)?;
    render!(&a.out, (1600, 620), |root| {
        let root = root
            .titled(
                &format!(
                    "Design maps (v_ref = {} m/s, {} kg, model {})",
                    config.wind.reference_speed_m_per_s,
                    config.balloon_mass_kg(),
                    config.model.profile.name()
                ),
                style(22),
            )
            .map_err(err)?;
        let panels = root.split_evenly((1, 2));
        draw_map(
            &panels[0],
            &table,
            &engine,
            Column::DriftM,
            "(a) drift X(D, L) [m]",
        )?;
        draw_map(
            &panels[1],
            &table,
            &engine,
            Column::AltitudeM,
            "(b) altitude H(D, L) [m]",
        )
    })?;
    println!("aerostat plot map → {}", a.out.display());
    Ok(0)
}

pub fn query(a: PlotQueryArgs) -> Result<u8> {
    check_out(&a.out)?;
    let config = a.design.swept_config("plot query")?;
    let q = Query {
        target: Target {
            drift_m: Some(a.x_m),
            altitude_m: Some(a.h_m),
            ..Default::default()
        },
        ..Default::default()
    };
    q.validate()?;
    let table = database::open(&config, &a.db.db, a.db.rebuild)?;
    let engine = Engine::new(&table, &config)?;
    let answer = engine.answer(&q)?;
    let lines = |column: Column, level: f64| -> Result<Vec<Vec<(f64, f64)>>> {
        Ok(engine
            .isolines(column, level)?
            .into_iter()
            .map(|l: Polyline| smooth(&l.iter().map(|p| to_dl(&table, *p)).collect::<Vec<_>>()))
            .collect())
    };
    let (xl, hl) = (
        lines(Column::DriftM, a.x_m)?,
        lines(Column::AltitudeM, a.h_m)?,
    );
    let nd = table.diameters.len();
    let l_top = (0..nd)
        .map(|i| table.max_length_m(i))
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max);
    render!(&a.out, (900, 700), |root| {
        let status = match answer.status {
            Status::Exact => "exact design",
            Status::Nearest => "no exact design: nearest feasible",
        };
        let mut c = chart(
            &root,
            Frame {
                margin: 20,
                caption_size: 20,
                y_label_area: 70,
            },
            format!("Inverse design X = {} m, H = {} m ({status})", a.x_m, a.h_m),
            table.diameters[0]..table.diameters[nd - 1],
            0.0..l_top * 1.03,
            "balloon diameter D [m]",
            "released tether length L [m]",
        )?;
        c.draw_series(LineSeries::new(
            (0..nd).map(|i| (table.diameters[i], table.max_length_m(i))),
            BLACK.stroke_width(2),
        ))
        .map_err(err)?
        .label("L_max(D): feasible below")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        for (k, l) in xl.iter().enumerate() {
            let s = c
                .draw_series(LineSeries::new(l.iter().copied(), RED.stroke_width(2)))
                .map_err(err)?;
            if k == 0 {
                s.label(format!("X = {} m", a.x_m))
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(2)));
            }
        }
        for (k, l) in hl.iter().enumerate() {
            let s = c
                .draw_series(LineSeries::new(l.iter().copied(), BLUE.stroke_width(2)))
                .map_err(err)?;
            if k == 0 {
                s.label(format!("H = {} m", a.h_m))
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE.stroke_width(2)));
            }
        }
        for s in &answer.solutions {
            let p = (s.diameter_m, s.tether_length_m);
            c.draw_series(std::iter::once(Circle::new(p, 7, GREEN.filled())))
                .map_err(err)?;
            let text = format!(
                "D {:.3} m, L {:.0} m → X {:.0} m, H {:.0} m",
                s.diameter_m, s.tether_length_m, s.drift_m, s.altitude_m
            );
            let span = table.diameters[nd - 1] - table.diameters[0];
            c.draw_series(std::iter::once(Text::new(
                text,
                (p.0 - 0.45 * span, p.1 + 0.05 * l_top),
                style(15).color(&GREEN.mix(0.9)),
            )))
            .map_err(err)?;
        }
        legend(&mut c, SeriesLabelPosition::UpperLeft)?;
        Ok::<(), anyhow::Error>(())
    })?;
    println!("aerostat plot query → {}", a.out.display());
    Ok(match answer.status {
        Status::Exact => 0,
        Status::Nearest => 1,
    })
}

pub fn verify(a: PlotVerifyArgs) -> Result<u8> {
    check_out(&a.out)?;
    let config = a.design.config()?;
    let model = Model::new(&config)?;
    let options = aerostat::fem::FemOptions {
        elements: a.elements,
        ..Default::default()
    };
    let c = aerostat::verify::compare(&model, a.length_m, &options)?;
    let all = [&c.segments.nodes, &c.continuous.nodes, &c.fem.nodes];
    let top = all
        .iter()
        .flat_map(|ns| ns.iter().map(|n| n.altitude_m.max(n.drift_m)))
        .fold(1.0, f64::max);
    render!(&a.out, (900, 760), |root| {
        let g = &c.verification;
        let mut ch = chart(
            &root,
            Frame {
                margin: 20,
                caption_size: 19,
                y_label_area: 70,
            },
            format!(
                "Tether at L = {} m: largest gaps {:.3} m in shape, {:.4} % in tension",
                a.length_m, g.max_shape_gap_m, g.max_tension_gap_percent
            ),
            0.0..top * 1.05,
            0.0..top * 1.05,
            "drift from the anchor [m]",
            "altitude [m]",
        )?;
        let stride = (c.segments.nodes.len() / 2000).max(1);
        ch.draw_series(LineSeries::new(
            c.segments
                .nodes
                .iter()
                .step_by(stride)
                .map(|n| (n.drift_m, n.altitude_m)),
            RED.stroke_width(5),
        ))
        .map_err(err)?
        .label("segments (K = 0.1 m)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(5)));
        ch.draw_series(LineSeries::new(
            c.continuous.nodes.iter().map(|n| (n.drift_m, n.altitude_m)),
            BLUE.stroke_width(2),
        ))
        .map_err(err)?
        .label("continuous (ODE)")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        let per = options.samples_per_element;
        ch.draw_series(
            c.fem
                .nodes
                .iter()
                .step_by(per)
                .map(|n| Circle::new((n.drift_m, n.altitude_m), 4, BLACK.filled())),
        )
        .map_err(err)?
        .label(format!(
            "finite elements ({} catenary elements, nodes)",
            c.fem.elements
        ))
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
        legend(&mut ch, SeriesLabelPosition::UpperLeft)?;
        Ok::<(), anyhow::Error>(())
    })?;
    println!("aerostat plot verify → {}", a.out.display());
    Ok(0)
}

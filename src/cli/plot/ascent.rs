//! `aerostat plot ascent`: drift and altitude against L, tension along the tether, and the
//! ascent path with the tether coloured by stress.

use anyhow::{anyhow, bail, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

use aerostat::ascent::{self, Lookup, PathPoint};
use aerostat::tether::Node;
use aerostat::{Method, Model};

use super::{chart, check_out, colour, colour_bar, err, legend, style, Frame, PlotAscentArgs};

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
    let answered = aerostat::request::Ascent {
        design: a.design.overrides(),
        method: Method::Continuous,
    }
    .answer()?;
    let (config, result) = (answered.config, answered.answer);
    let model = Model::new(&config)?;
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
    let path = &result.path;
    let top = path
        .iter()
        .fold(1.0f64, |m, p| m.max(p.altitude_m).max(p.drift_m));
    let turns = model.tether_wind.turns();
    let size = if turns { (2200, 560) } else { (1650, 560) };
    render!(&a.out, size, |root| {
        let title = format!(
            "Ascent of a D = {} m balloon (v_ref = {} m/s, model {})",
            config.balloon.diameter_m, config.wind.reference_speed_m_per_s, result.summary.model
        );
        let root = root.titled(&title, style(22)).map_err(err)?;
        let panels = root.split_evenly((1, if turns { 4 } else { 3 }));
        drift_and_altitude(&panels[0], path, l_max, top)?;
        tension(&panels[1], &profiles, l_max)?;
        stress(&panels[2], path, &profiles, top, &stress_mpa)?;
        if turns {
            plan(
                &panels[3],
                &model,
                path,
                &profiles,
                result.summary.max_altitude_m,
            )?;
        }
        anyhow::Ok(())
    })?;
    Ok(0)
}

/// (a) X and H against L.
fn drift_and_altitude<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    path: &[PathPoint],
    l_max: f64,
    top: f64,
) -> Result<()> {
    let mut c = chart(
        area,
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
    Ok(())
}

/// (b) Tension along the tether at each profile's length.
fn tension<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    profiles: &[(f64, Vec<Node>)],
    l_max: f64,
) -> Result<()> {
    let t_hi = profiles
        .iter()
        .flat_map(|(_, ns)| ns.iter().map(|n| n.tension_n))
        .fold(0.0, f64::max);
    let mut c = chart(
        area,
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
    Ok(())
}

/// (c) The ascent path and the tether profiles coloured by stress.
fn stress<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    path: &[PathPoint],
    profiles: &[(f64, Vec<Node>)],
    top: f64,
    stress_mpa: &dyn Fn(&Node) -> f64,
) -> Result<()> {
    let (s_lo, s_hi) = profiles
        .iter()
        .flat_map(|(_, ns)| ns.iter().map(stress_mpa))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let (left, bar) = area.split_horizontally(area.dim_in_pixel().0 - 110);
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
    for (_, nodes) in profiles {
        c.draw_series(nodes.windows(2).map(|w| {
            let t =
                (0.5 * (stress_mpa(&w[0]) + stress_mpa(&w[1])) - s_lo) / (s_hi - s_lo).max(1e-12);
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
}

/// (d) Plan view, north up, for a wind that turns: the balloon's ground track as tether is
/// paid out, the tether's ground projection at each profile's length, the anchor, and the
/// wind by height (arrows from the anchor towards where it blows, length ∝ speed).
fn plan<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    model: &Model,
    path: &[PathPoint],
    profiles: &[(f64, Vec<Node>)],
    top_m: f64,
) -> Result<()> {
    let reach = path
        .iter()
        .map(|p| p.east_m.abs().max(p.north_m.abs()))
        .chain(
            profiles
                .iter()
                .flat_map(|(_, ns)| ns.iter().map(|n| n.east_m.abs().max(n.north_m.abs()))),
        )
        .fold(1.0f64, f64::max)
        * 1.15;
    let mut c = chart(
        area,
        Frame {
            margin: 15,
            caption_size: 18,
            y_label_area: 60,
        },
        "(d) plan view, north up",
        -reach..reach,
        -reach..reach,
        "east of the anchor [m]",
        "north of the anchor [m]",
    )?;
    // the wind at a few heights up to the maximum altitude
    let heights: Vec<f64> = (0..=5).map(|k| top_m * k as f64 / 5.0).collect();
    let speeds: Vec<[f64; 2]> = heights
        .iter()
        .map(|&h| model.balloon_wind.velocity_m_per_s(h.max(1.0)))
        .collect();
    let fastest = speeds.iter().map(|v| v[0].hypot(v[1])).fold(1e-9, f64::max);
    let scale = 0.45 * reach / fastest;
    for (k, (h, v)) in heights.iter().zip(&speeds).enumerate() {
        let col = colour(k as f64 / 5.0);
        let tip = (v[0] * scale, v[1] * scale);
        c.draw_series(std::iter::once(PathElement::new(
            [(0.0, 0.0), tip],
            col.stroke_width(1),
        )))
        .map_err(err)?;
        c.draw_series(std::iter::once(Text::new(
            format!("{h:.0} m, {:.1} m/s", v[0].hypot(v[1])),
            tip,
            style(11),
        )))
        .map_err(err)?;
    }
    c.draw_series(LineSeries::new(
        path.iter().map(|p| (p.east_m, p.north_m)),
        BLACK.stroke_width(2),
    ))
    .map_err(err)?
    .label("balloon ground track")
    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    for (k, (l, nodes)) in profiles.iter().enumerate() {
        let col = Palette99::pick(k).to_rgba();
        c.draw_series(LineSeries::new(
            nodes.iter().map(|n| (n.east_m, n.north_m)),
            col.stroke_width(2),
        ))
        .map_err(err)?
        .label(format!("tether at L = {l:.1} m"))
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    c.draw_series(std::iter::once(Circle::new((0.0, 0.0), 5, BLACK.filled())))
        .map_err(err)?
        .label("anchor")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLACK.filled()));
    legend(&mut c, SeriesLabelPosition::LowerLeft)?;
    Ok(())
}

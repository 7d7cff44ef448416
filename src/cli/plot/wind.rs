//! `aerostat plot envelope` (one design across wind speeds) and `aerostat plot design` (the
//! robust design in the (D, L) plane).

use anyhow::Result;
use clap::Args;
use plotters::prelude::*;
use std::path::PathBuf;

use aerostat::config::WindSpec;
use aerostat::envelope::{self, Hang};
use aerostat::request::{self, EnvelopeAnswer, Names};
use aerostat::robust::{self, search::Feasibility};

use super::super::design::{seeds, RequirementArgs};
use super::super::flags::DesignArgs;
use super::{chart, check_out, colour, err, legend, Frame};

/// `aerostat plot envelope`.
#[derive(Debug, Args)]
pub struct PlotEnvelopeArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "envelope.svg")]
    pub out: PathBuf,
    /// Balloon diameter D [m] (default: the config's).
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub d_m: Option<f64>,
    /// Released tether length L [m].
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub l_m: f64,
    /// Reference wind speeds [m/s]: A:B or a list.
    #[arg(long, value_name = "SPEC", allow_hyphen_values = true)]
    pub wind_m_per_s: String,
    /// Speeds in an A:B range.
    #[arg(
        long,
        value_name = "N",
        allow_hyphen_values = true,
        default_value_t = 41
    )]
    pub samples: usize,
    /// The design.
    #[command(flatten)]
    pub design: DesignArgs,
}

/// `aerostat plot design`.
#[derive(Debug, Args)]
pub struct PlotDesignArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "design.svg")]
    pub out: PathBuf,
    /// The reference wind range [m/s], A:B.
    #[arg(long, value_name = "A:B", allow_hyphen_values = true)]
    pub wind_m_per_s: String,
    /// The requirements.
    #[command(flatten)]
    pub requirements: RequirementArgs,
    /// Seed database (as for `aerostat design`).
    #[arg(long, value_name = "PATH")]
    pub db: Option<PathBuf>,
    /// The design parameters.
    #[command(flatten)]
    pub design: DesignArgs,
}

const FRAME: Frame = Frame {
    margin: 15,
    caption_size: 18,
    y_label_area: 70,
};

pub fn envelope(a: PlotEnvelopeArgs) -> Result<u8> {
    check_out(&a.out)?;
    let request = request::Envelope::new(
        a.design.overrides(),
        a.d_m,
        a.l_m,
        WindSpec::parse("--wind-m-per-s", &a.wind_m_per_s)?,
        a.samples,
        Names::Flags,
    )?;
    let EnvelopeAnswer {
        config,
        envelope: e,
        ..
    } = request.answer()?;
    let speeds = &e.speeds_m_per_s;
    let solved: Vec<&envelope::WindState> =
        e.states.iter().filter_map(|s| s.as_ref().ok()).collect();
    // the tethers at four speeds across the range
    let mut picks: Vec<usize> = (0..4).map(|k| k * (speeds.len() - 1) / 3).collect();
    picks.dedup();
    let shapes: Vec<envelope::WindState> = picks
        .iter()
        .filter_map(|&k| envelope::state(&config, a.l_m, speeds[k], 10.0).ok())
        .collect();
    let (v0, v1) = (speeds[0], speeds[speeds.len() - 1].max(speeds[0] + 1e-9));
    let series = |f: fn(&envelope::WindState) -> f64| -> Vec<(f64, f64)> {
        solved
            .iter()
            .map(|s| (s.wind_speed_m_per_s, f(s)))
            .collect()
    };
    let top = |pts: &[(f64, f64)]| pts.iter().map(|p| p.1).fold(1.0, f64::max) * 1.08;
    render!(&a.out, (1200, 900), |root| {
        let panels = root.split_evenly((2, 2));
        let title = format!("D = {} m, L = {} m", e.diameter_m, e.tether_length_m);
        // (a) altitude and H_max
        let h = series(|s| s.design.altitude_m);
        let hmax = series(|s| s.max_altitude_m);
        let mut c = chart(
            &panels[0],
            FRAME,
            format!("(a) altitude, {title}"),
            v0..v1,
            0.0..top(&hmax),
            "reference wind speed [m/s]",
            "altitude H [m]",
        )?;
        c.draw_series(LineSeries::new(h.clone(), BLUE.stroke_width(2)))
            .map_err(err)?
            .label("H")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        c.draw_series(DashedLineSeries::new(hmax, 6, 4, BLACK.into()))
            .map_err(err)?
            .label("H_max (this balloon)")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK));
        c.draw_series(solved.iter().filter(|s| s.hang == Hang::Grounded).map(|s| {
            Cross::new(
                (s.wind_speed_m_per_s, s.design.altitude_m),
                5,
                RED.stroke_width(2),
            )
        }))
        .map_err(err)?
        .label("grounded (L > L_max)")
        .legend(|(x, y)| Cross::new((x + 10, y), 5, RED.stroke_width(2)));
        legend(&mut c, SeriesLabelPosition::UpperRight)?;
        // (b) drift
        let x = series(|s| s.design.drift_m);
        let mut c = chart(
            &panels[1],
            FRAME,
            "(b) drift",
            v0..v1,
            0.0..top(&x),
            "reference wind speed [m/s]",
            "drift X [m]",
        )?;
        c.draw_series(LineSeries::new(x, BLUE.stroke_width(2)))
            .map_err(err)?;
        // (c) tensions
        let t_top = series(|s| s.design.tension_top_n);
        let t_gnd = series(|s| s.design.tension_ground_n);
        let mut c = chart(
            &panels[2],
            FRAME,
            "(c) tether tension",
            v0..v1,
            0.0..top(&t_top),
            "reference wind speed [m/s]",
            "tension [N]",
        )?;
        c.draw_series(LineSeries::new(t_top, RED.stroke_width(2)))
            .map_err(err)?
            .label("at the balloon")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(2)));
        c.draw_series(LineSeries::new(t_gnd, GREEN.stroke_width(2)))
            .map_err(err)?
            .label("at the anchor")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], GREEN.stroke_width(2)));
        legend(&mut c, SeriesLabelPosition::UpperLeft)?;
        // (d) tether shapes
        let extent = shapes
            .iter()
            .flat_map(|s| s.solution.nodes.iter().map(|n| n.drift_m.max(n.altitude_m)))
            .fold(1.0, f64::max)
            * 1.05;
        let mut c = chart(
            &panels[3],
            FRAME,
            "(d) the tether at four speeds",
            0.0..extent,
            0.0..extent,
            "drift from the anchor [m]",
            "altitude [m]",
        )?;
        for (k, s) in shapes.iter().enumerate() {
            let col = colour(k as f64 / (shapes.len().max(2) - 1) as f64);
            c.draw_series(LineSeries::new(
                s.solution.nodes.iter().map(|n| (n.drift_m, n.altitude_m)),
                col.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!(
                "{} m/s{}",
                s.wind_speed_m_per_s,
                if s.hang == Hang::Grounded {
                    " (grounded)"
                } else {
                    ""
                }
            ))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], col.stroke_width(2)));
        }
        legend(&mut c, SeriesLabelPosition::UpperRight)?;
        Ok::<(), anyhow::Error>(())
    })?;
    Ok(0)
}

pub fn design(a: PlotDesignArgs) -> Result<u8> {
    check_out(&a.out)?;
    let config = a.design.swept_config("plot design")?;
    let winds = WindSpec::parse_range("--wind-m-per-s", &a.wind_m_per_s)?;
    let (lo, hi) = winds.bounds();
    let request = request::Design::of(config, winds, a.requirements.resolve(lo, hi))?;
    let (config, req) = (&request.config, &request.requirements);
    let s = seeds(config, a.db.as_deref(), lo, hi)?;
    let answer = request.design(&s)?;
    let active = req.active();
    let n_u = s.n_u;
    let n_d = s.diameters.len();
    let all = s.margins(req, &active);
    let l_top = s.lengths.iter().copied().fold(1.0, f64::max) * 1.02;
    let (d0, d1) = (s.diameters[0], s.diameters[n_d - 1]);
    let half = if n_d > 1 {
        0.5 * (s.diameters[1] - d0)
    } else {
        0.05
    };
    render!(&a.out, (1000, 760), |root| {
        let feasible = answer.status == Feasibility::Feasible;
        let mut c = chart(
            &root,
            Frame {
                margin: 20,
                caption_size: 18,
                y_label_area: 80,
            },
            format!(
                "{} over {lo}–{hi} m/s: D = {:.4} m, L = {:.1} m",
                if feasible {
                    "robust design"
                } else {
                    "least-violating design (infeasible)"
                },
                answer.diameter_m,
                answer.tether_length_m
            ),
            (d0 - half)..(d1 + half),
            0.0..l_top,
            "balloon diameter D [m]",
            "released tether length L [m]",
        )?;
        // the feasible cells (every requirement at every seed wind)
        c.draw_series((0..all.len()).filter(|&k| all[k] >= 0.0).map(|k| {
            let i = k / n_u;
            let l = s.lengths[k];
            let dl = 0.5 * s.lengths[i * n_u + n_u - 1] / (n_u - 1).max(1) as f64;
            Rectangle::new(
                [
                    (s.diameters[i] - half, (l - dl).max(0.0)),
                    (s.diameters[i] + half, l + dl),
                ],
                RGBColor(190, 230, 190).filled(),
            )
        }))
        .map_err(err)?
        .label("feasible at every wind (seed grid)")
        .legend(|(x, y)| {
            Rectangle::new(
                [(x, y - 5), (x + 20, y + 5)],
                RGBColor(190, 230, 190).filled(),
            )
        });
        // each requirement's boundary: where its worst margin changes sign along each column,
        // the crossing found on the model
        for (n, boundary) in robust::boundaries(config, req, &s).iter().enumerate() {
            let (r, points) = (boundary.requirement, &boundary.points);
            let col = colour(n as f64 / (active.len().max(2) - 1) as f64);
            c.draw_series(points.iter().map(|&p| Circle::new(p, 2, col.filled())))
                .map_err(err)?
                .label(format!("{} boundary (worst wind)", r.name()))
                .legend(move |(x, y)| Circle::new((x + 10, y), 4, col.filled()));
        }
        c.draw_series([Circle::new(
            (answer.diameter_m, answer.tether_length_m),
            8,
            RED.stroke_width(3),
        )])
        .map_err(err)?
        .label("the answer")
        .legend(|(x, y)| Circle::new((x + 10, y), 6, RED.stroke_width(3)));
        legend(&mut c, SeriesLabelPosition::UpperLeft)?;
        Ok::<(), anyhow::Error>(())
    })?;
    Ok(match answer.status {
        Feasibility::Feasible => 0,
        Feasibility::Infeasible => 1,
    })
}

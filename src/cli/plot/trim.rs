//! `aerostat plot trim`: a lifting body's trim against the wind at the balloon — α, lift and
//! drag — and its pitching moment about the confluence point at four speeds, the trim marked.

use anyhow::{bail, Result};
use clap::Args;
use plotters::prelude::*;
use std::path::PathBuf;

use aerostat::Model;

use super::{chart, check_out, err, legend, Frame};
use crate::cli::flags::DesignArgs;

/// `aerostat plot trim`.
#[derive(Debug, Args)]
pub struct PlotTrimArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "trim.svg")]
    pub out: PathBuf,
    /// Height of the balloon centre whose air is used [m above ground].
    #[arg(long, value_name = "M", default_value_t = 500.0)]
    pub height_m: f64,
    /// The largest wind speed at the balloon drawn [m/s].
    #[arg(long, value_name = "M_PER_S", default_value_t = 20.0)]
    pub max_wind_m_per_s: f64,
    /// The design (with --body or a [body] table).
    #[command(flatten)]
    pub design: DesignArgs,
}

pub fn trim(a: PlotTrimArgs) -> Result<u8> {
    check_out(&a.out)?;
    if !(a.max_wind_m_per_s.is_finite() && (0.1..=100.0).contains(&a.max_wind_m_per_s)) {
        bail!(
            "--max-wind-m-per-s = {} is invalid: must be finite and within [0.1, 100]",
            a.max_wind_m_per_s
        );
    }
    if !(a.height_m.is_finite() && a.height_m >= 0.0) {
        bail!(
            "--height-m = {} is invalid: must be finite and ≥ 0",
            a.height_m
        );
    }
    let config = a.design.config()?;
    let body = &config.body;
    if !body.is_table() {
        bail!("plot trim needs a lifting body: give --body FILE.csv or a [body] table in --config");
    }
    let model = Model::new(&config)?;
    model.trim_input(a.height_m, 0.0)?; // the height is inside the atmosphere model
    let n = 200;
    let speeds: Vec<f64> = (0..=n)
        .map(|k| a.max_wind_m_per_s * k as f64 / n as f64)
        .collect();
    let mut trims = Vec::new();
    for &v in &speeds {
        let input = model.trim_input(a.height_m, v)?;
        trims.push((v, body.trim(&input).ok()));
    }
    let solved: Vec<(f64, aerostat::body::Trim)> = trims
        .iter()
        .filter_map(|(v, t)| t.map(|t| (*v, t)))
        .collect();
    let (lo, hi) = body.alpha_range_deg();
    let force_top = solved
        .iter()
        .map(|(_, t)| t.lift_n.abs().max(t.drag_n))
        .fold(1.0, f64::max);
    let moment_speeds: Vec<f64> = [0.25, 0.5, 0.75, 1.0]
        .iter()
        .map(|f| f * a.max_wind_m_per_s)
        .collect();
    let curves: Vec<(f64, Vec<(f64, f64)>)> = moment_speeds
        .iter()
        .map(|&v| -> Result<_> {
            let input = model.trim_input(a.height_m, v)?;
            let pts = (0..=400)
                .filter_map(|k| {
                    let alpha = lo + (hi - lo) * k as f64 / 400.0;
                    body.moment_n_m(&input, alpha).map(|m| (alpha, m))
                })
                .collect();
            Ok((v, pts))
        })
        .collect::<Result<_>>()?;
    let m_abs = curves
        .iter()
        .flat_map(|(_, c)| c.iter().map(|p| p.1.abs()))
        .fold(1e-9, f64::max);
    let lost = trims.iter().find(|(_, t)| t.is_none()).map(|(v, _)| *v);
    let palette = [BLUE, GREEN, MAGENTA, RED];
    render!(&a.out, (1300, 900), |root| {
        let (top, bottom) = root.split_vertically(450);
        let (left, right) = top.split_horizontally(650);
        let frame = || Frame {
            margin: 15,
            caption_size: 18,
            y_label_area: 70,
        };
        let mut ch = chart(
            &left,
            frame(),
            match lost {
                Some(v) => format!("Trim angle (no stable trim from {v:.2} m/s)"),
                None => "Trim angle".to_owned(),
            },
            0.0..a.max_wind_m_per_s,
            lo..hi,
            "wind speed at the balloon [m/s]",
            "trim α [deg]",
        )?;
        ch.draw_series(LineSeries::new(
            solved.iter().map(|(v, t)| (*v, t.alpha_deg)),
            BLACK.stroke_width(2),
        ))
        .map_err(err)?;
        let mut ch = chart(
            &right,
            frame(),
            format!("Lift and drag at H = {} m", a.height_m),
            0.0..a.max_wind_m_per_s,
            -force_top * 0.05..force_top * 1.05,
            "wind speed at the balloon [m/s]",
            "force [N]",
        )?;
        ch.draw_series(LineSeries::new(
            solved.iter().map(|(v, t)| (*v, t.lift_n)),
            BLUE.stroke_width(2),
        ))
        .map_err(err)?
        .label("lift")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        ch.draw_series(LineSeries::new(
            solved.iter().map(|(v, t)| (*v, t.drag_n)),
            RED.stroke_width(2),
        ))
        .map_err(err)?
        .label("drag")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(2)));
        legend(&mut ch, SeriesLabelPosition::UpperLeft)?;
        let mut ch = chart(
            &bottom,
            frame(),
            "Pitching moment about the confluence point (trim: ●, stable where it falls)",
            lo..hi,
            -m_abs * 1.05..m_abs * 1.05,
            "angle of attack α [deg]",
            "moment, nose up [N·m]",
        )?;
        ch.draw_series(LineSeries::new([(lo, 0.0), (hi, 0.0)], BLACK.mix(0.4)))
            .map_err(err)?;
        for ((v, pts), colour) in curves.iter().zip(palette) {
            ch.draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))
                .map_err(err)?
                .label(format!("{v:.1} m/s"))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            let input = model.trim_input(a.height_m, *v)?;
            if let Ok(t) = body.trim(&input) {
                ch.draw_series([Circle::new((t.alpha_deg, 0.0), 6, colour.filled())])
                    .map_err(err)?;
            }
        }
        legend(&mut ch, SeriesLabelPosition::UpperRight)?;
        Ok::<(), anyhow::Error>(())
    })?;
    Ok(0)
}

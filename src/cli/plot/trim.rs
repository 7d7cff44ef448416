//! `aerostat plot trim`: a lifting body's trim against the wind at the balloon — α, lift and
//! drag — and its pitching moment about the confluence point at four speeds, the trim marked.

use anyhow::Result;
use clap::Args;
use plotters::prelude::*;
use std::path::PathBuf;

use aerostat::request::{self, Names};

use super::{chart, check_out, err, legend, Frame};
use crate::cli::flags::DesignArgs;

/// `aerostat plot trim`.
#[derive(Debug, Args)]
pub struct PlotTrimArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "trim.svg")]
    pub out: PathBuf,
    /// Height of the balloon centre whose air is used [m above ground].
    #[arg(
        long,
        value_name = "M",
        default_value_t = 500.0,
        allow_hyphen_values = true
    )]
    pub height_m: f64,
    /// The largest wind speed at the balloon drawn [m/s].
    #[arg(
        long,
        value_name = "M_PER_S",
        default_value_t = 20.0,
        allow_hyphen_values = true
    )]
    pub max_wind_m_per_s: f64,
    /// The design (with --body or a [body] table).
    #[command(flatten)]
    pub design: DesignArgs,
}

pub fn trim(a: PlotTrimArgs) -> Result<u8> {
    check_out(&a.out)?;
    let request = request::Trim::new(
        a.design.overrides(),
        a.height_m,
        a.max_wind_m_per_s,
        Names::Flags,
    )?;
    let sweep = request.answer()?.answer;
    let trims = &sweep.trims;
    let solved: Vec<(f64, aerostat::body::Trim)> = trims
        .iter()
        .filter_map(|(v, t)| t.map(|t| (*v, t)))
        .collect();
    let (lo, hi) = sweep.alpha_range_deg;
    let force_top = solved
        .iter()
        .map(|(_, t)| t.lift_n.abs().max(t.drag_n))
        .fold(1.0, f64::max);
    let curves = &sweep.moments;
    let m_abs = curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1.abs()))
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
        for (curve, colour) in curves.iter().zip(palette) {
            ch.draw_series(LineSeries::new(
                curve.points.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(err)?
            .label(format!("{:.1} m/s", curve.wind_speed_m_per_s))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2)));
            if let Some(t) = curve.trim {
                ch.draw_series([Circle::new((t.alpha_deg, 0.0), 6, colour.filled())])
                    .map_err(err)?;
            }
        }
        legend(&mut ch, SeriesLabelPosition::UpperRight)?;
        Ok::<(), anyhow::Error>(())
    })?;
    Ok(0)
}

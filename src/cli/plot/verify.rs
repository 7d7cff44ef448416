//! `aerostat plot verify`: the three tether models at one released length.

use anyhow::Result;
use plotters::prelude::*;

use super::{chart, check_out, err, legend, Frame, PlotVerifyArgs};

pub fn verify(a: PlotVerifyArgs) -> Result<u8> {
    check_out(&a.out)?;
    let c = aerostat::request::Verify {
        design: a.design.overrides(),
        length_m: a.length_m,
        elements: a.elements,
        vertical_start: false,
    }
    .answer()?
    .answer;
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
        let per = aerostat::fem::FemOptions::default().samples_per_element;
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
    Ok(0)
}

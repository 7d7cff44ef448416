//! `aerostat plot climate` (a design's positions over a site's profiles, with the box, and the
//! histograms of H and X) and `aerostat plot windrose` (the profiles' winds at one height).

use anyhow::{bail, Result};
use clap::Args;
use plotters::prelude::*;
use std::path::PathBuf;

use aerostat::climate::ClimateRow;
use aerostat::measured::profiles::Item;
use aerostat::request::{self, Names};
use aerostat::robust::Objective;

use super::super::flags::DesignArgs;
use super::super::flags::{DesignConstraintArgs, ProfileSetArgs};
use super::{chart, check_out, colour, err, legend, Frame};

/// `aerostat plot climate`.
#[derive(Debug, Args)]
pub struct PlotClimateArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "climate.svg")]
    pub out: PathBuf,
    /// Balloon diameter D [m].
    #[arg(long = "d-m", value_name = "M", allow_hyphen_values = true)]
    pub d_m: f64,
    /// Released tether length L [m].
    #[arg(long = "l-m", value_name = "M", allow_hyphen_values = true)]
    pub l_m: f64,
    /// The profiles.
    #[command(flatten)]
    pub profiles: ProfileSetArgs,
    /// The requirements (drawn: the box, the altitude and drift limits).
    #[command(flatten)]
    pub requirements: DesignConstraintArgs,
    /// The design parameters (all but the diameter).
    #[command(flatten)]
    pub design: DesignArgs,
}

/// `aerostat plot windrose`.
#[derive(Debug, Args)]
pub struct PlotWindroseArgs {
    /// Output image (.svg or .png).
    #[arg(long, short = 'o', value_name = "FILE", default_value = "windrose.svg")]
    pub out: PathBuf,
    /// The height of the rose [m above ground].
    #[arg(
        long,
        value_name = "M",
        default_value_t = 500.0,
        allow_hyphen_values = true
    )]
    pub height_m: f64,
    /// The profiles.
    #[command(flatten)]
    pub profiles: ProfileSetArgs,
}

const FRAME: Frame = Frame {
    margin: 15,
    caption_size: 18,
    y_label_area: 70,
};

/// A histogram of `values` (weights) in `bins` over [lo, hi].
fn histogram(values: &[(f64, f64)], lo: f64, hi: f64, bins: usize) -> Vec<(f64, f64, f64)> {
    let width = (hi - lo) / bins as f64;
    let mut h = vec![0.0; bins];
    for &(v, w) in values {
        let k = (((v - lo) / width).floor().max(0.0) as usize).min(bins - 1);
        h[k] += w;
    }
    h.iter()
        .enumerate()
        .map(|(k, &c)| (lo + k as f64 * width, lo + (k + 1) as f64 * width, c))
        .collect()
}

/// The range of `values` padded by 5 % (a width of at least `min_width`).
fn padded(values: impl Iterator<Item = f64>, min_width: f64) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, min_width);
    }
    let pad = ((hi - lo) * 0.05).max(min_width / 2.0);
    (lo - pad, hi + pad)
}

pub fn climate(a: PlotClimateArgs) -> Result<u8> {
    check_out(&a.out)?;
    let Some(set) = a.profiles.set()? else {
        bail!("plot climate needs --profiles SOURCE");
    };
    let req = a.requirements.resolve(0.0, 0.0, Objective::Diameter);
    let request = request::Climate::new(
        &a.design.overrides(),
        a.d_m,
        a.l_m,
        set,
        req.clone(),
        None,
        Names::Flags,
    )?;
    let doc = request.document()?;
    let solved: Vec<&ClimateRow> = doc.rows.iter().filter(|r| r.east_m.is_some()).collect();
    let at = |r: &ClimateRow| (r.east_m.unwrap_or(0.0), r.north_m.unwrap_or(0.0));
    let box_ = &req.place;
    let (e0, e1) = padded(
        solved
            .iter()
            .map(|r| at(r).0)
            .chain([0.0])
            .chain(box_.min_east_m)
            .chain(box_.max_east_m),
        200.0,
    );
    let (n0, n1) = padded(
        solved
            .iter()
            .map(|r| at(r).1)
            .chain([0.0])
            .chain(box_.min_north_m)
            .chain(box_.max_north_m),
        200.0,
    );
    // equal scales in plan view
    let half = 0.5 * (e1 - e0).max(n1 - n0);
    let (ec, nc) = (0.5 * (e0 + e1), 0.5 * (n0 + n1));
    let availability = doc.summary.availability.unwrap_or(0.0);
    render!(&a.out, (1500, 700), |root| {
        let (left, right) = root.split_horizontally(700);
        let panels = right.split_evenly((2, 1));
        let mut c = chart(
            &left,
            FRAME,
            format!(
                "(a) balloon positions in {} profiles: D = {} m, L = {} m, availability {:.1} %",
                solved.len(),
                a.d_m,
                a.l_m,
                100.0 * availability
            ),
            ec - half..ec + half,
            nc - half..nc + half,
            "east of the anchor [m]",
            "north of the anchor [m]",
        )?;
        // the box: each side given, clipped to the view
        let (lo_e, hi_e) = (
            box_.min_east_m.unwrap_or(ec - half),
            box_.max_east_m.unwrap_or(ec + half),
        );
        let (lo_n, hi_n) = (
            box_.min_north_m.unwrap_or(nc - half),
            box_.max_north_m.unwrap_or(nc + half),
        );
        if box_ != &aerostat::robust::Place::default() {
            c.draw_series([Rectangle::new(
                [(lo_e, lo_n), (hi_e, hi_n)],
                RGBColor(0, 120, 0).mix(0.08).filled(),
            )])
            .map_err(err)?;
            c.draw_series([PathElement::new(
                vec![
                    (lo_e, lo_n),
                    (hi_e, lo_n),
                    (hi_e, hi_n),
                    (lo_e, hi_n),
                    (lo_e, lo_n),
                ],
                RGBColor(0, 120, 0).stroke_width(2),
            )])
            .map_err(err)?
            .label("cleared box")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RGBColor(0, 120, 0)));
        }
        let met: Vec<(f64, f64)> = solved
            .iter()
            .filter(|r| r.meets == Some(true))
            .map(|r| at(r))
            .collect();
        let missed: Vec<(f64, f64)> = solved
            .iter()
            .filter(|r| r.meets != Some(true))
            .map(|r| at(r))
            .collect();
        c.draw_series(
            met.iter()
                .map(|&p| Circle::new(p, 3, BLUE.mix(0.6).filled())),
        )
        .map_err(err)?
        .label("meets every requirement")
        .legend(|(x, y)| Circle::new((x + 10, y), 4, BLUE.filled()));
        c.draw_series(
            missed
                .iter()
                .map(|&p| Cross::new(p, 4, RED.stroke_width(2))),
        )
        .map_err(err)?
        .label("misses one")
        .legend(|(x, y)| Cross::new((x + 10, y), 4, RED.stroke_width(2)));
        c.draw_series([TriangleMarker::new((0.0, 0.0), 8, BLACK.filled())])
            .map_err(err)?
            .label("anchor")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, BLACK.filled()));
        legend(&mut c, SeriesLabelPosition::UpperLeft)?;
        // (b), (c): histograms with the limits
        for (k, (name, unit, lower, upper)) in [
            ("altitude H", "m", req.min_altitude_m, req.max_altitude_m),
            ("drift X", "m", req.min_drift_m, req.max_drift_m),
        ]
        .into_iter()
        .enumerate()
        {
            let values: Vec<(f64, f64)> = solved
                .iter()
                .filter_map(|r| {
                    let v = if k == 0 { r.altitude_m } else { r.drift_m }?;
                    Some((v, r.weight))
                })
                .collect();
            let (lo, hi) = padded(values.iter().map(|v| v.0).chain(lower).chain(upper), 10.0);
            let bins = histogram(&values, lo, hi, 30);
            let top = bins.iter().map(|b| b.2).fold(1.0, f64::max) * 1.1;
            let mut c = chart(
                &panels[k],
                FRAME,
                format!("({}) {name} over the profiles", ["b", "c"][k]),
                lo..hi,
                0.0..top,
                &format!("{name} [{unit}]"),
                "profiles (weight)",
            )?;
            c.draw_series(bins.iter().map(|&(a, b, n)| {
                Rectangle::new([(a, 0.0), (b, n)], colour(0.35 + 0.3 * k as f64).filled())
            }))
            .map_err(err)?;
            for (limit, label) in [(lower, "lower limit"), (upper, "upper limit")] {
                if let Some(v) = limit {
                    c.draw_series([PathElement::new(
                        vec![(v, 0.0), (v, top)],
                        RED.stroke_width(2),
                    )])
                    .map_err(err)?
                    .label(label)
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED));
                }
            }
            if lower.is_some() || upper.is_some() {
                legend(&mut c, SeriesLabelPosition::UpperRight)?;
            }
        }
        Ok::<(), anyhow::Error>(())
    })?;
    Ok(0)
}

/// Speed [m/s] and from-direction [deg] of a profile at `height_m`: the components linear in
/// height between levels (as the model holds a turning profile), held beyond the ends.
fn wind_at(
    heights_m: &[f64],
    speeds: &[f64],
    directions: &[f64],
    height_m: f64,
) -> Option<(f64, f64)> {
    if directions.len() != speeds.len() || heights_m.is_empty() {
        return None;
    }
    let uv = |k: usize| aerostat::atmosphere::velocity_m_per_s(speeds[k], directions[k]);
    let k = heights_m.partition_point(|&h| h <= height_m);
    let [u, v] = if k == 0 {
        uv(0)
    } else if k == heights_m.len() {
        uv(k - 1)
    } else {
        let t = (height_m - heights_m[k - 1]) / (heights_m[k] - heights_m[k - 1]);
        let (a, b) = (uv(k - 1), uv(k));
        [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
    };
    let s = (u * u + v * v).sqrt();
    // the wind comes from the opposite of where it blows
    Some((s, aerostat::atmosphere::bearing_deg(-u, -v)))
}

/// Speed classes of the rose [m/s].
const SPEED_CLASSES: [f64; 5] = [0.0, 2.0, 5.0, 10.0, 15.0];
const SECTORS: usize = 16;

pub fn windrose(a: PlotWindroseArgs) -> Result<u8> {
    check_out(&a.out)?;
    if !(0.0..=11_000.0).contains(&a.height_m) {
        return Err(aerostat::Error::InvalidParameter {
            field: "--height-m".into(),
            value: a.height_m,
            expected: "within [0, 11000] (m above ground)".into(),
        }
        .into());
    }
    let Some(set) = a.profiles.set()? else {
        bail!("plot windrose needs --profiles SOURCE");
    };
    // counts[sector][class], by weight
    let mut counts = vec![vec![0.0; SPEED_CLASSES.len()]; SECTORS];
    let (mut used, mut no_direction, mut total) = (0usize, 0usize, 0.0);
    for item in set.items()? {
        let Item::Profile(p) = item? else { continue };
        let s = &p.sounding;
        let Some((speed, from)) = wind_at(
            &s.heights_m,
            &s.speeds_m_per_s,
            &s.directions_deg,
            a.height_m,
        ) else {
            no_direction += 1;
            continue;
        };
        let sector = ((from / (360.0 / SECTORS as f64) + 0.5).floor() as usize) % SECTORS;
        let class = SPEED_CLASSES
            .partition_point(|&c| c <= speed)
            .saturating_sub(1);
        counts[sector][class] += p.weight;
        total += p.weight;
        used += 1;
    }
    if used == 0 {
        bail!(
            "no profile with directions in {} ({no_direction} without): a wind rose needs them",
            set.path.display()
        );
    }
    let share: Vec<Vec<f64>> = counts
        .iter()
        .map(|c| c.iter().map(|x| 100.0 * x / total).collect())
        .collect();
    let longest = share
        .iter()
        .map(|c| c.iter().sum::<f64>())
        .fold(1.0, f64::max)
        * 1.1;
    render!(&a.out, (800, 800), |root| {
        let mut c = chart(
            &root,
            FRAME,
            format!(
                "wind rose at {} m above ground: {used} profiles (share %, the direction the wind comes from)",
                a.height_m
            ),
            -longest..longest,
            -longest..longest,
            "% of the profiles",
            "% of the profiles",
        )?;
        // rings
        for k in 1..=4 {
            let r = longest / 1.1 * k as f64 / 4.0;
            c.draw_series([PathElement::new(
                (0..=72)
                    .map(|j| {
                        let t = j as f64 * 5f64.to_radians();
                        (r * t.sin(), r * t.cos())
                    })
                    .collect::<Vec<_>>(),
                BLACK.mix(0.2),
            )])
            .map_err(err)?;
        }
        let width = 360.0 / SECTORS as f64;
        for (class, lo) in SPEED_CLASSES.iter().enumerate() {
            let label = match SPEED_CLASSES.get(class + 1) {
                Some(hi) => format!("{lo}–{hi} m/s"),
                None => format!("≥ {lo} m/s"),
            };
            let col = colour(class as f64 / (SPEED_CLASSES.len() - 1) as f64);
            let wedges: Vec<Polygon<(f64, f64)>> = (0..SECTORS)
                .filter(|&s| share[s][class] > 0.0)
                .map(|s| {
                    let inner: f64 = share[s][..class].iter().sum();
                    let outer = inner + share[s][class];
                    let centre = s as f64 * width;
                    let edge = |r: f64, deg: f64| {
                        let t = deg.to_radians();
                        (r * t.sin(), r * t.cos())
                    };
                    let mut pts = Vec::new();
                    for j in 0..=6 {
                        pts.push(edge(outer, centre - 0.45 * width + 0.15 * width * j as f64));
                    }
                    for j in (0..=6).rev() {
                        pts.push(edge(inner, centre - 0.45 * width + 0.15 * width * j as f64));
                    }
                    Polygon::new(pts, col.filled())
                })
                .collect();
            c.draw_series(wedges)
                .map_err(err)?
                .label(label)
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], col.filled()));
        }
        let r = longest / 1.05;
        c.draw_series(
            [("N", 0.0, r), ("E", r, 0.0), ("S", 0.0, -r), ("W", -r, 0.0)]
                .into_iter()
                .map(|(t, x, y)| Text::new(t, (x, y), super::style(18))),
        )
        .map_err(err)?;
        legend(&mut c, SeriesLabelPosition::LowerRight)?;
        Ok::<(), anyhow::Error>(())
    })?;
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wind_between_two_levels_is_linear_in_its_components() {
        // from the west at 0 m, from the south at 100 m, both 10 m/s: at 50 m the components
        // (5, 5) from the south-west, 7.07 m/s
        let (s, from) = wind_at(&[0.0, 100.0], &[10.0, 10.0], &[270.0, 180.0], 50.0).unwrap();
        assert!((s - 50f64.sqrt()).abs() < 1e-12);
        assert!((from - 225.0).abs() < 1e-9, "{from}");
        assert_eq!(
            wind_at(&[0.0, 100.0], &[3.0, 4.0], &[90.0, 90.0], 500.0)
                .unwrap()
                .0,
            4.0
        );
        assert!(wind_at(&[0.0, 100.0], &[3.0, 4.0], &[], 50.0).is_none());
        let h = histogram(&[(0.5, 1.0), (1.5, 2.0), (9.0, 1.0)], 0.0, 3.0, 3);
        assert_eq!(
            h.iter().map(|b| b.2).collect::<Vec<_>>(),
            vec![1.0, 2.0, 1.0]
        );
    }
}

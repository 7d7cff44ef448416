//! `aerostat plot map` and `aerostat plot query`: the design maps X(D, L) and H(D, L) with
//! their isolines, and one query's isolines and answer on them.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use aerostat::design::Column;
use aerostat::query::{Engine, Status, Target};
use aerostat::store::DesignTable;

use super::super::database;
use super::{
    chart, check_out, colour, colour_bar, err, legend, style, Frame, PlotMapArgs, PlotQueryArgs,
};

/// The isolines `column` = `level` in (D, L), on the model ([`Engine::isolines_on_model`]).
fn isolines_dl(engine: &Engine, column: Column, level: f64) -> Result<Vec<Vec<(f64, f64)>>> {
    Ok(engine.isolines_on_model(column, level)?)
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
        for pts in isolines_dl(engine, column, level)? {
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
                    config.model.resolve().label()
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
    Ok(0)
}

pub fn query(a: PlotQueryArgs) -> Result<u8> {
    check_out(&a.out)?;
    let request = aerostat::request::Query::of(
        a.design.swept_config("plot query")?,
        Target {
            drift_m: Some(a.x_m),
            altitude_m: Some(a.h_m),
            ..Default::default()
        },
        Default::default(),
        Default::default(),
        aerostat::request::Names::Flags,
    )?;
    let config = &request.config;
    let table = database::open(config, &a.db.db, a.db.rebuild)?;
    let engine = Engine::new(&table, config)?;
    let answer = engine.answer(&request.query)?;
    let (xl, hl) = (
        isolines_dl(&engine, Column::DriftM, a.x_m)?,
        isolines_dl(&engine, Column::AltitudeM, a.h_m)?,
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
    Ok(match answer.status {
        Status::Exact => 0,
        Status::Nearest => 1,
    })
}

/// The labelled isolines of the maps drawn last, by database and parameters (a server's map
/// requests), oldest first.
static LABELLED: std::sync::Mutex<Vec<(String, serde_json::Value)>> =
    std::sync::Mutex::new(Vec::new());

/// Maps whose labelled isolines are kept.
const LABELLED_ENTRIES: usize = 8;

/// The data behind `aerostat plot map` as one JSON document, for a page that draws the map
/// itself (`GET /api/map` of `aerostat serve`): the grid (at most ~`max_columns` diameters,
/// every length fraction), each column's L_max, the labelled isolines of X and H in (D, L) and,
/// given targets (X, H), their isolines. Values that are not finite (cells the model could not
/// solve) are `null`.
pub fn map_doc(
    a: &PlotMapArgs,
    targets: Option<(f64, f64)>,
    max_columns: usize,
) -> Result<serde_json::Value> {
    use serde_json::json;
    let config = a.design.swept_config("plot map")?;
    let table = database::open(&config, &a.db.db, a.db.rebuild)?;
    let engine = Engine::new(&table, &config)?;
    let [x, h] = table.columns([Column::DriftM, Column::AltitudeM])?;
    let (nd, nu) = (table.diameters.len(), table.n_u());
    let step = nd.div_ceil(max_columns.max(1)).max(1);
    let mut picked: Vec<usize> = (0..nd).step_by(step).collect();
    if picked.last() != Some(&(nd - 1)) {
        picked.push(nd - 1);
    }
    let finite = |v: f64| v.is_finite().then_some(v);
    let grid = |v: &[f64]| -> Vec<Vec<Option<f64>>> {
        picked
            .iter()
            .map(|&i| (0..nu).map(|j| finite(v[i * nu + j])).collect())
            .collect()
    };
    let lines = |column: Column, level: f64| -> Result<Vec<Vec<[f64; 2]>>> {
        Ok(isolines_dl(&engine, column, level)?
            .into_iter()
            .map(|line| line.into_iter().map(|(d, l)| [d, l]).collect())
            .collect())
    };
    let labelled = |column: Column, values: &[f64]| -> Result<serde_json::Value> {
        let hi = values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let mut out = Vec::new();
        for level in nice_levels(hi, 8) {
            out.push(json!({ "level": level, "lines": lines(column, level)? }));
        }
        Ok(json!(out))
    };
    // The labelled lines depend on the database and the parameters only: a server asked for
    // the map again (each new pair of targets) reuses them; the file's length and time of
    // change are part of the key, so a rebuilt database is drawn anew.
    let key = {
        let meta = std::fs::metadata(&a.db.db).ok();
        format!(
            "{}|{:?}|{:?}|{}",
            a.db.db.display(),
            meta.as_ref().map(|m| m.len()),
            meta.and_then(|m| m.modified().ok()),
            toml::to_string(&config).unwrap_or_default()
        )
    };
    let cached = LABELLED
        .lock()
        .ok()
        .and_then(|c| c.iter().find(|e| e.0 == key).map(|e| e.1.clone()));
    let isolines = match cached {
        Some(v) => v,
        None => {
            let v = json!({
                "drift_m": labelled(Column::DriftM, x)?,
                "altitude_m": labelled(Column::AltitudeM, h)?,
            });
            if let Ok(mut c) = LABELLED.lock() {
                if c.len() >= LABELLED_ENTRIES {
                    c.remove(0);
                }
                c.push((key, v.clone()));
            }
            v
        }
    };
    let mut doc = json!({
        "diameters_m": picked.iter().map(|&i| table.diameters[i]).collect::<Vec<_>>(),
        "max_length_m": picked.iter().map(|&i| finite(table.max_length_m(i))).collect::<Vec<_>>(),
        "length_fractions": table.fractions,
        "tether_length_m": grid(&table.tether_length_m),
        "drift_m": grid(x),
        "altitude_m": grid(h),
        "isolines": isolines,
        "wind_speed_m_per_s": config.wind.reference_speed_m_per_s,
        "model": config.model.resolve().label(),
        "database": a.db.db.display().to_string(),
    });
    if let Some((tx, th)) = targets {
        doc["target"] = json!({
            "drift_m": tx,
            "altitude_m": th,
            "drift_isolines": lines(Column::DriftM, tx)?,
            "altitude_isolines": lines(Column::AltitudeM, th)?,
        });
    }
    Ok(doc)
}

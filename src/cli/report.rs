//! The text reports of the commands, one `Display` impl each: what `ascent`, `profile`,
//! `verify` and `query` print on a terminal (the `--json` forms serialise the library's own
//! types instead).

use std::fmt::{self, Display, Formatter};
use std::path::Path;

use aerostat::ascent::{Ascent, AscentLimit};
use aerostat::query::{Answer, Status};
use aerostat::verify::{Comparison, MethodResult};

use aerostat::ascent::ProfileSummary;
use aerostat::config::WindRecord;

pub fn limit_text(limit: AscentLimit) -> &'static str {
    match limit {
        AscentLimit::TetherOnGround => {
            "tether meets the ground tangentially (anchor vertical force → 0)"
        }
        AscentLimit::Overweight => "buoyancy no longer carries balloon and tether (Eq 26)",
        AscentLimit::Tropopause => "top of the troposphere model (11 km above sea level)",
        AscentLimit::NoStableTrim => {
            "no stable trim above: the body would dive in the stronger wind (no_stable_trim)"
        }
    }
}

/// The summary of an ascent; `written` is the CSV the path went to, if any, and `wind_top` the
/// highest point of a measured wind profile.
pub struct AscentReport<'a>(pub &'a Ascent, pub Option<&'a Path>, pub Option<f64>);

/// The line saying that the balloon flies above a measured profile's last point, if it does.
fn above_profile(out: &mut Formatter<'_>, altitude_m: f64, wind_top: Option<f64>) -> fmt::Result {
    match wind_top {
        Some(top) if altitude_m > top => writeln!(
            out,
            "  wind: above the profile's last point ({top} m) the wind is taken as its speed there"
        ),
        _ => Ok(()),
    }
}

/// The line naming a sounding's source (format, station, time, levels, cut), if the wind is
/// one read from a sounding or a CSV.
fn wind_source(out: &mut Formatter<'_>, wind: Option<&WindRecord>) -> fmt::Result {
    let Some(src) = wind.and_then(|w| w.source.as_ref()) else {
        return Ok(());
    };
    let mut line = format!("  wind: {} profile", src.format);
    for part in [&src.station, &src.time].into_iter().flatten() {
        line.push_str(&format!(" {part}"));
    }
    line.push_str(&format!(", {} levels", src.levels_used));
    if src.levels_skipped > 0 {
        line.push_str(&format!(
            " ({} skipped: missing or below ground)",
            src.levels_skipped
        ));
    }
    if src.heights_from_pressure > 0 {
        line.push_str(&format!(
            ", {} heights from pressure",
            src.heights_from_pressure
        ));
    }
    if let Some(e) = src.station_elevation_m {
        line.push_str(&format!(", ground at {e} m above sea level"));
    }
    if let Some(o) = src.surface_offset_m {
        line.push_str(&format!(" (the sounding's own surface {o:+} m from it)"));
    }
    if let Some(c) = src.cut_above_m {
        line.push_str(&format!(
            ", cut at 11 km above sea level ({c:.0} m above ground)"
        ));
    }
    writeln!(out, "{line}")
}

impl Display for AscentReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let result = self.0;
        let s = &result.summary;
        writeln!(
            out,
            "aerostat ascent: D = {} m, model {}, method {}",
            s.diameter_m,
            s.model,
            s.method.name()
        )?;
        writeln!(
            out,
            "  maximum altitude H_max       {:>12.3} m",
            s.max_altitude_m
        )?;
        writeln!(
            out,
            "  released length L_max        {:>12.2} m",
            s.max_length_m
        )?;
        writeln!(
            out,
            "  drift at L_max               {:>12.2} m",
            s.drift_at_max_length_m
        )?;
        writeln!(
            out,
            "  max tension                  {:>12.2} N   (at the balloon, H = {:.2} m, L = {:.2} m)",
            s.max_tension_n, s.max_tension_altitude_m, s.max_tension_length_m
        )?;
        writeln!(
            out,
            "  max stress                   {:>12.4} MPa",
            s.max_stress_pa / 1e6
        )?;
        writeln!(
            out,
            "  min safety factor            {:>12.1}",
            s.min_safety_factor
        )?;
        match s.no_wind_max_altitude_m {
            Some(h) => writeln!(out, "  no-wind maximum altitude     {h:>12.3} m")?,
            None => writeln!(out, "  no-wind maximum altitude      above the tropopause")?,
        }
        writeln!(out, "  limit: {}", limit_text(s.limit))?;
        writeln!(
            out,
            "  path: {} rows, {} marches, {} evaluations",
            result.path.len(),
            s.marches,
            s.evaluations
        )?;
        for [from, to] in &s.multiple_equilibria_m {
            writeln!(
                out,
                "  fold: from L = {from:.1} m to {to:.1} m the path has several equilibria (a jet); \
                 paid out from the ground the balloon stays on the lower branch up to {to:.1} m"
            )?;
        }
        wind_source(out, s.wind_profile.as_ref())?;
        if let Some(b) = &s.body {
            body_source(out, b)?;
        }
        above_profile(out, s.max_altitude_m, self.2)?;
        if let Some(path) = self.1 {
            writeln!(out, "  path written to {}", path.display())?;
        }
        Ok(())
    }
}

/// The summary of a profile at released length `length_m`: its nodes' count and where they
/// were written, if anywhere.
pub struct ProfileReport<'a> {
    pub summary: &'a ProfileSummary,
    pub length_m: f64,
    pub nodes: usize,
    pub written: Option<&'a Path>,
    pub wind_top: Option<f64>,
}

impl Display for ProfileReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let m = self.summary;
        writeln!(
            out,
            "aerostat profile: D = {} m, L = {} m, model {}, method {}",
            m.diameter_m,
            self.length_m,
            m.model,
            m.method.name()
        )?;
        writeln!(
            out,
            "  released length L            {:>12.3} m",
            m.tether_length_m
        )?;
        writeln!(
            out,
            "  altitude H                   {:>12.3} m",
            m.altitude_m
        )?;
        writeln!(out, "  drift X                      {:>12.3} m", m.drift_m)?;
        writeln!(
            out,
            "  position                     {:>12.3} m east, {:.3} m north (bearing {:.1}°)",
            m.east_m, m.north_m, m.bearing_deg
        )?;
        writeln!(
            out,
            "  tension at balloon           {:>12.3} N   ({:.2}° from vertical)",
            m.tension_top_n,
            m.angle_top_rad.to_degrees()
        )?;
        writeln!(
            out,
            "  tension at anchor            {:>12.3} N   ({:.2}° from vertical)",
            m.tension_ground_n,
            m.angle_ground_rad.to_degrees()
        )?;
        writeln!(
            out,
            "  max stress                   {:>12.4} MPa (safety factor {:.1})",
            m.stress_max_pa / 1e6,
            m.safety_factor
        )?;
        writeln!(
            out,
            "  deformed length              {:>12.3} m",
            m.deformed_length_m
        )?;
        writeln!(
            out,
            "  net lift / balloon drag      {:>12.3} N / {:.3} N",
            m.net_lift_n, m.balloon_drag_n
        )?;
        if let (Some(alpha), Some(lift)) = (m.trim_alpha_deg, m.lift_n) {
            writeln!(
                out,
                "  body trim α / lift           {alpha:>12.3}° / {lift:.3} N (pitch {alpha:.3}°)"
            )?;
        }
        if let Some(b) = &m.body {
            body_source(out, b)?;
        }
        writeln!(out, "  nodes: {}", self.nodes)?;
        if m.multiple_equilibria {
            writeln!(
                out,
                "  several equilibria at this length (a jet folds the ascent path): this is \
                 the one reached by paying out tether from the ground"
            )?;
        }
        wind_source(out, m.wind_profile.as_ref())?;
        above_profile(out, m.altitude_m, self.wind_top)?;
        if let Some(path) = self.written {
            writeln!(out, "  nodes written to {}", path.display())?;
        }
        Ok(())
    }
}

/// The line naming a lifting body's table.
fn body_source(out: &mut Formatter<'_>, b: &aerostat::body::BodyRecord) -> fmt::Result {
    writeln!(
        out,
        "  body: {} ({} rows, α {}…{}°, drag {}{})",
        b.coefficients_file
            .as_ref()
            .map_or("table in the config".into(), |f| f.display().to_string()),
        b.rows,
        b.alpha_range_deg[0],
        b.alpha_range_deg[1],
        if b.drag_from_table {
            "from the table"
        } else {
            "of the sphere"
        },
        b.checksum_fnv1a64
            .as_ref()
            .map_or(String::new(), |c| format!(", fnv1a64 {c}"))
    )
}

/// The three tether methods compared at one released length, for balloon `diameter_m`.
pub struct VerifyReport<'a> {
    pub comparison: &'a Comparison,
    pub diameter_m: f64,
    pub length_m: f64,
    pub model: &'a str,
}

impl Display for VerifyReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let c = self.comparison;
        let r = &c.verification;
        let m = &r.methods;
        writeln!(
            out,
            "aerostat verify: D = {} m, L = {} m, model {}",
            self.diameter_m, self.length_m, self.model
        )?;
        writeln!(
            out,
            "  {:<22}{:>14}{:>14}{:>14}",
            "", "segments", "continuous", "fem"
        )?;
        let row = |out: &mut Formatter<'_>, name: &str, f: fn(&MethodResult) -> f64| {
            writeln!(
                out,
                "  {:<22}{:>14.3}{:>14.3}{:>14.3}",
                name,
                f(&m.segments),
                f(&m.continuous),
                f(&m.fem)
            )
        };
        row(out, "altitude [m]", |x| x.altitude_m)?;
        row(out, "drift [m]", |x| x.drift_m)?;
        row(out, "tension at top [N]", |x| x.tension_top_n)?;
        row(out, "tension at ground [N]", |x| x.tension_ground_n)?;
        row(out, "released length [m]", |x| x.tether_length_m)?;
        writeln!(
            out,
            "  fem: {} elements, {} Newton iterations, residual {:.2e} N",
            c.fem.elements, c.fem.iterations, c.fem.residual_n
        )?;
        let g = &r.gaps;
        for (name, gap) in [
            ("fem vs continuous", g.fem_vs_continuous),
            ("fem vs segments", g.fem_vs_segments),
            ("segments vs continuous", g.segments_vs_continuous),
        ] {
            writeln!(
                out,
                "  {name:<24} shape gap {:>8.4} m   tension gap {:>8.4} %",
                gap.shape_m, gap.tension_percent
            )?;
        }
        writeln!(
            out,
            "  largest: shape {:.4} m, tension {:.4} %",
            r.max_shape_gap_m, r.max_tension_gap_percent
        )?;
        Ok(())
    }
}

/// The designs answering a query.
pub struct AnswerReport<'a>(pub &'a Answer);

impl Display for AnswerReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let a = self.0;
        let t = &a.target;
        let fmt = |v: Option<f64>| v.map_or("–".to_owned(), |v| format!("{v}"));
        writeln!(
            out,
            "aerostat query: X = {} m, H = {} m, D = {} m, L = {} m → {}",
            fmt(t.drift_m),
            fmt(t.altitude_m),
            fmt(t.diameter_m),
            fmt(t.tether_length_m),
            match a.status {
                Status::Exact => format!("{} exact design(s)", a.solutions.len()),
                Status::Nearest => "no exact design; nearest feasible design".to_owned(),
            }
        )?;
        writeln!(
            out,
            "  {:>10} {:>12} {:>12} {:>12} {:>11} {:>11} {:>10} {:>8}",
            "D [m]", "L [m]", "X [m]", "H [m]", "dist [m]", "T top [N]", "σ [MPa]", "SF"
        )?;
        for s in &a.solutions {
            writeln!(
                out,
                "  {:>10.4} {:>12.2} {:>12.3} {:>12.3} {:>11.4} {:>11.2} {:>10.3} {:>8.1}",
                s.diameter_m,
                s.tether_length_m,
                s.drift_m,
                s.altitude_m,
                s.distance_m,
                s.tension_top_n,
                s.stress_max_pa / 1e6,
                s.safety_factor
            )?;
        }
        Ok(())
    }
}

/// A wind envelope: one line per speed, then the worst case.
pub struct EnvelopeReport<'a> {
    pub design: &'a aerostat::envelope::EnvelopeDesign,
    pub rows: &'a [aerostat::envelope::EnvelopeRow],
    pub worst: Option<&'a aerostat::envelope::Worst>,
    pub written: Option<&'a Path>,
}

impl Display for EnvelopeReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let d = self.design;
        writeln!(
            out,
            "aerostat envelope: D = {} m, L = {} m, model {}, wind speeds at {} m{}",
            d.diameter_m,
            d.tether_length_m,
            d.model,
            d.reference_height_m,
            if d.wind_profile.is_some() {
                " (the measured profile scaled to each)"
            } else {
                ""
            }
        )?;
        writeln!(
            out,
            "  {:>7} {:>9} {:>10} {:>10} {:>10} {:>10} {:>8} {:>7} {:>10} {:>10}",
            "v m/s",
            "status",
            "H m",
            "X m",
            "T_top N",
            "T_gnd N",
            "σ MPa",
            "SF",
            "L_max m",
            "H_max m"
        )?;
        let cell = |v: Option<f64>, scale: f64, digits: usize, width: usize| match v {
            Some(v) => format!("{:>width$.digits$}", v / scale),
            None => format!("{:>width$}", "-"),
        };
        for r in self.rows {
            let status = if r.status.failed() {
                "failed"
            } else {
                r.status.text()
            };
            writeln!(
                out,
                "  {:>7.3} {:>9} {} {} {} {} {} {} {} {}",
                r.wind_speed_m_per_s,
                status,
                cell(r.altitude_m, 1.0, 2, 10),
                cell(r.drift_m, 1.0, 2, 10),
                cell(r.tension_top_n, 1.0, 1, 10),
                cell(r.tension_ground_n, 1.0, 1, 10),
                cell(r.stress_max_pa, 1e6, 2, 8),
                cell(r.safety_factor, 1.0, 2, 7),
                cell(r.max_length_m, 1.0, 1, 10),
                cell(r.max_altitude_m, 1.0, 1, 10),
            )?;
        }
        for r in self.rows.iter().filter(|r| r.status.failed()) {
            writeln!(
                out,
                "  at {} m/s: {}",
                r.wind_speed_m_per_s,
                r.status.text()
            )?;
        }
        let folded: Vec<String> = self
            .rows
            .iter()
            .filter(|r| r.multiple_equilibria)
            .map(|r| format!("{}", r.wind_speed_m_per_s))
            .collect();
        if !folded.is_empty() {
            writeln!(
                out,
                "  several equilibria at this length at {} m/s (a jet folds the ascent path): \
                 each row is the one reached by paying out tether from the ground",
                folded.join(", ")
            )?;
        }
        match self.worst {
            Some(w) => {
                let line = |out: &mut Formatter<'_>,
                            what: &str,
                            e: &aerostat::envelope::Extreme,
                            unit: &str,
                            scale: f64| {
                    writeln!(
                        out,
                        "  {what:<22} {:>12.3} {unit} at {} m/s",
                        e.value / scale,
                        e.wind_speed_m_per_s
                    )
                };
                writeln!(out, "worst case over the speeds:")?;
                line(out, "lowest altitude", &w.min_altitude_m, "m", 1.0)?;
                line(out, "highest altitude", &w.max_altitude_m, "m", 1.0)?;
                line(out, "smallest drift", &w.min_drift_m, "m", 1.0)?;
                line(out, "largest drift", &w.max_drift_m, "m", 1.0)?;
                line(out, "largest tension", &w.max_tension_top_n, "N", 1.0)?;
                line(out, "largest stress", &w.max_stress_pa, "MPa", 1e6)?;
                line(out, "smallest safety factor", &w.min_safety_factor, "", 1.0)?;
                if w.grounded_at_m_per_s.is_empty() {
                    writeln!(out, "  the tether hangs free at every speed")?;
                } else {
                    writeln!(
                        out,
                        "  GROUNDED (L > L_max: balloon at H_max, the rest of the tether on the ground) at {:?} m/s",
                        w.grounded_at_m_per_s
                    )?;
                }
            }
            None => writeln!(out, "no speed could be solved")?,
        }
        if let Some(p) = self.written {
            writeln!(out, "rows written to {}", p.display())?;
        }
        Ok(())
    }
}

/// A robust design: the answer, what binds, the worst case of every requirement.
pub struct DesignReport<'a>(pub &'a aerostat::robust::DesignDoc);

impl Display for DesignReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let d = self.0;
        let feasible = d.status == aerostat::robust::search::Feasibility::Feasible;
        writeln!(
            out,
            "aerostat design: {} over {} wind speeds held ({}–{} m/s)",
            if feasible {
                "every requirement met at every wind"
            } else {
                "NO design meets every requirement; the least-violating one"
            },
            d.winds_m_per_s.len(),
            d.winds_m_per_s.first().copied().unwrap_or(f64::NAN),
            d.winds_m_per_s.last().copied().unwrap_or(f64::NAN),
        )?;
        writeln!(
            out,
            "  D = {:.4} m, L = {:.2} m",
            d.design.diameter_m, d.design.tether_length_m
        )?;
        writeln!(
            out,
            "  {:<18} {:>14} {:>14} {:>10} {:>11}",
            "requirement", "worst value", "limit", "at m/s", "margin"
        )?;
        for b in &d.worst {
            // missed as the search counts a miss: within its tolerance a root on the margin
            // (an altitude worst between winds) is met
            let binds = if b.margin < aerostat::robust::search::MISS_MARGIN {
                "  MISSED"
            } else if b.margin <= aerostat::robust::search::BINDING_MARGIN {
                "  binds"
            } else {
                ""
            };
            writeln!(
                out,
                "  {:<18} {:>14.6} {:>14.6} {:>10.4} {:>10.3}%{binds}",
                b.requirement.name(),
                b.value,
                b.limit,
                b.wind_speed_m_per_s,
                100.0 * b.margin
            )?;
        }
        if d.worst.is_empty() {
            writeln!(out, "  (no requirements: the smallest balloon that flies)")?;
        }
        Ok(())
    }
}

/// `aerostat climate`'s report: the design, the availability and what loses it.
pub struct ClimateReport<'a> {
    /// The design and the set.
    pub design: &'a aerostat::request::ClimateDesign,
    /// The summary.
    pub summary: &'a aerostat::climate::Summary,
}

impl Display for ClimateReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let (d, s) = (self.design, self.summary);
        writeln!(
            out,
            "aerostat climate: D = {} m, L = {} m over {} profiles of {}{}",
            d.diameter_m,
            d.tether_length_m,
            s.profiles,
            d.profiles,
            if d.shard.is_empty() {
                String::new()
            } else {
                format!(" (shard {})", d.shard)
            }
        )?;
        writeln!(
            out,
            "  used {} (weight {}), skipped {}, solver failures {}, grounded {}, above their \
             profile {}",
            s.profiles - s.skipped,
            s.weight_total,
            s.skipped,
            s.unsolved,
            s.grounded,
            s.above_profile
        )?;
        match s.availability {
            Some(a) => writeln!(
                out,
                "  availability {:.2} % (every requirement met)",
                100.0 * a
            )?,
            None => writeln!(out, "  availability: no usable profile")?,
        }
        for (name, p) in [
            ("altitude_m", s.altitude_m),
            ("drift_m", s.drift_m),
            ("tension_top_n", s.tension_top_n),
        ] {
            if let Some(p) = p {
                writeln!(
                    out,
                    "  {name:<14} p5 {:>10.1}  p50 {:>10.1}  p95 {:>10.1}",
                    p.p5, p.p50, p.p95
                )?;
            }
        }
        for w in &s.worst {
            writeln!(
                out,
                "  {:<22} {:>14.6}  in {}{}",
                w.quantity,
                w.value,
                w.profile_id,
                w.time.as_ref().map_or(String::new(), |t| format!(" ({t})"))
            )?;
        }
        for l in &s.lost_to {
            writeln!(
                out,
                "  lost to {:<16} {:>7.2} % ({} profiles)",
                l.requirement,
                100.0 * l.share,
                l.profiles
            )?;
        }
        Ok(())
    }
}

/// `aerostat design --profiles … --availability A`'s report.
pub struct AvailabilityReport<'a>(pub &'a aerostat::request::AvailabilityDoc);

impl Display for AvailabilityReport<'_> {
    fn fmt(&self, out: &mut Formatter<'_>) -> fmt::Result {
        let d = self.0;
        let feasible = d.status == aerostat::robust::search::Feasibility::Feasible;
        writeln!(
            out,
            "aerostat design: {} {:.2} % of {} profiles{}",
            if feasible {
                "availability at least"
            } else {
                "NO design reaches the availability; the best found flies in"
            },
            100.0
                * if feasible {
                    d.availability_target
                } else {
                    d.availability
                },
            d.summary.profiles,
            if d.skipped_profiles.is_empty() {
                String::new()
            } else {
                format!(" ({} skipped as unusable)", d.skipped_profiles.len())
            }
        )?;
        writeln!(
            out,
            "  D = {:.4} m, L = {:.2} m: availability {:.2} % (counted on the design's climate)",
            d.design.diameter_m,
            d.design.tether_length_m,
            100.0 * d.availability
        )?;
        if let Some(b) = &d.binding {
            writeln!(out, "  binding: {b}")?;
        }
        for l in &d.summary.lost_to {
            writeln!(
                out,
                "  lost to {:<16} {:>7.2} % ({} profiles)",
                l.requirement,
                100.0 * l.share,
                l.profiles
            )?;
        }
        if !d.lost_profiles.is_empty() {
            let shown: Vec<&str> = d
                .lost_profiles
                .iter()
                .take(10)
                .map(String::as_str)
                .collect();
            writeln!(
                out,
                "  profiles lost: {}{}",
                shown.join(", "),
                if d.lost_profiles.len() > 10 {
                    format!(", … ({} in all; --json lists them)", d.lost_profiles.len())
                } else {
                    String::new()
                }
            )?;
        }
        Ok(())
    }
}

//! summary.svg: RMS pointing over the measured window per level (mean, the
//! ±3σ band, min and max) against the total sensing error — log-log, with
//! the pointing = sensing line — when the sweep changes the sensing error
//! (or there is no sweep); otherwise against the first sweep axis's value,
//! its key and unit on the x axis, log when the values span more than a
//! decade, and no pointing = sensing line (it means nothing there). With
//! further axes, one mean curve per combination of their values.

use super::plan::LevelInfo;
use super::summary::{CampaignSummary, LevelSummary};
use super::CampaignError;
use crate::output::OutputDir;
use crate::plot::{bounds, draw_curve, render_svg, LogLogChart, Series, PALETTE};
use plotters::prelude::*;
use std::path::PathBuf;

/// What summary.svg's x axis is.
#[derive(Debug, Clone, PartialEq)]
pub enum XAxis {
    /// Total sensing error, √2 × per-axis (log).
    Sensing,
    /// The first sweep axis's value.
    Swept {
        /// Its dotted key.
        key: String,
        /// Logarithmic (the values span more than a decade, all > 0).
        log: bool,
    },
}

/// The x axis for `levels`: the swept value when the campaign sweeps and
/// every level with a sensing error has the same one.
pub fn x_axis(levels: &[LevelInfo]) -> XAxis {
    let Some((key, _)) = levels.first().and_then(|l| l.values.first()) else {
        return XAxis::Sensing;
    };
    let mut sensing = levels.iter().filter_map(|l| l.sensing_per_axis_arcsec);
    let first = sensing.next();
    if sensing.any(|s| Some(s) != first) {
        return XAxis::Sensing;
    }
    let xs: Vec<f64> = levels.iter().filter_map(|l| l.values.first().map(|v| v.1)).collect();
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
    XAxis::Swept { key: key.clone(), log: lo > 0.0 && hi / lo > 10.0 }
}

/// The unit of a scenario key: the scenario reference's, else read from
/// the key's unit suffix (`_kg_m2` → kg·m²); None when neither says.
pub fn unit_of_key(key: &str) -> Option<&'static str> {
    if let Some(u) = crate::scenario::reference::unit_of(key) {
        return Some(u);
    }
    // Longest suffixes first.
    const SUFFIXES: &[(&str, &str)] = &[
        ("_kg_m2", "kg·m²"),
        ("_kg_m", "kg·m"),
        ("_arcsec_s", "″/s"),
        ("_arcsec", "″"),
        ("_rad_s", "rad/s"),
        ("_nm_s_rad", "N·m·s/rad"),
        ("_nm_rt_hz", "N·m/√Hz"),
        ("_nms", "N·m·s"),
        ("_nm", "N·m"),
        ("_am2", "A·m²"),
        ("_rpm", "rpm"),
        ("_deg", "°"),
        ("_rad", "rad"),
        ("_hz", "Hz"),
        ("_pct", "%"),
        ("_km", "km"),
        ("_mm", "mm"),
        ("_kg", "kg"),
        ("_m", "m"),
        ("_s", "s"),
    ];
    SUFFIXES.iter().find(|(s, _)| key.ends_with(s)).map(|(_, u)| *u)
}

/// The x axis's description: the key, its unit, and whether it is log.
pub fn swept_label(key: &str, log: bool) -> String {
    let unit = unit_of_key(key).map_or(String::new(), |u| format!(" [{u}]"));
    format!("{key}{unit}{}", if log { " (log scale)" } else { "" })
}

/// Levels that share the values of every axis but the first: those
/// values, and the indices of the levels.
pub type Group = (Vec<(String, f64)>, Vec<usize>);

/// The levels grouped by the values of the other axes, in first-seen
/// order (one group when there is one axis).
pub fn by_other_axes(levels: &[LevelInfo]) -> Vec<Group> {
    let mut groups: Vec<Group> = Vec::new();
    for (i, info) in levels.iter().enumerate() {
        let rest = info.values.get(1..).unwrap_or_default().to_vec();
        match groups.iter_mut().find(|(r, _)| *r == rest) {
            Some((_, members)) => members.push(i),
            None => groups.push((rest, vec![i])),
        }
    }
    groups
}

type Pick<'a> = &'a dyn Fn(&LevelSummary) -> Option<f64>;

/// The band series (mean, ±3σ, min, max) over `x` of the levels `of`.
fn band(s: &CampaignSummary, of: &[usize], x: Pick<'_>) -> Vec<Series> {
    let pts = |y: Pick<'_>| -> Vec<(f64, f64)> {
        of.iter().map(|&i| &s.levels[i]).filter_map(|l| Some((x(l)?, y(l)?))).filter(|(_, y)| *y > 0.0).collect()
    };
    let series = |name: &str, points, color, dashed| Series { name: name.to_string(), points, color, dashed };
    vec![
        series("mean", pts(&|l| l.rms_los_arcsec.mean), PALETTE[0], false),
        series("mean + 3σ", pts(&|l| l.rms_los_arcsec.upper), PALETTE[1], true),
        series("mean − 3σ (where > 0)", pts(&|l| l.rms_los_arcsec.lower), PALETTE[1], true),
        series("min", pts(&|l| l.rms_los_arcsec.min), PALETTE[2], true),
        series("max", pts(&|l| l.rms_los_arcsec.max), PALETTE[3], true),
    ]
}

const Y_LABEL: &str = "RMS line-of-sight error, measured window [arcsec]";

/// Write summary.svg for `s` over `levels` (the summary's levels, in order).
pub fn write_summary_svg(s: &CampaignSummary, levels: &[LevelInfo], out: &OutputDir) -> Result<PathBuf, CampaignError> {
    let all: Vec<usize> = (0..s.levels.len()).collect();
    let counts = format!("{} trials, {} failed", s.trials, s.failed);
    let (key, log) = match x_axis(levels) {
        XAxis::Sensing => {
            let mut series = band(s, &all, &|l| l.sensing_total_arcsec);
            let diagonal: Vec<(f64, f64)> =
                s.levels.iter().filter_map(|l| Some((l.sensing_total_arcsec?, l.sensing_total_arcsec?))).collect();
            series.push(Series { name: "pointing = sensing".into(), points: diagonal, color: PALETTE[5], dashed: false });
            let chart = LogLogChart {
                title: format!("{}: RMS pointing vs sensing error ({counts})", s.label()),
                x_label: "total sensing error, √2 × per-axis 1σ [arcsec]".into(),
                y_label: Y_LABEL.into(),
                series,
                vlines: vec![],
                hlines: vec![],
            };
            return Ok(chart.write(out, "summary.svg")?);
        }
        XAxis::Swept { key, log } => (key, log),
    };
    let x = |l: &LevelSummary| l.sweep.as_ref().map(|p| p.value);
    let groups = by_other_axes(&levels[..s.levels.len().min(levels.len())]);
    let series = if groups.len() <= 1 {
        band(s, &all, &x)
    } else {
        groups
            .iter()
            .enumerate()
            .map(|(g, (rest, members))| {
                let name = rest.iter().map(|(k, v)| format!("{k} = {v:e}")).collect::<Vec<_>>().join(", ");
                let mut mean = band(s, members, &x).swap_remove(0);
                (mean.name, mean.color, mean.dashed) = (format!("mean, {name}"), PALETTE[g % PALETTE.len()], g >= PALETTE.len());
                mean
            })
            .collect()
    };
    let title = format!("{}: RMS pointing vs {key} ({counts})", s.label());
    let x_label = swept_label(&key, log);
    if log {
        let chart = LogLogChart { title, x_label, y_label: Y_LABEL.into(), series, vlines: vec![], hlines: vec![] };
        return Ok(chart.write(out, "summary.svg")?);
    }
    Ok(render_svg(out, "summary.svg", (960, 620), |root| draw_linear_x(root, &title, &x_label, &series))?)
}

/// A chart with a linear x axis and a logarithmic y axis.
fn draw_linear_x<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    series: &[Series],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite() && p.1 > 0.0;
    let xs: Vec<f64> = series.iter().flat_map(|s| s.points.iter().filter(finite).map(|p| p.0)).collect();
    let (lo, hi) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
    let (x0, x1) = if !lo.is_finite() {
        (0.0, 1.0)
    } else if lo == hi {
        (lo - lo.abs().max(1.0) * 0.5, hi + hi.abs().max(1.0) * 0.5)
    } else {
        (lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo))
    };
    let (y0, y1) = bounds(series.iter().flat_map(|s| s.points.iter().map(|p| p.1))).unwrap_or((1.0, 10.0));
    let (y0, y1) = (y0 / 1.5, y1 * 1.5);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, (y0..y1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(Y_LABEL)
        .x_label_formatter(&|v| format!("{v:.3e}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    for s in series {
        draw_curve(&mut chart, s, |_, y| y > 0.0)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_axis_groups_the_levels_and_a_constant_sensing_error_picks_the_swept_axis() {
        // Two axes, first outermost: levels (a, b) = (1,10) (1,20) (2,10) (2,20).
        let info = |a: f64, b: f64| LevelInfo {
            values: vec![("x.a_s".into(), a), ("x.b_s".into(), b)],
            linked: vec![],
            sensing_per_axis_arcsec: Some(0.5),
        };
        let levels = [info(1.0, 10.0), info(1.0, 20.0), info(2.0, 10.0), info(2.0, 20.0)];
        let g = by_other_axes(&levels);
        assert_eq!(g.len(), 2);
        assert_eq!(g[0], (vec![("x.b_s".to_string(), 10.0)], vec![0, 2]));
        assert_eq!(g[1], (vec![("x.b_s".to_string(), 20.0)], vec![1, 3]));
        assert_eq!(x_axis(&levels), XAxis::Swept { key: "x.a_s".into(), log: false });
        let mut varied = levels.clone();
        varied[3].sensing_per_axis_arcsec = Some(0.05);
        assert_eq!(x_axis(&varied), XAxis::Sensing);
        assert_eq!(x_axis(&[]), XAxis::Sensing);
    }

    #[test]
    fn units_come_from_the_reference_then_the_suffix() {
        assert_eq!(unit_of_key("telescope.noise.sigma_arcsec"), Some("″"));
        assert_eq!(unit_of_key("actuator.wheels.static_imbalance_kg_m"), Some("kg·m"));
        assert_eq!(unit_of_key("actuator.wheels.dynamic_imbalance_kg_m2"), Some("kg·m²"));
        assert_eq!(unit_of_key("controller.max_iterations"), None);
    }
}

//! SVG line charts (plotters, SVG backend, no system fonts): log-log spectra
//! and sweeps, with labelled vertical and horizontal reference lines.

use crate::output::{OutputDir, OutputError};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::PathBuf;

/// A palette that stays legible on white.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// (x, y) points; non-positive or non-finite points are skipped on log axes.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// A straight reference line across the plot.
#[derive(Debug, Clone)]
pub struct RefLine {
    /// Where it crosses its axis.
    pub at: f64,
    /// Label drawn beside it.
    pub label: String,
}

/// A chart with logarithmic axes.
#[derive(Debug, Clone, Default)]
pub struct LogLogChart {
    /// Title above the plot.
    pub title: String,
    /// X axis description (with unit).
    pub x_label: String,
    /// Y axis description (with unit).
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Vertical reference lines at x positions.
    pub vlines: Vec<RefLine>,
    /// Horizontal reference lines at y positions.
    pub hlines: Vec<RefLine>,
}

/// Thin a log-x curve to at most `buckets` points, keeping the largest y
/// in each log-spaced bucket of x (peaks survive; a spectrum's envelope is
/// unchanged at plot resolution).
pub fn decimate_log_max(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64)> {
    let pos: Vec<(f64, f64)> = points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0).collect();
    if pos.len() <= buckets || buckets == 0 {
        return pos;
    }
    let (lo, hi) = (pos[0].0.log10(), pos[pos.len() - 1].0.log10());
    let width = (hi - lo) / buckets as f64;
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(buckets);
    let mut current: Option<(usize, (f64, f64))> = None;
    for p in pos {
        let b = (((p.0.log10() - lo) / width) as usize).min(buckets - 1);
        match current {
            Some((cb, best)) if cb == b => {
                if p.1 > best.1 {
                    current = Some((b, p));
                }
            }
            _ => {
                if let Some((_, best)) = current {
                    out.push(best);
                }
                current = Some((b, p));
            }
        }
    }
    if let Some((_, best)) = current {
        out.push(best);
    }
    out
}

fn plot_err(path: &std::path::Path, e: impl std::fmt::Display) -> OutputError {
    OutputError::Plot { path: path.to_path_buf(), message: e.to_string() }
}

/// Draw `s` (solid or dashed, 2 px) with its legend entry, skipping
/// non-finite points and those `keep(x, y)` refuses (e.g. non-positive ones
/// on a log axis).
pub(crate) fn draw_curve<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    s: &Series,
    keep: impl Fn(f64, f64) -> bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate<From = (f64, f64)>,
{
    let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|&(x, y)| x.is_finite() && y.is_finite() && keep(x, y)).collect();
    let color = s.color;
    let style = color.stroke_width(2);
    let anno = if s.dashed {
        chart.draw_series(DashedLineSeries::new(pts, 8, 5, style))?
    } else {
        chart.draw_series(LineSeries::new(pts, style))?
    };
    anno.label(s.name.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
    Ok(())
}

type SvgArea<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type SvgResult = Result<(), DrawingAreaErrorKind<<SVGBackend<'static> as DrawingBackend>::ErrorType>>;

/// Draw into an SVG string of `size` pixels and write it atomically as `name`.
pub(crate) fn render_svg(
    out: &OutputDir,
    name: &str,
    size: (u32, u32),
    draw: impl FnOnce(&SvgArea<'_>) -> SvgResult,
) -> Result<PathBuf, OutputError> {
    let path = out.path(name);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root).map_err(|e| plot_err(&path, e))?;
        root.present().map_err(|e| plot_err(&path, e))?;
    }
    out.write_bytes(name, svg.as_bytes())
}

pub(crate) fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    (lo.is_finite() && hi.is_finite()).then(|| if lo == hi { (lo / 2.0, hi * 2.0) } else { (lo, hi) })
}

/// Which corner of the plot a chart's legend sits in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendCorner {
    /// Upper right (the default).
    UpperRight,
    /// Upper left: for curves whose interesting part is on the right (tails).
    UpperLeft,
    /// Middle right: between curves that rise to the right and spread apart.
    MiddleRight,
}

impl LogLogChart {
    /// Render to `name` (SVG) inside `out`.
    pub fn write(&self, out: &OutputDir, name: &str) -> Result<PathBuf, OutputError> {
        render_svg(out, name, (960, 620), |root| self.draw(root, LegendCorner::UpperRight))
    }

    /// Render `panels` stacked top to bottom into one SVG `name`, each with
    /// its legend in the corner given.
    pub fn write_stacked(panels: &[(&LogLogChart, LegendCorner)], out: &OutputDir, name: &str) -> Result<PathBuf, OutputError> {
        let n = panels.len().max(1) as u32;
        render_svg(out, name, (960, 460 * n), |root| {
            for (area, (chart, corner)) in root.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
                chart.draw(area, *corner)?;
            }
            Ok(())
        })
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        corner: LegendCorner,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let xs = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)).chain(self.vlines.iter().map(|l| l.at));
        let ys = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).chain(self.hlines.iter().map(|l| l.at));
        let (x0, x1) = bounds(xs).unwrap_or((1.0, 10.0));
        let (y0, y1) = bounds(ys).unwrap_or((1.0, 10.0));
        let (y0, y1) = (y0 / 1.5, y1 * 1.5);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        let grey = RGBColor(120, 120, 120);
        for l in &self.vlines {
            chart.draw_series(DashedLineSeries::new(vec![(l.at, y0), (l.at, y1)], 4, 4, grey.stroke_width(1)))?;
            // Right of the line, or left of it in the right quarter (never past the edge).
            let side = if (l.at / x0).ln() > 0.75 * (x1 / x0).ln() { HPos::Right } else { HPos::Left };
            let style = ("sans-serif", 12).into_font().color(&grey).pos(Pos::new(side, VPos::Top));
            chart.draw_series(std::iter::once(Text::new(l.label.clone(), (l.at, y1 / 1.3), style)))?;
        }
        for l in &self.hlines {
            chart.draw_series(DashedLineSeries::new(vec![(x0, l.at), (x1, l.at)], 6, 4, BLACK.stroke_width(1)))?;
            // Three quarters across (log x): clear of an upper-left legend;
            // the text's bottom just above the line, so the line never crosses it.
            let above = ("sans-serif", 13).into_font().into_text_style(root).pos(Pos::new(HPos::Left, VPos::Bottom));
            chart.draw_series(std::iter::once(Text::new(l.label.clone(), (x0 * (x1 / x0).powf(0.75), l.at * 1.05), above)))?;
        }
        for s in &self.series {
            draw_curve(&mut chart, s, |x, y| x > 0.0 && y > 0.0)?;
        }
        chart
            .configure_series_labels()
            .position(match corner {
                LegendCorner::UpperRight => SeriesLabelPosition::UpperRight,
                LegendCorner::UpperLeft => SeriesLabelPosition::UpperLeft,
                LegendCorner::MiddleRight => SeriesLabelPosition::MiddleRight,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    }
}

/// A square scatter plot with linear axes and a reference circle at the origin.
#[derive(Debug, Clone, Default)]
pub struct ScatterChart {
    /// Title.
    pub title: String,
    /// X axis description.
    pub x_label: String,
    /// Y axis description.
    pub y_label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Radius of the reference circle.
    pub circle_radius: f64,
    /// Its label.
    pub circle_label: String,
}

impl ScatterChart {
    /// Render to `name` (SVG) inside `out`.
    pub fn write(&self, out: &OutputDir, name: &str) -> Result<PathBuf, OutputError> {
        render_svg(out, name, (720, 720), |root| self.draw(root))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        // Symmetric axes: the circle, or the 99th-percentile point if larger.
        let mut r: Vec<f64> = self.points.iter().map(|(x, y)| x.hypot(*y)).filter(|v| v.is_finite()).collect();
        r.sort_by(f64::total_cmp);
        let p99 = r.get(r.len().saturating_sub(1).min(r.len() * 99 / 100)).copied().unwrap_or(0.0);
        let lim = (self.circle_radius * 1.5).max(p99 * 1.1);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(60)
            .build_cartesian_2d(-lim..lim, -lim..lim)?;
        chart.configure_mesh().x_desc(&self.x_label).y_desc(&self.y_label).draw()?;
        let pts = self.points.iter().copied().filter(|(x, y)| x.abs() <= lim && y.abs() <= lim);
        chart.draw_series(pts.map(|p| Circle::new(p, 2, PALETTE[0].mix(0.6).filled())))?;
        let circle: Vec<(f64, f64)> = (0..=360)
            .map(|d| f64::from(d).to_radians())
            .map(|a| (self.circle_radius * a.cos(), self.circle_radius * a.sin()))
            .collect();
        chart.draw_series(LineSeries::new(circle, PALETTE[1].stroke_width(2)))?;
        chart.draw_series(std::iter::once(Text::new(
            self.circle_label.clone(),
            (self.circle_radius * 0.72, self.circle_radius * 0.75),
            ("sans-serif", 16).into_font(),
        )))?;
        Ok(())
    }
}

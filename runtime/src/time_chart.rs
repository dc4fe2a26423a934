//! A time series on a linear time axis and a logarithmic value axis (SVG,
//! plotters): the line-of-sight error of a run against time, with
//! threshold lines and marked instants; and several curves on a linear
//! value axis (the wheel speeds).

use crate::output::{OutputDir, OutputError};
use crate::plot::{bounds, render_svg, RefLine, Series, PALETTE};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;

/// A chart of one curve against time.
#[derive(Debug, Clone, Default)]
pub struct TimeChart {
    /// Title above the plot.
    pub title: String,
    /// Y axis description (with unit).
    pub y_label: String,
    /// (t [s], value) points; non-positive or non-finite values are skipped.
    pub points: Vec<(f64, f64)>,
    /// Horizontal reference lines (thresholds).
    pub hlines: Vec<RefLine>,
    /// Vertical lines at instants, s.
    pub vlines: Vec<RefLine>,
}

impl TimeChart {
    /// Render to `name` (SVG) inside `out`.
    pub fn write(&self, out: &OutputDir, name: &str) -> Result<PathBuf, OutputError> {
        render_svg(out, name, (1100, 520), |root| self.draw(root))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let t_end = self.points.iter().map(|p| p.0).fold(0.0, f64::max).max(1e-9);
        let ys = self.points.iter().map(|p| p.1).chain(self.hlines.iter().map(|l| l.at));
        let (y0, y1) = bounds(ys).unwrap_or((1e-3, 1.0));
        let (y0, y1) = (y0 / 1.5, y1 * 1.5);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, (y0..y1).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("simulation time [s]")
            .y_desc(&self.y_label)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()?;
        let grey = RGBColor(120, 120, 120);
        for (i, l) in self.vlines.iter().enumerate() {
            chart.draw_series(DashedLineSeries::new(vec![(l.at, y0), (l.at, y1)], 4, 4, grey.stroke_width(1)))?;
            // Each label a step lower than the one before, so neighbours do not overlap.
            chart.draw_series(std::iter::once(Text::new(
                l.label.clone(),
                (l.at + t_end * 0.005, y1 / 1.4 / (y1 / y0).powf(0.06 * i as f64)),
                ("sans-serif", 12).into_font().color(&grey),
            )))?;
        }
        for l in &self.hlines {
            chart.draw_series(DashedLineSeries::new(vec![(0.0, l.at), (t_end, l.at)], 6, 4, PALETTE[1].stroke_width(1)))?;
            chart.draw_series(std::iter::once(Text::new(
                l.label.clone(),
                (t_end * 0.80, l.at * 1.15),
                ("sans-serif", 13).into_font().color(&PALETTE[1]),
            )))?;
        }
        let pts = self.points.iter().copied().filter(|(t, y)| t.is_finite() && y.is_finite() && *y > 0.0);
        chart.draw_series(LineSeries::new(pts, PALETTE[0].stroke_width(1)))?;
        Ok(())
    }
}

/// Several curves against time on a linear value axis (wheels.svg: the
/// wheel speeds), with dashed horizontal reference lines (the limits).
#[derive(Debug, Clone, Default)]
pub struct LinearTimeChart {
    /// Title above the plot.
    pub title: String,
    /// Y axis description (with unit).
    pub y_label: String,
    /// The curves (t [s], value); non-finite points are skipped.
    pub series: Vec<Series>,
    /// Horizontal reference lines.
    pub hlines: Vec<RefLine>,
}

impl LinearTimeChart {
    /// Render to `name` (SVG) inside `out`.
    pub fn write(&self, out: &OutputDir, name: &str) -> Result<PathBuf, OutputError> {
        render_svg(out, name, (1100, 520), |root| self.draw(root))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let finite = |p: &&(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let all = || self.series.iter().flat_map(|s| s.points.iter().filter(finite));
        let t_end = all().map(|p| p.0).fold(0.0, f64::max).max(1e-9);
        let (lo, hi) = all()
            .map(|p| p.1)
            .chain(self.hlines.iter().map(|l| l.at))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        let (lo, hi) = if lo.is_finite() && hi > lo { (lo, hi) } else { (-1.0, 1.0) };
        let pad = 0.05 * (hi - lo);
        let (y0, y1) = (lo - pad, hi + pad);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..t_end, y0..y1)?;
        chart.configure_mesh().x_desc("simulation time [s]").y_desc(&self.y_label).draw()?;
        let grey = RGBColor(120, 120, 120);
        for l in &self.hlines {
            chart.draw_series(DashedLineSeries::new(vec![(0.0, l.at), (t_end, l.at)], 6, 4, grey.stroke_width(1)))?;
            chart.draw_series(std::iter::once(Text::new(
                l.label.clone(),
                (t_end * 0.80, l.at),
                ("sans-serif", 13).into_font().color(&grey),
            )))?;
        }
        for s in &self.series {
            let color = s.color;
            let pts = s.points.iter().filter(finite).copied();
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(1)))?
                .label(s.name.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(grey)
            .draw()?;
        Ok(())
    }
}

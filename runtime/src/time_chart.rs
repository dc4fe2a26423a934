//! A time series on a linear time axis and a logarithmic value axis (SVG,
//! plotters): the line-of-sight error of a run against time, with
//! threshold lines and marked instants.

use crate::output::{OutputDir, OutputError};
use crate::plot::{bounds, render_svg, RefLine, PALETTE};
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

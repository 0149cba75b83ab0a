//! SVG figures for the Monte Carlo and soak reports (the paper's Figs 2–13), drawn with plotters.
//!
//! Plain data in, one SVG file out; nothing here knows the optimizer crates. Each function renders
//! the whole picture into memory, then writes `out` (creating its parent directory). Empty input,
//! or input with no finite value, is not an error: the figure is drawn with a "no data" note.
//! Non-finite values are skipped (and non-positive ones on a log axis). Every algorithm name keeps
//! one colour across all figures ([`algorithm_colour`]). Line charts carry their legend in a panel
//! right of the plot, so it never hides data; box and bar charts name their groups on the x axis.

use crate::stats::BoxStats;
use canvas::{
    AXIS, LABEL, Mark, OBSTACLE, TITLE, category_chart, draw_legend, equal_aspect, extent,
    line_chart, map_builder, no_data, padded, render, with_legend,
};
use ipc_types::{Disc, Point2};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Creating the directory or writing the file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// plotters reported a drawing error.
    #[error("plotters: {0}")]
    Draw(String),
    /// The view box is empty or not finite.
    #[error("invalid view box {0:?}")]
    InvalidView(ViewBox),
}

/// The world rectangle shown by [`plot_paths`] (m); widened on one axis for equal aspect ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewBox {
    /// `[x_min, x_max]`.
    pub x: [f64; 2],
    /// `[y_min, y_max]`.
    pub y: [f64; 2],
}

impl From<[f64; 2]> for ViewBox {
    /// The square `[lo, hi]²`, e.g. a scenario's `bounds`.
    fn from(b: [f64; 2]) -> Self {
        Self { x: b, y: b }
    }
}

impl ViewBox {
    /// The smallest box holding `points` and `discs`, grown by `margin` on every side.
    /// Non-finite coordinates are ignored; with nothing finite the box is `[-1, 1]²`.
    pub fn fit(points: &[Point2], discs: &[Disc], margin: f64) -> Self {
        let boxes = points
            .iter()
            .map(|p| (p.x, p.y, 0.0))
            .chain(discs.iter().map(|d| (d.x, d.y, d.r)));
        let (mut x, mut y) = (
            [f64::INFINITY, f64::NEG_INFINITY],
            [f64::INFINITY, f64::NEG_INFINITY],
        );
        for (cx, cy, r) in boxes.filter(|(a, b, r)| a.is_finite() && b.is_finite() && r.is_finite())
        {
            (x[0], x[1]) = (x[0].min(cx - r), x[1].max(cx + r));
            (y[0], y[1]) = (y[0].min(cy - r), y[1].max(cy + r));
        }
        if x[0] > x[1] {
            return Self::from([-1.0, 1.0]);
        }
        Self {
            x: [x[0] - margin, x[1] + margin],
            y: [y[0] - margin, y[1] + margin],
        }
    }

    fn is_valid(&self) -> bool {
        let ok = |[lo, hi]: [f64; 2]| lo.is_finite() && hi.is_finite() && lo < hi;
        ok(self.x) && ok(self.y)
    }
}

/// The fixed colour of an algorithm (case-insensitive; `_` and spaces read as `-`): hybrid
/// (`hybrid`, `hho-avoa`), refined (any name containing `refined`), hho, avoa, woa, gwo, sca;
/// `exact` is black. Other names get a stable colour from a hash of the name.
pub fn algorithm_colour(name: &str) -> RGBColor {
    let key = name.to_ascii_lowercase().replace(['_', ' '], "-");
    match key.as_str() {
        k if k.contains("refined") => RGBColor(204, 121, 167),
        "hybrid" | "hho-avoa" | "hhoavoa" => RGBColor(213, 94, 0),
        "hho" => RGBColor(0, 114, 178),
        "avoa" => RGBColor(0, 158, 115),
        "woa" => RGBColor(230, 159, 0),
        "gwo" => RGBColor(86, 180, 233),
        "sca" => RGBColor(120, 120, 0),
        "exact" => BLACK,
        k => {
            let h = k.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
                (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
            });
            let (r, g, b) = Palette99::COLORS[(h % Palette99::COLORS.len() as u64) as usize];
            RGBColor(r, g, b)
        }
    }
}

/// Every algorithm's path over the obstacles (Figs 2, 8): filled discs, start ▲ and goal ●
/// markers, the exact shortest path dashed black if given, a legend, equal aspect ratio.
/// Fails only on I/O, drawing errors, or an empty/non-finite `view`.
#[allow(clippy::too_many_arguments)] // the figure's parts, each a plain value
pub fn plot_paths(
    out: &Path,
    title: &str,
    view: ViewBox,
    obstacles: &[Disc],
    start: Point2,
    goal: Point2,
    paths: &[(&str, &[Point2])],
    exact: Option<&[Point2]>,
) -> Result<(), PlotError> {
    if !view.is_valid() {
        return Err(PlotError::InvalidView(view));
    }
    let mut legend: Vec<(String, Mark)> = paths
        .iter()
        .map(|(n, _)| (n.to_string(), Mark::Line(algorithm_colour(n))))
        .collect();
    if exact.is_some() {
        legend.push(("exact".into(), Mark::Dashed(BLACK)));
    }
    legend.extend([
        ("obstacle".into(), Mark::Fill(OBSTACLE)),
        ("start".into(), Mark::Start),
        ("goal".into(), Mark::Goal),
    ]);
    let xy = |pts: &[Point2]| -> Vec<(f64, f64)> {
        pts.iter()
            .filter(|p| p.x.is_finite() && p.y.is_finite())
            .map(|p| (p.x, p.y))
            .collect()
    };
    render(out, (820, 700), |root| {
        let (chart_area, legend_area) = with_legend(root, title, &legend)?;
        let (x, y) = equal_aspect(&chart_area, view)?;
        let mut chart = map_builder(&chart_area).build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style(LABEL)
            .axis_desc_style(AXIS)
            .light_line_style(WHITE)
            .draw()?;
        for d in obstacles
            .iter()
            .filter(|d| d.x.is_finite() && d.y.is_finite() && d.r.is_finite() && d.r > 0.0)
        {
            let ring: Vec<(f64, f64)> = (0..72)
                .map(|k| k as f64 * std::f64::consts::TAU / 72.0)
                .map(|a| (d.x + d.r * a.cos(), d.y + d.r * a.sin()))
                .collect();
            chart.draw_series(std::iter::once(Polygon::new(ring, OBSTACLE.filled())))?;
        }
        for (name, pts) in paths {
            chart.draw_series(LineSeries::new(
                xy(pts),
                algorithm_colour(name).stroke_width(2),
            ))?;
        }
        if let Some(pts) = exact {
            chart.draw_series(DashedLineSeries::new(xy(pts), 8, 5, BLACK.stroke_width(2)))?;
        }
        chart.draw_series(std::iter::once(TriangleMarker::new(
            (start.x, start.y),
            8,
            BLACK.filled(),
        )))?;
        chart.draw_series(std::iter::once(Circle::new(
            (goal.x, goal.y),
            6,
            BLACK.filled(),
        )))?;
        draw_legend(&legend_area, &legend)
    })
}

/// Best cost against iterations or seconds for each algorithm (Figs 3, 9), log y axis if asked.
pub fn plot_convergence(
    out: &Path,
    title: &str,
    series: &[(&str, &[(f64, f64)])],
    x_label: &str,
    log_y: bool,
) -> Result<(), PlotError> {
    line_chart(out, title, x_label, "best cost", series, log_y)
}

/// Generic named lines, e.g. replanning latency over time in the soak test.
pub fn plot_series(
    out: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(&str, &[(f64, f64)])],
) -> Result<(), PlotError> {
    line_chart(out, title, x_label, y_label, series, false)
}

/// One box per group (Figs 4, 7, 10, 13), as MATLAB `boxplot`: box from q1 to q3 by
/// [`crate::stats::percentile`], median line, whiskers to the last values within 1.5·IQR,
/// values beyond them drawn as `+`. Groups without finite values are named but left empty.
pub fn plot_boxes(
    out: &Path,
    title: &str,
    y_label: &str,
    groups: &[(&str, &[f64])],
) -> Result<(), PlotError> {
    let stats: Vec<Option<BoxStats>> = groups.iter().map(|(_, v)| BoxStats::of(v)).collect();
    let names: Vec<&str> = groups.iter().map(|(n, _)| *n).collect();
    let values = stats.iter().flatten().flat_map(|s| {
        [s.whisker_lo, s.whisker_hi]
            .into_iter()
            .chain(s.outliers.iter().copied())
    });
    let range = extent(values, false);
    render(out, (900, 560), |root| {
        let body = root.titled(title, TITLE)?;
        let Some(range) = range else {
            return no_data(&body);
        };
        let mut chart = category_chart(&body, &names, padded(range, false), y_label)?;
        for (i, s) in stats.iter().enumerate() {
            let Some(s) = s else { continue };
            let (c, x) = (algorithm_colour(names[i]), i as f64);
            chart.draw_series([Rectangle::new(
                [(x - 0.3, s.q1), (x + 0.3, s.q3)],
                c.mix(0.35).filled(),
            )])?;
            chart.draw_series([Rectangle::new(
                [(x - 0.3, s.q1), (x + 0.3, s.q3)],
                c.stroke_width(2),
            )])?;
            let line = |a: (f64, f64), b: (f64, f64), w: u32| {
                PathElement::new(vec![a, b], BLACK.stroke_width(w))
            };
            chart.draw_series([
                line((x - 0.3, s.median), (x + 0.3, s.median), 3),
                line((x, s.q3), (x, s.whisker_hi), 1),
                line((x, s.q1), (x, s.whisker_lo), 1),
                line((x - 0.15, s.whisker_hi), (x + 0.15, s.whisker_hi), 1),
                line((x - 0.15, s.whisker_lo), (x + 0.15, s.whisker_lo), 1),
            ])?;
            chart.draw_series(
                s.outliers
                    .iter()
                    .map(|&v| Cross::new((x, v), 4, c.stroke_width(2))),
            )?;
        }
        Ok(())
    })
}

/// Bars of the mean with ±std error bars (Figs 5, 11); for a chart of the standard deviations
/// alone (Figs 6, 12) pass `(name, std, 0.0)`. Bars start at 0; each carries its value.
/// Groups with a non-finite mean are named but left empty; a non-finite std draws no error bar.
pub fn plot_mean_std(
    out: &Path,
    title: &str,
    y_label: &str,
    groups: &[(&str, f64, f64)],
) -> Result<(), PlotError> {
    let names: Vec<&str> = groups.iter().map(|(n, _, _)| *n).collect();
    let err = |s: f64| if s.is_finite() { s.abs() } else { 0.0 };
    let values = groups
        .iter()
        .filter(|g| g.1.is_finite())
        .flat_map(|&(_, m, s)| [0.0, m - err(s), m + err(s)]);
    let range = extent(values, false).map(|(lo, hi)| (lo, hi + 0.08 * (hi - lo))); // room for the value text
    render(out, (900, 560), |root| {
        let body = root.titled(title, TITLE)?;
        let Some(range) = range else {
            return no_data(&body);
        };
        let mut chart = category_chart(&body, &names, padded(range, false), y_label)?;
        for (i, &(name, m, s)) in groups.iter().enumerate().filter(|(_, g)| g.1.is_finite()) {
            let (c, x, e) = (algorithm_colour(name), i as f64, err(s));
            chart.draw_series([Rectangle::new(
                [(x - 0.3, 0.0), (x + 0.3, m)],
                c.mix(0.8).filled(),
            )])?;
            if e > 0.0 {
                let line = |a: (f64, f64), b: (f64, f64)| {
                    PathElement::new(vec![a, b], BLACK.stroke_width(2))
                };
                chart.draw_series([
                    line((x, m - e), (x, m + e)),
                    line((x - 0.12, m - e), (x + 0.12, m - e)),
                    line((x - 0.12, m + e), (x + 0.12, m + e)),
                ])?;
            }
            let text = Text::new(
                format!("{m:.4}"),
                (x, m.max(m + e)),
                TextStyle::from(LABEL.into_font()).pos(Pos::new(HPos::Center, VPos::Bottom)),
            );
            chart.draw_series([text])?;
        }
        Ok(())
    })
}

// plotters draws SVG text at 1/1.24 of these sizes.

mod canvas;
mod run;
pub use run::{RunFigure, plot_run, status_colour};
#[cfg(test)]
mod tests;

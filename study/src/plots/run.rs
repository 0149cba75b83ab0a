//! The picture of one run of the system: the map (driven trajectory, obstacle trails, the last
//! obstacle set, a few planned paths fading with age, start, goals, contacts) above a timeline
//! of the snapshot → path latency, the robot's clearance and the path status.

use super::canvas::{
    AXIS, LABEL, Mark, OBSTACLE, draw_legend, equal_aspect, extent, map_builder, padded, render,
    with_legend,
};
use super::{PlotError, ViewBox};
use ipc_types::{
    Disc, PATH_EVADE, PATH_NO_PATH, PATH_OK, PATH_STALE, PATH_STANDOFF, PATH_UNSAFE, Point2,
    path_status_name,
};
use plotters::prelude::*;
use std::path::Path;

/// The colour of a `PATH_*` status, in this picture and in the recorder's Foxglove drawing.
pub fn status_colour(status: u32) -> RGBColor {
    match status {
        PATH_OK => RGBColor(0, 158, 115),
        PATH_UNSAFE => RGBColor(230, 25, 25),
        PATH_NO_PATH => RGBColor(128, 0, 0),
        PATH_STALE => RGBColor(128, 128, 128),
        PATH_STANDOFF => RGBColor(230, 159, 0),
        PATH_EVADE => RGBColor(153, 51, 204),
        _ => BLACK,
    }
}

/// Everything [`plot_run`] draws; times in seconds from the start of the run.
#[derive(Debug, Clone, Default)]
pub struct RunFigure {
    /// The title.
    pub title: String,
    /// The last obstacle set.
    pub obstacles: Vec<Disc>,
    /// Each obstacle's centre over time.
    pub trails: Vec<Vec<Point2>>,
    /// The robot's ground-truth positions.
    pub trajectory: Vec<Point2>,
    /// A few planned paths, oldest first (drawn fainter the older), with their status.
    pub paths: Vec<(u32, Vec<Point2>)>,
    /// Where the robot started.
    pub start: Option<Point2>,
    /// Every goal it was sent to.
    pub goals: Vec<Point2>,
    /// Where a ground-truth contact began.
    pub contacts: Vec<Point2>,
    /// `(t, ms)`: snapshot published → path published, per path.
    pub latency_ms: Vec<(f64, f64)>,
    /// The planner's budget (ms), drawn as a line.
    pub budget_ms: Option<f64>,
    /// `(t, m)`: the robot disc's ground-truth clearance to the nearest obstacle.
    pub clearance_m: Vec<(f64, f64)>,
    /// `(t, status)` per path.
    pub statuses: Vec<(f64, u32)>,
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws `fig` into the SVG file `out` (1000 × 1280 px).
pub fn plot_run(out: &Path, fig: &RunFigure) -> Result<(), PlotError> {
    let mut pts: Vec<Point2> = fig.trajectory.clone();
    pts.extend(fig.trails.iter().flatten());
    pts.extend(fig.paths.iter().flat_map(|(_, p)| p.iter()));
    pts.extend(fig.start.iter().chain(&fig.goals));
    let view = ViewBox::fit(&pts, &fig.obstacles, 0.5);
    let legend: Vec<(String, Mark)> = vec![
        ("driven".into(), Mark::Line(BLACK)),
        (
            "planned (older fainter)".into(),
            Mark::Line(status_colour(PATH_OK)),
        ),
        ("obstacle trail".into(), Mark::Line(OBSTACLE)),
        (
            "obstacle (last)".into(),
            Mark::Fill(RGBColor(204, 153, 153)),
        ),
        ("start".into(), Mark::Start),
        ("goal".into(), Mark::Goal),
        ("contact".into(), Mark::Cross(RGBColor(230, 25, 25))),
    ];
    let t_end = [&fig.latency_ms, &fig.clearance_m]
        .iter()
        .flat_map(|s| s.iter().map(|p| p.0))
        .chain(fig.statuses.iter().map(|s| s.0))
        .fold(1.0f64, |a, t| if t.is_finite() { a.max(t) } else { a });
    render(out, (1000, 1280), |root| {
        let (top, bottom) = root.split_vertically(760);
        let (map_area, legend_area) = with_legend(&top, &fig.title, &legend)?;
        draw_legend(&legend_area, &legend)?;
        let (x, y) = equal_aspect(&map_area, view)?;
        let mut map = map_builder(&map_area).build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        map.configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style(LABEL)
            .axis_desc_style(AXIS)
            .light_line_style(WHITE)
            .draw()?;
        for d in fig
            .obstacles
            .iter()
            .filter(|d| d.r > 0.0 && d.r.is_finite())
        {
            let ring: Vec<(f64, f64)> = (0..72)
                .map(|k| k as f64 * std::f64::consts::TAU / 72.0)
                .map(|a| (d.x + d.r * a.cos(), d.y + d.r * a.sin()))
                .collect();
            map.draw_series(std::iter::once(Polygon::new(
                ring,
                OBSTACLE.mix(0.4).filled(),
            )))?;
        }
        for trail in &fig.trails {
            map.draw_series(LineSeries::new(
                trail.iter().map(|p| (p.x, p.y)),
                OBSTACLE.stroke_width(1),
            ))?;
        }
        let n = fig.paths.len().max(1) as f64;
        for (i, (status, path)) in fig.paths.iter().enumerate() {
            let alpha = 0.2 + 0.7 * (i as f64 + 1.0) / n;
            let style = status_colour(*status).mix(alpha).stroke_width(2);
            map.draw_series(LineSeries::new(path.iter().map(|p| (p.x, p.y)), style))?;
        }
        map.draw_series(LineSeries::new(
            fig.trajectory.iter().map(|p| (p.x, p.y)),
            BLACK.stroke_width(3),
        ))?;
        if let Some(s) = fig.start {
            map.draw_series(std::iter::once(TriangleMarker::new(
                (s.x, s.y),
                9,
                BLACK.filled(),
            )))?;
        }
        map.draw_series(
            fig.goals
                .iter()
                .map(|g| Circle::new((g.x, g.y), 7, BLACK.filled())),
        )?;
        map.draw_series(
            fig.contacts
                .iter()
                .map(|c| Cross::new((c.x, c.y), 7, RGBColor(230, 25, 25).stroke_width(3))),
        )?;
        let rows = bottom.split_evenly((3, 1));
        let x_range = (0.0, t_end * 1.02);
        let mut lat = strip(
            &rows[0],
            x_range,
            series_range(&fig.latency_ms, fig.budget_ms),
            "latency (ms)",
            false,
        )?;
        lat.draw_series(LineSeries::new(
            fig.latency_ms.iter().copied(),
            RGBColor(0, 114, 178).stroke_width(2),
        ))?;
        if let Some(b) = fig.budget_ms {
            lat.draw_series(DashedLineSeries::new(
                [(0.0, b), (x_range.1, b)],
                6,
                4,
                BLACK.stroke_width(1),
            ))?;
        }
        let mut clr = strip(
            &rows[1],
            x_range,
            series_range(&fig.clearance_m, Some(0.0)),
            "clearance (m)",
            false,
        )?;
        clr.draw_series(LineSeries::new(
            fig.clearance_m.iter().copied(),
            BLACK.stroke_width(2),
        ))?;
        clr.draw_series(DashedLineSeries::new(
            [(0.0, 0.0), (x_range.1, 0.0)],
            6,
            4,
            RGBColor(230, 25, 25).stroke_width(1),
        ))?;
        let mut st = strip(&rows[2], x_range, (-0.5, 5.5), "path status", true)?;
        st.draw_series(
            fig.statuses
                .iter()
                .map(|&(t, s)| Circle::new((t, f64::from(s)), 3, status_colour(s).filled())),
        )?;
        Ok(())
    })
}

fn series_range(points: &[(f64, f64)], include: Option<f64>) -> (f64, f64) {
    let r = extent(points.iter().map(|p| p.1).chain(include), false).unwrap_or((0.0, 1.0));
    padded(r, false)
}

/// One timeline row: time on x; with `status` the y axis names the `PATH_*` codes.
fn strip<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    x: (f64, f64),
    y: (f64, f64),
    y_label: &str,
    status: bool,
) -> Result<Chart<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .margin_right(40)
        .x_label_area_size(38)
        .y_label_area_size(110)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let name = |v: &f64| {
        let i = v.round();
        if (v - i).abs() < 1e-6 && i >= 0.0 {
            path_status_name(i as u32).unwrap_or("").to_string()
        } else {
            String::new()
        }
    };
    let mut mesh = chart.configure_mesh();
    mesh.x_desc("time (s)")
        .y_desc(y_label)
        .label_style(LABEL)
        .axis_desc_style(AXIS)
        .light_line_style(WHITE)
        .y_labels(5);
    if status {
        mesh.y_labels(6).y_label_formatter(&name);
    }
    mesh.draw()?;
    Ok(chart)
}

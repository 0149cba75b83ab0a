//! Drawing helpers behind the figure functions: the canvas, legends, axes and their ranges.

use super::{PlotError, ViewBox, algorithm_colour};
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

pub(super) const TITLE: (&str, u32) = ("sans-serif", 27);
pub(super) const LABEL: (&str, u32) = ("sans-serif", 18);
pub(super) const AXIS: (&str, u32) = ("sans-serif", 20);
pub(super) const OBSTACLE: RGBColor = RGBColor(128, 0, 0); // the paper's maroon blocks

pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(super) type DrawResult<T = ()> = Result<T, DrawingAreaErrorKind<std::io::Error>>;

/// How a legend entry is drawn.
pub(super) enum Mark {
    Line(RGBColor),
    Dashed(RGBColor),
    Fill(RGBColor),
    Start,
    Goal,
    Cross(RGBColor),
}

/// Renders `draw` on a white canvas of `size` pixels, then writes the SVG to `out`.
pub(super) fn render(
    out: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> DrawResult,
) -> Result<(), PlotError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        let to_err = |e: DrawingAreaErrorKind<std::io::Error>| PlotError::Draw(e.to_string());
        root.fill(&WHITE).map_err(to_err)?;
        draw(&root).map_err(to_err)?;
        root.present().map_err(to_err)?;
    }
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|source| PlotError::Io {
            path: dir.into(),
            source,
        })?;
    }
    std::fs::write(out, svg).map_err(|source| PlotError::Io {
        path: out.into(),
        source,
    })
}

pub(super) fn line_chart(
    out: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(&str, &[(f64, f64)])],
    log_y: bool,
) -> Result<(), PlotError> {
    let keep = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite() && (!log_y || y > 0.0);
    let clean: Vec<(&str, Vec<(f64, f64)>)> = series
        .iter()
        .map(|(n, pts)| (*n, pts.iter().copied().filter(keep).collect()))
        .collect();
    let legend: Vec<(String, Mark)> = series
        .iter()
        .map(|(n, _)| (n.to_string(), Mark::Line(algorithm_colour(n))))
        .collect();
    let all = || clean.iter().flat_map(|(_, p)| p.iter().copied());
    let ranges = extent(all().map(|p| p.0), false).zip(extent(all().map(|p| p.1), log_y));
    render(out, (900, 560), |root| {
        let (chart_area, legend_area) = with_legend(root, title, &legend)?;
        draw_legend(&legend_area, &legend)?;
        let Some((xr, yr)) = ranges else {
            return no_data(&chart_area);
        };
        let (x, y) = (padded(xr, false), padded(yr, log_y));
        if log_y {
            // plotters' own log ticks are powers of ten only, often a single label.
            let (ticks, decimals) = log_ticks(y);
            let fmt = |v: &f64| format!("{v:.decimals$}");
            draw_lines(
                &chart_area,
                x,
                (y.0..y.1).log_scale().with_key_points(ticks),
                [x_label, y_label],
                &clean,
                Some(&fmt),
            )
        } else {
            draw_lines(&chart_area, x, y.0..y.1, [x_label, y_label], &clean, None)
        }
    })
}

pub(super) fn draw_lines<Y>(
    area: &Area,
    x: (f64, f64),
    y: Y,
    [x_label, y_label]: [&str; 2],
    series: &[(&str, Vec<(f64, f64)>)],
    y_format: Option<&dyn Fn(&f64) -> String>,
) -> DrawResult
where
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x.0..x.1, y)?;
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .label_style(LABEL)
        .axis_desc_style(AXIS)
        .light_line_style(WHITE);
    if let Some(f) = y_format {
        mesh.y_label_formatter(f);
    }
    mesh.draw()?;
    for (name, pts) in series {
        let c = algorithm_colour(name);
        chart.draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))?;
        if pts.len() == 1 {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))?;
        }
    }
    Ok(())
}

/// A chart with one x slot per group name (at 0, 1, …), labelled by the names.
pub(super) fn category_chart<'a, 'b>(
    area: &'a Area<'b>,
    names: &[&str],
    y: (f64, f64),
    y_label: &str,
) -> DrawResult<ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let n = names.len().max(1) as f64;
    // Asking plotters for exactly n labels on [-0.5, n - 0.5] makes its tick step 1, so the
    // labels fall on the slots (the SVG tests check that every name is drawn).
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(75)
        .build_cartesian_2d(-0.5..n - 0.5, y.0..y.1)?;
    let name_of = |v: &f64| {
        let i = v.round();
        let hit = (v - i).abs() < 1e-6 && i >= 0.0 && (i as usize) < names.len();
        if hit {
            names[i as usize].to_string()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(names.len().max(1))
        .x_label_formatter(&name_of)
        .y_desc(y_label)
        .label_style(LABEL)
        .axis_desc_style(AXIS)
        .light_line_style(WHITE)
        .draw()?;
    Ok(chart)
}

/// Title on top, then the plot on the left and a legend panel sized to the longest label.
pub(super) fn with_legend<'b>(
    root: &Area<'b>,
    title: &str,
    legend: &[(String, Mark)],
) -> DrawResult<(Area<'b>, Area<'b>)> {
    let body = root.titled(title, TITLE)?;
    let longest = legend
        .iter()
        .map(|(l, _)| l.chars().count())
        .max()
        .unwrap_or(0) as u32;
    let width = (60 + 8 * longest).clamp(110, 280);
    let (w, _) = body.dim_in_pixel();
    Ok(body.split_horizontally(w.saturating_sub(width)))
}

pub(super) fn draw_legend(area: &Area, entries: &[(String, Mark)]) -> DrawResult {
    for (i, (label, mark)) in entries.iter().enumerate() {
        let y = 30 + 24 * i as i32;
        match mark {
            Mark::Line(c) => {
                area.draw(&PathElement::new(vec![(6, y), (36, y)], c.stroke_width(3)))?
            }
            Mark::Dashed(c) => {
                area.draw(&PathElement::new(vec![(6, y), (16, y)], c.stroke_width(2)))?;
                area.draw(&PathElement::new(vec![(26, y), (36, y)], c.stroke_width(2)))?;
            }
            Mark::Fill(c) => area.draw(&Rectangle::new([(12, y - 7), (30, y + 7)], c.filled()))?,
            Mark::Start => area.draw(&TriangleMarker::new((21, y), 8, BLACK.filled()))?,
            Mark::Goal => area.draw(&Circle::new((21, y), 6, BLACK.filled()))?,
            Mark::Cross(c) => area.draw(&Cross::new((21, y), 6, c.stroke_width(3)))?,
        }
        area.draw(&Text::new(
            label.clone(),
            (44, y),
            TextStyle::from(LABEL.into_font()).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

pub(super) fn no_data(area: &Area) -> DrawResult {
    let (w, h) = area.dim_in_pixel();
    let style = TextStyle::from(AXIS.into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    area.draw(&Text::new("no data", (w as i32 / 2, h as i32 / 2), style))
}

/// The chart layout of [`super::plot_paths`], shared with [`equal_aspect`] which measures it.
pub(super) fn map_builder<'a, 'b>(area: &'a Area<'b>) -> ChartBuilder<'a, 'a, SVGBackend<'b>> {
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(55);
    builder
}

/// Widens the view on one axis so that one metre spans the same pixels on both axes.
pub(super) fn equal_aspect(area: &Area, view: ViewBox) -> DrawResult<((f64, f64), (f64, f64))> {
    let (x, y) = ((view.x[0], view.x[1]), (view.y[0], view.y[1]));
    let probe = map_builder(area).build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let (pw, ph) = probe.plotting_area().dim_in_pixel();
    let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
    let scale = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph); // metres per pixel
    let grow = |(lo, hi): (f64, f64), px: f64| {
        let (mid, half) = ((lo + hi) / 2.0, scale * px / 2.0);
        (mid - half, mid + half)
    };
    Ok((grow(x, pw), grow(y, ph)))
}

/// Ticks for a log axis over `(lo, hi)` (0 < lo < hi) and the decimals to print them with:
/// m·10ᵏ for m in {1}, then {1, 2, 5}, then 1..9, the first giving at least 4 ticks; for a
/// range too narrow for that, linear ticks at a 1-2-5 step.
pub(super) fn log_ticks((lo, hi): (f64, f64)) -> (Vec<f64>, usize) {
    let decimals = |step: f64| (-step.log10().floor()).max(0.0) as usize;
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    for mantissas in [
        &[1.0][..],
        &[1.0, 2.0, 5.0],
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
    ] {
        let ticks: Vec<(f64, usize)> = (k0..=k1)
            .flat_map(|k| {
                mantissas
                    .iter()
                    .map(move |m| (m * 10f64.powi(k), decimals(10f64.powi(k))))
            })
            .filter(|(v, _)| (lo..=hi).contains(v))
            .collect();
        if ticks.len() >= 4 {
            let d = ticks.iter().map(|t| t.1).max().unwrap_or(0);
            return (ticks.into_iter().map(|t| t.0).collect(), d);
        }
    }
    let raw = (hi - lo) / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p);
    let first = (lo / step).ceil() as i64;
    let ticks = (first..)
        .map(|i| i as f64 * step)
        .take_while(|v| *v <= hi)
        .collect();
    (ticks, decimals(step))
}

/// (min, max) of the finite values (positive only if `log`), `None` if there are none.
pub(super) fn extent(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A 5 % margin around `(lo, hi)` (multiplicative on a log axis); a point range gets a width.
pub(super) fn padded((lo, hi): (f64, f64), log: bool) -> (f64, f64) {
    if log {
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo / 2.0, hi * 2.0)
        };
        let f = (hi / lo).powf(0.05);
        return (lo / f, hi * f);
    }
    let width = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    (lo - 0.05 * width, hi + 0.05 * width)
}

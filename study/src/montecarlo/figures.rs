//! The SVG figures of one mode (the paper's Figs 2–13) into `DIR/figures/`.

use crate::trial::TrialDraw;
use std::path::Path;

use ipc_types::{Disc, Point2};
use planner::exact::shortest_path;

use super::config::Mode;
use super::runner::ModeResult;
use super::summary::ModeStats;
use crate::plots::{PlotError, ViewBox, plot_boxes, plot_convergence, plot_mean_std, plot_paths};

/// One written figure: its file name inside `figures/` and a caption for the report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Figure {
    /// File name, e.g. `static_paths.svg`.
    pub file: String,
    /// What it shows, and which of the paper's figures it corresponds to.
    pub caption: String,
}

/// Arc step (m) when drawing the exact path's boundary arcs.
const ARC_STEP: f64 = 0.05;

/// Writes every figure of `result` into `dir` (the `figures/` folder); `clearance` is the
/// obstacle inflation of the mode's planner, `figure_trial` the trial drawn.
pub fn write_figures(
    dir: &Path,
    result: &ModeResult,
    stats: &ModeStats,
    clearance: f64,
    figure_trial: usize,
) -> Result<Vec<Figure>, PlotError> {
    let mode = result.mode;
    let m = mode.name();
    let (fig_paths, fig_conv, figs_box_len, figs_box_dur, fig_mean, fig_std) = match mode {
        Mode::Static => ("2", "3", "4", "7", "5", "6"),
        Mode::Dynamic => ("8", "9", "10", "13", "11", "12"),
    };
    let mut out = Vec::new();
    let mut add = |file: String, caption: String| {
        out.push(Figure { file, caption });
    };

    // Paths (or driven trajectories) of the figure trial.
    let (start, goal) = result
        .scenario
        .trial_endpoints(figure_trial as u64, clearance);
    let inflated: Vec<Disc> = result
        .scenario
        .obstacles
        .iter()
        .map(|d| d.inflated(clearance))
        .collect();
    let exact: Option<Vec<Point2>> = shortest_path(start, goal, &inflated)
        .ok()
        .flatten()
        .map(|sp| sp.points(ARC_STEP));
    let named: Vec<(&str, &[Point2])> = result
        .figures
        .iter()
        .map(|(c, f)| (c.name(), f.path.as_slice()))
        .collect();
    let (obstacles, when) = match (mode, result.figures.first()) {
        (Mode::Dynamic, Some((c, f))) => (
            f.obstacles.clone(),
            format!(", obstacles at t = {:.1} s (end of {c})", f.end_time_s),
        ),
        _ => (result.scenario.obstacles.clone(), String::new()),
    };
    let all_points: Vec<Point2> = named
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .chain([start, goal])
        .collect();
    let view = ViewBox::fit(&all_points, &obstacles, 0.5);
    let what = match mode {
        Mode::Static => "planned paths",
        Mode::Dynamic => "driven trajectories",
    };
    let file = format!("{m}_paths.svg");
    plot_paths(
        &dir.join(&file),
        &format!("{m}: {what}, trial {figure_trial}{when}"),
        view,
        &obstacles,
        start,
        goal,
        &named,
        exact.as_deref(),
    )?;
    add(
        file,
        format!(
            "{what} of every algorithm in trial {figure_trial}, exact shortest path dashed (paper Fig. {fig_paths})"
        ),
    );

    let curves: Vec<(&str, &[(f64, f64)])> = result
        .figures
        .iter()
        .map(|(c, f)| (c.name(), f.convergence.as_slice()))
        .collect();
    let file = format!("{m}_convergence.svg");
    let plan = if mode == Mode::Static {
        "plan"
    } else {
        "first replan"
    };
    plot_convergence(
        &dir.join(&file),
        &format!("{m}: convergence, trial {figure_trial} ({plan})"),
        &curves,
        "objective evaluations",
        true,
    )?;
    add(
        file,
        format!(
            "best cost against evaluations, trial {figure_trial}, {plan} (paper Fig. {fig_conv})"
        ),
    );

    let values = |f: fn(&super::record::TrialRecord) -> f64| -> Vec<(&'static str, Vec<f64>)> {
        stats
            .algorithms
            .iter()
            .map(|a| (a.contender.name(), result.of(a.contender).map(f).collect()))
            .collect()
    };
    let boxes = [
        (
            "length",
            "path length (m)",
            values(|r| r.length),
            format!(" (paper Fig. {figs_box_len})"),
        ),
        (
            "duration",
            "travel duration (s)",
            values(|r| r.duration),
            format!(" (paper Fig. {figs_box_dur})"),
        ),
        (
            "gap",
            "gap to the exact shortest path",
            values(|r| r.gap.unwrap_or(f64::NAN)),
            String::new(),
        ),
    ];
    for (key, label, groups, paper) in &boxes {
        let groups: Vec<(&str, &[f64])> = groups.iter().map(|(n, v)| (*n, v.as_slice())).collect();
        let file = format!("{m}_{key}_box.svg");
        plot_boxes(
            &dir.join(&file),
            &format!("{m}: {label} over the trials"),
            label,
            &groups,
        )?;
        add(file, format!("box plot of {label} over the trials{paper}"));
    }

    for (key, label, pick) in [
        ("length", "path length (m)", 0),
        ("duration", "travel duration (s)", 1),
    ] {
        let s = |a: &super::summary::AlgorithmStats| if pick == 0 { a.length } else { a.duration };
        let means: Vec<(&str, f64, f64)> = stats
            .algorithms
            .iter()
            .map(|a| (a.contender.name(), s(a).mean, s(a).std))
            .collect();
        let stds: Vec<(&str, f64, f64)> = stats
            .algorithms
            .iter()
            .map(|a| (a.contender.name(), s(a).std, 0.0))
            .collect();
        let paper = |n: &str| {
            if pick == 0 {
                format!(" (paper Fig. {n})")
            } else {
                String::new()
            }
        };
        let file = format!("{m}_{key}_mean.svg");
        plot_mean_std(
            &dir.join(&file),
            &format!("{m}: mean {label} ± std"),
            label,
            &means,
        )?;
        add(
            file,
            format!(
                "mean {label} with ± one standard deviation{}",
                paper(fig_mean)
            ),
        );
        let file = format!("{m}_{key}_std.svg");
        plot_mean_std(
            &dir.join(&file),
            &format!("{m}: standard deviation of {label}"),
            label,
            &stds,
        )?;
        add(
            file,
            format!("standard deviation of {label}{}", paper(fig_std)),
        );
    }
    Ok(out)
}

//! Look at a run: the picture of a recording (`replay FILE --svg OUT`, `launch --svg OUT`),
//! drawn by `study::plots::plot_run`.
//!
//! From the recording: the robot's ground-truth trajectory and its start, every goal it was
//! given, each obstacle's trail and the last obstacle set, [`PATHS_SHOWN`] final paths spread
//! evenly over the run (older ones fainter), and a cross where a ground-truth contact began
//! (the `COLLIDING` bit rising). Below it, against time since the first message: the
//! snapshot → path latency of every path with the planner's budget, the robot disc's
//! ground-truth clearance (distance to the nearest obstacle of the newest snapshot, less its
//! radius and the robot's [`ROBOT_RADIUS_M`]), and each path's status.

use std::path::Path;

use anyhow::{Context, Result};
use ipc_types::{Disc, PATH_PHASE_EARLY, Point2, ROBOT_COLLIDING};
use study::plots::{RunFigure, plot_run};

use crate::record::file::Recording;
use crate::record::wire::Msg;

pub use crate::record::foxglove::ROBOT_RADIUS_M;

/// Planned paths drawn on the map.
pub const PATHS_SHOWN: usize = 6;

/// The figure of `rec`.
pub fn figure(rec: &Recording, title: &str) -> RunFigure {
    let t0 = rec
        .messages
        .iter()
        .map(|m| m.msg.header().stamp_ns)
        .min()
        .unwrap_or(0);
    let t = |ns: u64| ns.saturating_sub(t0) as f64 * 1e-9;
    let mut fig = RunFigure {
        title: title.to_string(),
        ..RunFigure::default()
    };
    let mut current: Vec<Disc> = Vec::new();
    let mut finals = Vec::new();
    let mut colliding = false;
    let add_goal = |fig: &mut RunFigure, g: Point2| {
        if g.x.is_finite() && g.y.is_finite() && !fig.goals.iter().any(|q| q.dist(g) < 1e-6) {
            fig.goals.push(g);
        }
    };
    // Ordered by stamp, so a state is judged against the newest snapshot published before it.
    let mut messages: Vec<&Msg> = rec
        .messages
        .iter()
        .map(|m| &m.msg)
        .filter(|m| m.validate(u64::MAX).is_ok())
        .collect();
    messages.sort_by_key(|m| m.header().stamp_ns);
    for msg in messages {
        match msg {
            Msg::Obstacles(s) => {
                current = s.discs().collect();
                for (i, d) in current.iter().enumerate() {
                    if fig.trails.len() <= i {
                        fig.trails.push(Vec::new());
                    }
                    fig.trails[i].push(Point2::new(d.x, d.y));
                }
            }
            Msg::RobotState(s) => {
                let p = Point2::new(s.truth.x, s.truth.y);
                fig.start.get_or_insert(p);
                fig.trajectory.push(p);
                if let Some(g) = s.goal() {
                    add_goal(&mut fig, g);
                }
                let now = s.has(ROBOT_COLLIDING);
                if now && !colliding {
                    fig.contacts.push(p);
                }
                colliding = now;
                let clearance = current
                    .iter()
                    .map(|d| p.dist(Point2::new(d.x, d.y)) - d.r - ROBOT_RADIUS_M)
                    .fold(f64::INFINITY, f64::min);
                if clearance.is_finite() {
                    fig.clearance_m.push((t(s.header.stamp_ns), clearance));
                }
            }
            Msg::Path(p) => {
                let at = t(p.header.stamp_ns);
                fig.latency_ms.push((
                    at,
                    p.header.stamp_ns.saturating_sub(p.obstacles_stamp_ns) as f64 * 1e-6,
                ));
                fig.statuses.push((at, p.status));
                fig.budget_ms.get_or_insert(p.budget_ns as f64 * 1e-6);
                if p.phase != PATH_PHASE_EARLY && p.count >= 2 {
                    finals.push((p.status, p.points().collect::<Vec<_>>()));
                }
            }
            Msg::Goal(g) => add_goal(&mut fig, g.point()),
        }
    }
    fig.obstacles = current;
    fig.paths = spread(finals, PATHS_SHOWN);
    fig
}

/// Up to `k` items spread evenly over `items`, always including the last.
fn spread<T>(items: Vec<T>, k: usize) -> Vec<T> {
    let n = items.len();
    if n <= k {
        return items;
    }
    let pick: Vec<usize> = (1..=k).map(|j| j * (n - 1) / k).collect();
    items
        .into_iter()
        .enumerate()
        .filter(|(i, _)| pick.contains(i))
        .map(|(_, x)| x)
        .collect()
}

/// Draws `rec` into the SVG file `out`; returns a line saying what was drawn.
pub fn draw(rec: &Recording, out: &Path, title: &str) -> Result<String> {
    let fig = figure(rec, title);
    plot_run(out, &fig).with_context(|| format!("draw {}", out.display()))?;
    Ok(format!(
        "wrote {}: {} robot states, {} paths ({} drawn), {} obstacles, {} contacts",
        out.display(),
        fig.trajectory.len(),
        fig.statuses.len(),
        fig.paths.len(),
        fig.obstacles.len(),
        fig.contacts.len()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_keeps_the_last_and_k_items() {
        let v: Vec<usize> = (0..100).collect();
        let s = spread(v, 6);
        assert_eq!(s.len(), 6);
        assert_eq!(s.last(), Some(&99));
        assert!(s.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(spread(vec![1, 2], 6), vec![1, 2]);
    }
}

//! The paper's Monte Carlo comparison, measured against the exact shortest path: what the
//! `montecarlo` command runs. It starts no process and touches no IPC: every trial drives the
//! pure libraries (`planner`, the `robot-sim` and `obstacle-feed` libraries) on a simulated
//! clock.
//!
//! - [`trial`]: the start/goal draw of trial `k` (SPEC §1);
//! - [`closed_loop`]: the three daemons' pure cores on a simulated clock;
//! - [`montecarlo`]: configuration, static and dynamic trials, the runner, records, summaries,
//!   the report and its figures;
//! - [`stats`]: the Wilcoxon rank-sum test as MATLAB's `ranksum` (SPEC §7);
//! - [`plots`]: the SVG figures (paths, convergence, box plots, mean ± std);
//! - [`worlds`]: the random-world benchmark (issue 12);
//! - [`hindsight`]: the shortest contact-free trip with full foresight, a yardstick for the
//!   dynamic study.
//!
//! The flags the two binaries share (budgets, population size) are in `src/bin/common/cli.rs`,
//! outside the library: the library parses no command line.

pub mod closed_loop;
pub mod hindsight;
pub mod montecarlo;
pub mod plots;
pub mod stats;
pub mod trial;
pub mod worlds;

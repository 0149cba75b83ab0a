//! The pure planning core of the replanning service.
//!
//! - [`path`]: the paper's path model (not-a-knot spline through handling points, cost eq 31,
//!   travel duration eq 32, exact clearance).
//! - [`optim`]: one small `Optimizer` trait, one driver, and the six optimizers.
//! - [`exact`]: the exact shortest path among discs (tangent visibility graph + Dijkstra).
//! - [`plan`]: the [`Planner`]: one path per call on a world snapshot (paper and refined
//!   variants, warm start from the previous call).
//! - [`replan`]: the [`Replanner`]: what the planner daemon knows and decides between
//!   wake-ups (last good inputs, whether to plan, the deadline policy, the motion margin,
//!   which message to publish). The daemon and the dynamic Monte Carlo study both drive it.
//! - [`worlds`]: seeded random worlds for benchmarks and property tests.
//!
//! Nothing in this crate logs, touches iceoryx2 or parses a command line (it depends on no
//! such crate; `.ci/run` also greps for it). Only the optimizer driver and the planner read
//! the clock, for time budgets.

pub mod exact;
pub mod optim;
pub mod path;
pub mod plan;
pub mod replan;
pub mod worlds;

pub use plan::{Plan, PlanError, Planner, PlannerConfig, RefinedOptions, Variant, World};
pub use replan::Replanner;

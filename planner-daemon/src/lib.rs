//! Path planning core of the replanning service.
//!
//! - [`path`]: the paper's path model (not-a-knot spline through handling points, cost eq 31,
//!   travel duration eq 32, exact clearance).
//! - [`optim`]: one small `Optimizer` trait, one driver, and the six optimizers.
//! - [`exact`]: the exact shortest path among discs (tangent visibility graph + Dijkstra).
//! - [`planner`]: the pure planner (paper and refined variants, warm start).
//!
//! Nothing in this library logs, touches iceoryx2 or reads the clock, except the optimizer
//! driver and the planner, which own the time budget.

pub mod cli;
pub mod exact;
pub mod optim;
pub mod path;
pub mod planner;

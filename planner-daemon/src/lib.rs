//! Path planning core of the replanning service.
//!
//! - [`path`]: the paper's path model (not-a-knot spline through handling points, cost eq 31,
//!   travel duration eq 32, exact clearance).
//! - [`optim`]: one small `Optimizer` trait, one driver, and the six optimizers.
//! - [`exact`]: the exact shortest path among discs (tangent visibility graph + Dijkstra).
//! - [`planner`]: the pure planner (paper and refined variants, warm start).
//! - [`ipc`]: pure conversions between the messages and the planner's types, and the
//!   `PlannedPath` a cycle publishes (status rules).
//! - [`daemon`]: the `planner-daemon` binary's command line, its pure replanning state and its
//!   iceoryx2 loop.
//!
//! Nothing in this library logs, touches iceoryx2 or reads the clock, except the optimizer
//! driver and the planner, which own the time budget, and [`daemon`], the daemon's node.

pub mod daemon;
pub mod exact;
pub mod ipc;
pub mod optim;
pub mod path;
pub mod planner;

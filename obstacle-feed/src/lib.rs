//! Seeded obstacle motion (SPEC §6) and the obstacle feed daemon.
//!
//! - [`motion`] is pure: [`motion::ObstacleField::step`] advances one period when the
//!   caller says so, and every random draw comes from a seed;
//! - [`config`] turns the command line into a validated [`config::FeedConfig`] (pure apart
//!   from reading the scenario file);
//! - [`node`] is the daemon: the only module that touches iceoryx2, the clock and signals.

pub mod config;
pub mod motion;
pub mod node;

pub use motion::{Dynamics, ExtraObstaclesError, MotionError, ObstacleField, extra_obstacles};

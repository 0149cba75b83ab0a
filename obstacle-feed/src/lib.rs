//! Seeded obstacle motion (SPEC §6).
//!
//! The library is pure: [`motion::ObstacleField::step`] advances one period when the
//! caller says so, and every random draw comes from a seed. The daemon owns clock and ports.

pub mod motion;

pub use motion::{Dynamics, ExtraObstaclesError, MotionError, ObstacleField, extra_obstacles};

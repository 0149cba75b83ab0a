//! Seeded obstacle motion (SPEC §6), pure: [`motion::ObstacleField::step`] advances one
//! period when the caller says so, every random draw comes from a seed, and
//! [`motion::ObstacleField::snapshot`] is the message the feed publishes. The daemon
//! (`src/bin/obstacle-feed/`: its command line and its node) owns the clock, the ports and
//! the logs.

pub mod motion;

pub use motion::{Dynamics, ExtraObstaclesError, MotionError, ObstacleField, extra_obstacles};

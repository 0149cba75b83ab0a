//! Differential wheeled mobile robot (DWMR): kinematics, odometry, path follower, collisions.
//!
//! Everything in this library is pure: time steps are passed in, randomness comes from
//! seeds, and nothing logs or touches IPC. [`sim::Sim`] is the whole simulator as a pure step
//! function. The daemon (`src/bin/robot-sim/`: its command line and its node) owns the clock,
//! the ports and the logs.

pub mod collision;
pub mod contact;
pub mod follower;
pub mod kinematics;
pub mod odometry;
pub mod safety;
pub mod sim;

pub use collision::{CollisionCounter, CollisionError, clearance};
pub use contact::{Contact, Doing};
pub use follower::{Command, Follower, FollowerError, FollowerParams};
pub use kinematics::{DiffDrive, DiffDriveError, Twist, WheelSpeeds};
pub use odometry::{EncoderError, EncoderNoise, Encoders, Odometry, OdometryError, WheelTicks};
pub use safety::{Caution, Limited, SafetyLayer, SafetyParams};
pub use sim::{Motion, Sim, SimError, SimParams, StopReason};

//! System harness shared by the end-to-end tests and the launch/soak/montecarlo tools.

pub mod hop;
pub mod launch;
pub mod montecarlo;
pub mod observer;
pub mod plots;
pub mod proc;
pub mod soak;
pub mod stats;
pub mod system;

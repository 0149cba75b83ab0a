//! What users run around the system, and the process supervision those tools share:
//!
//! - [`proc`]: child processes under a guard (killed and reaped on drop), bounded waits;
//! - [`system`]: the three daemons as children of one namespace and iceoryx2 domain;
//! - [`observer`]: a subscriber to every topic of a namespace, recording what it sees;
//! - [`launch`]: one trip of the system, a live line and a summary;
//! - [`soak`]: latency, resources and collisions under obstacle churn;
//! - [`hop`]: one IPC hop alone (ping-pong over the daemons' own transport);
//! - [`record`]: every topic of a namespace into an MCAP file (and reading it back);
//! - [`replay`]: a recording's obstacles and goals published again, on their timing;
//! - [`look`]: the picture of a run (trajectory, obstacles, paths, timeline) from a recording.

pub mod hop;
pub mod launch;
pub mod look;
pub mod observer;
pub mod proc;
pub mod record;
pub mod replay;
pub mod soak;
pub mod system;

//! End-to-end tests over the three real daemons, each test in its own iceoryx2 domain and
//! namespace. Every wait is bounded; every child is reaped by its guard.

mod support;

mod bad_input;
mod bad_messages;
mod bad_recordings;
mod bridge;
mod deploy;
mod faults;
mod hop;
mod launch;
mod python;
mod python_statuses;
mod record;
mod replay;
mod soak;
mod threats;
mod trip;
mod walled;

//! End-to-end tests over the three real daemons, each test in its own iceoryx2 domain and
//! namespace. Every wait is bounded; every child is reaped by its guard.

mod support;

mod launch;
mod soak;
mod trip;

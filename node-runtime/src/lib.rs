//! What every process of the system shares, so that no binary repeats it:
//!
//! - [`transport`]: the iceoryx2 plumbing (domains, nodes with signal handling and dead-node
//!   cleanup, [`transport::Topic`] to publish, [`transport::Inbox`] to receive, event
//!   wake-ups);
//! - [`cli`]: the command-line value parsers (points, vectors, bounded numbers, namespaces,
//!   prefixes) and the flags every daemon takes ([`cli::NodeArgs`]);
//! - [`exit`]: the exit-code convention of every binary (0 success or SIGINT/SIGTERM, 1 a
//!   failure at run time, 2 bad input: a flag, a scenario or configuration file) and the
//!   `main` of a daemon ([`exit::daemon_main`]), which also sets up logging.
//!
//! The pure libraries (`planner`, the `robot-sim` and `obstacle-feed` libraries) do not
//! depend on this crate: only binaries do.
#![allow(unsafe_code)] // removing a private domain's global segment (iceoryx2's testing API)

pub mod cli;
pub mod exit;
pub mod ranges;
pub mod transport;

pub use exit::{BadInput, daemon_main, exit_code, tool_main};
pub use transport::{
    Inbox, NodeOpenError, PrivateDomain, Svc, Topic, TopicOpenError, TopicSendError,
    iceoryx_config, open_node, unique_name,
};

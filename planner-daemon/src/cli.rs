//! Small parsers shared by the command-line tools (`plan`, the daemons, `montecarlo`): they
//! live in [`ipc_types::cli`], which every binary of the workspace uses.

pub use ipc_types::cli::{parse_point, parse_vector};

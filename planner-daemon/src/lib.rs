//! The command line shared by the planner daemon and the `plan` command: one definition of
//! every planner flag, so the two cannot drift ([`flags::PlannerFlags`]). The daemon's node
//! (iceoryx2 ports, the WaitSet loop, the logs) lives in its binary
//! (`src/bin/planner-daemon/`); every decision it makes is the pure [`planner::Replanner`]'s.

pub mod flags;

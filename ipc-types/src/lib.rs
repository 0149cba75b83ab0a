//! The replanning system's vocabulary.
//!
//! Plain world types shared by every crate ([`world`]), scenario files ([`scenario`]),
//! and (issue 3) the `#[repr(C)]` iceoryx2 messages and service names.
#![allow(unsafe_code)] // the ZeroCopySend derive expands to an `unsafe impl`

pub mod world;

pub use world::{Disc, Point2, Pose2};

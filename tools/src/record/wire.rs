//! The four message types as raw wire bytes: which topic each travels on, its iceoryx2 type
//! name and size, and the byte view the recorder stores and the replay publishes.
//!
//! Every message is `#[repr(C)]` with no implicit padding (the assertions below prove it: each
//! size is the sum of its fields' sizes) and made only of `u64`, `u32` and `f64`, for which
//! every bit pattern is valid. So a message's bytes are all initialised, and any byte string of
//! the right length is a message (which [`Msg::validate`] may still reject).

use core::mem::size_of;

use iceoryx2::prelude::ZeroCopySend;
use ipc_types::{
    Goal, Header, MAX_OBSTACLES, MAX_WAYPOINTS, Message, MessageError, ObstacleSnapshot,
    ObstacleWire, PlannedPath, PoseWire, RobotState,
};

const H: usize = size_of::<Header>();
const _: () = assert!(size_of::<Header>() == 16 && size_of::<ObstacleWire>() == 5 * 8);
const _: () = assert!(size_of::<PoseWire>() == 3 * 8);
const _: () = assert!(size_of::<ObstacleSnapshot>() == H + 4 + 4 + 8 + 8 + MAX_OBSTACLES * 40);
const _: () = assert!(size_of::<RobotState>() == H + 2 * 24 + 5 * 8 + 2 * 8 + 2 * 4 + 8);
const _: () =
    assert!(size_of::<PlannedPath>() == H + 5 * 8 + 4 * 8 + 4 * 8 + 6 * 4 + MAX_WAYPOINTS * 16);
const _: () = assert!(size_of::<Goal>() == H + 2 * 8);

/// The topic a message belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// `obstacles`: [`ObstacleSnapshot`].
    Obstacles,
    /// `robot_state`: [`RobotState`].
    RobotState,
    /// `path`: [`PlannedPath`].
    Path,
    /// `goal`: [`Goal`].
    Goal,
}

impl Kind {
    /// Every topic, in the order of `ipc_types::service::TOPICS`.
    pub const ALL: [Kind; 4] = [Kind::Obstacles, Kind::RobotState, Kind::Path, Kind::Goal];

    /// The topic name (last component of the service name).
    pub fn topic(self) -> &'static str {
        match self {
            Kind::Obstacles => ObstacleSnapshot::TOPIC,
            Kind::RobotState => RobotState::TOPIC,
            Kind::Path => PlannedPath::TOPIC,
            Kind::Goal => Goal::TOPIC,
        }
    }

    /// The kind of a topic name.
    pub fn from_topic(topic: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.topic() == topic)
    }

    /// The iceoryx2 type name this build uses, e.g. `replan::ObstacleSnapshot.v2`.
    pub fn type_name(self) -> &'static str {
        match self {
            Kind::Obstacles => iox_type_name::<ObstacleSnapshot>(),
            Kind::RobotState => iox_type_name::<RobotState>(),
            Kind::Path => iox_type_name::<PlannedPath>(),
            Kind::Goal => iox_type_name::<Goal>(),
        }
    }

    /// The message size in bytes.
    pub fn size(self) -> usize {
        match self {
            Kind::Obstacles => size_of::<ObstacleSnapshot>(),
            Kind::RobotState => size_of::<RobotState>(),
            Kind::Path => size_of::<PlannedPath>(),
            Kind::Goal => size_of::<Goal>(),
        }
    }
}

#[allow(unsafe_code)]
fn iox_type_name<T: ZeroCopySend>() -> &'static str {
    // SAFETY: this only reads the name; the layout promise the name stands for is made by the
    // type's own `ZeroCopySend` derive in ipc-types.
    unsafe { <T as ZeroCopySend>::type_name() }
}

/// One message of any of the four topics.
// By value on purpose: at most 2.6 kB, copied once per message, no allocation per message.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy)]
pub enum Msg {
    /// An obstacle snapshot.
    Obstacles(ObstacleSnapshot),
    /// A robot state.
    RobotState(RobotState),
    /// A planned path.
    Path(PlannedPath),
    /// A goal request.
    Goal(Goal),
}

impl Msg {
    /// Its topic.
    pub fn kind(&self) -> Kind {
        match self {
            Msg::Obstacles(_) => Kind::Obstacles,
            Msg::RobotState(_) => Kind::RobotState,
            Msg::Path(_) => Kind::Path,
            Msg::Goal(_) => Kind::Goal,
        }
    }

    /// Its header.
    pub fn header(&self) -> Header {
        match self {
            Msg::Obstacles(m) => m.header,
            Msg::RobotState(m) => m.header,
            Msg::Path(m) => m.header,
            Msg::Goal(m) => m.header,
        }
    }

    /// The receiver checks of its type, at receiver time `now_ns`.
    pub fn validate(&self, now_ns: u64) -> Result<(), MessageError> {
        match self {
            Msg::Obstacles(m) => m.validate(now_ns),
            Msg::RobotState(m) => m.validate(now_ns),
            Msg::Path(m) => m.validate(now_ns),
            Msg::Goal(m) => m.validate(now_ns),
        }
    }

    /// The wire bytes, exactly as iceoryx2 carried them.
    pub fn bytes(&self) -> &[u8] {
        match self {
            Msg::Obstacles(m) => bytes_of(m),
            Msg::RobotState(m) => bytes_of(m),
            Msg::Path(m) => bytes_of(m),
            Msg::Goal(m) => bytes_of(m),
        }
    }

    /// The message of `kind` whose wire bytes are `bytes`; `None` when the length is not the
    /// type's size.
    pub fn from_bytes(kind: Kind, bytes: &[u8]) -> Option<Msg> {
        Some(match kind {
            Kind::Obstacles => Msg::Obstacles(read(bytes)?),
            Kind::RobotState => Msg::RobotState(read(bytes)?),
            Kind::Path => Msg::Path(read(bytes)?),
            Kind::Goal => Msg::Goal(read(bytes)?),
        })
    }
}

/// A message type of this module (sealed: only the four message types).
trait Plain: Copy + sealed::Sealed {}
impl<T: Copy + sealed::Sealed> Plain for T {}

mod sealed {
    pub trait Sealed {}
    impl Sealed for ipc_types::ObstacleSnapshot {}
    impl Sealed for ipc_types::RobotState {}
    impl Sealed for ipc_types::PlannedPath {}
    impl Sealed for ipc_types::Goal {}
}

#[allow(unsafe_code)]
fn bytes_of<T: Plain>(m: &T) -> &[u8] {
    // SAFETY: T is one of the four `#[repr(C)]` messages, which have no padding (asserted at
    // the top of this module), so all `size_of::<T>()` bytes behind `m` are initialised; the
    // slice borrows `m` and is read-only.
    unsafe { core::slice::from_raw_parts((m as *const T).cast::<u8>(), size_of::<T>()) }
}

#[allow(unsafe_code)]
fn read<T: Plain>(bytes: &[u8]) -> Option<T> {
    if bytes.len() != size_of::<T>() {
        return None;
    }
    // SAFETY: the length is checked; T is made only of u64/u32/f64 fields (every bit pattern is
    // a valid value) without padding; read_unaligned has no alignment requirement.
    Some(unsafe { core::ptr::read_unaligned(bytes.as_ptr().cast::<T>()) })
}

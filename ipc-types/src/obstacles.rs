//! `replan/<namespace>/obstacles`: the obstacle feed's current obstacle set.
//!
//! Published by `obstacle-feed` every `period_s` (and once at start for a static scenario);
//! read by the planner (and the simulator, which judges collisions on it).
//!
//! Wire layout (`#[repr(C)]`, little-endian x86-64/aarch64, no implicit padding,
//! type name `"replan::ObstacleSnapshot.v2"`, 2600 bytes, alignment 8). Version 2 added the
//! velocities and the speed bound; a peer of version 1 (`"replan::ObstacleSnapshot"`, 1568
//! bytes) fails to connect (`IncompatibleTypes`) instead of misreading.
//!
//! | offset | field | C type | unit / meaning |
//! |---|---|---|---|
//! | 0 | `header.seq` | `uint64_t` | message counter of this feed, from 0 |
//! | 8 | `header.stamp_ns` | `uint64_t` | `CLOCK_MONOTONIC` ns when the set was taken |
//! | 16 | `count` | `uint32_t` | obstacles in use, ≤ 64 (receivers clamp) |
//! | 20 | `flags` | `uint32_t` | bit 0 [`OBSTACLES_DYNAMIC`]: the obstacles move |
//! | 24 | `period_s` | `double` | s between updates (0 = static), ≤ 3600 |
//! | 32 | `speed_bound_mps` | `double` | no obstacle moves faster than this (m/s), 0 ..= [`MAX_SPEED_BOUND_MPS`]; 0 for a static set |
//! | 40 | `obstacles[64]` | `ObstacleWire` | `{ double x, y, r, vx, vy; }` m and m/s, world frame, 40 bytes each |
//!
//! `vx, vy` is the obstacle's velocity estimate (the feed: its last step over the period).
//! A source that cannot estimate velocities sends 0 with a speed bound: receivers then
//! assume the obstacle may move anywhere within the bound. Each speed `|v|` is at most
//! `speed_bound_mps` (plus rounding).
//!
//! ```c
//! typedef struct { uint64_t seq; uint64_t stamp_ns; } ReplanHeader;           /* "replan::Header" */
//! typedef struct { double x, y, r, vx, vy; } ReplanObstacleWire;              /* "replan::ObstacleWire.v2" */
//! typedef struct {
//!     ReplanHeader header; uint32_t count; uint32_t flags; double period_s;
//!     double speed_bound_mps; ReplanObstacleWire obstacles[64];
//! } ReplanObstacleSnapshot;                                                   /* "replan::ObstacleSnapshot.v2" */
//! ```
//! A receiver rejects a snapshot whose `count` exceeds 64, any non-finite coordinate, radius
//! or velocity, a coordinate or radius beyond [`crate::ranges::WORLD_LIMIT_M`], a radius ≤ 0, a
//! `period_s` outside `0 ..= 3600`, a speed bound outside
//! `0 ..= MAX_SPEED_BOUND_MPS`, a speed above the bound, unknown flag bits, or a stamp in its
//! future ([`ObstacleSnapshot::validate`]).

#[cfg(feature = "iceoryx2")]
use iceoryx2::prelude::ZeroCopySend;

use crate::header::Header;
use crate::message::{self, CapacityError, Message, MessageError};
use crate::ranges;
use crate::world::{Disc, MovingDisc};

/// Capacity of [`ObstacleSnapshot::obstacles`].
pub const MAX_OBSTACLES: usize = 64;

/// [`ObstacleSnapshot::flags`] bit: the obstacles move every `period_s`.
pub const OBSTACLES_DYNAMIC: u32 = 1 << 0;

/// Every flag bit this version knows.
pub const OBSTACLES_KNOWN_FLAGS: u32 = OBSTACLES_DYNAMIC;

/// The largest speed bound a snapshot may carry (m/s): faster than anything a ground robot
/// shares its floor with; a larger value is a unit error (mm/s, km/h) or garbage.
pub const MAX_SPEED_BOUND_MPS: f64 = 50.0;

/// Rounding allowed when an obstacle's speed is compared with the bound (m/s).
const SPEED_TOLERANCE_MPS: f64 = 1e-9;

/// One circular obstacle on the wire: centre and radius (m), velocity estimate (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(
    feature = "iceoryx2",
    derive(ZeroCopySend),
    type_name("replan::ObstacleWire.v2")
)]
#[repr(C)]
pub struct ObstacleWire {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Radius (m), > 0.
    pub r: f64,
    /// Velocity estimate x (m/s); 0 when unknown.
    pub vx: f64,
    /// Velocity estimate y (m/s); 0 when unknown.
    pub vy: f64,
}

impl From<Disc> for ObstacleWire {
    fn from(d: Disc) -> Self {
        MovingDisc::still(d).into()
    }
}

impl From<MovingDisc> for ObstacleWire {
    fn from(m: MovingDisc) -> Self {
        Self {
            x: m.disc.x,
            y: m.disc.y,
            r: m.disc.r,
            vx: m.vx,
            vy: m.vy,
        }
    }
}

impl From<ObstacleWire> for Disc {
    fn from(o: ObstacleWire) -> Self {
        Disc::new(o.x, o.y, o.r)
    }
}

impl From<ObstacleWire> for MovingDisc {
    fn from(o: ObstacleWire) -> Self {
        MovingDisc::new(Disc::new(o.x, o.y, o.r), o.vx, o.vy)
    }
}

/// The current obstacle set.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(
    feature = "iceoryx2",
    derive(ZeroCopySend),
    type_name("replan::ObstacleSnapshot.v2")
)]
#[repr(C)]
pub struct ObstacleSnapshot {
    /// Sequence number and stamp.
    pub header: Header,
    /// Obstacles in use (clamped to [`MAX_OBSTACLES`] on read).
    pub count: u32,
    /// Bit flags, see [`OBSTACLES_DYNAMIC`].
    pub flags: u32,
    /// Seconds between updates; 0 for a static set.
    pub period_s: f64,
    /// No obstacle moves faster than this (m/s); 0 for a static set.
    pub speed_bound_mps: f64,
    /// The obstacles; only the first `count` are meaningful.
    pub obstacles: [ObstacleWire; MAX_OBSTACLES],
}

const _: () = assert!(core::mem::size_of::<ObstacleSnapshot>() == 2600);
const _: () = assert!(core::mem::size_of::<ObstacleWire>() == 40);

impl Default for ObstacleSnapshot {
    fn default() -> Self {
        Self {
            header: Header::default(),
            count: 0,
            flags: 0,
            period_s: 0.0,
            speed_bound_mps: 0.0,
            obstacles: [ObstacleWire::default(); MAX_OBSTACLES],
        }
    }
}

impl ObstacleSnapshot {
    /// A static snapshot of `obstacles` (flags 0, period 0).
    pub fn from_slice(header: Header, obstacles: &[Disc]) -> Result<Self, CapacityError> {
        let mut sut = Self {
            header,
            ..Self::default()
        };
        sut.set_obstacles(obstacles)?;
        Ok(sut)
    }

    /// Replaces the obstacles, at rest (the rest of the array is zeroed).
    pub fn set_obstacles(&mut self, obstacles: &[Disc]) -> Result<(), CapacityError> {
        self.set(
            obstacles.iter().copied().map(ObstacleWire::from),
            obstacles.len(),
        )
    }

    /// Replaces the obstacles with their velocities (the rest of the array is zeroed).
    pub fn set_moving(&mut self, obstacles: &[MovingDisc]) -> Result<(), CapacityError> {
        self.set(
            obstacles.iter().copied().map(ObstacleWire::from),
            obstacles.len(),
        )
    }

    fn set(
        &mut self,
        wires: impl Iterator<Item = ObstacleWire>,
        len: usize,
    ) -> Result<(), CapacityError> {
        if len > MAX_OBSTACLES {
            return Err(CapacityError {
                what: "obstacles",
                len,
                capacity: MAX_OBSTACLES,
            });
        }
        self.obstacles = [ObstacleWire::default(); MAX_OBSTACLES];
        for (slot, w) in self.obstacles.iter_mut().zip(wires) {
            *slot = w;
        }
        self.count = len as u32;
        Ok(())
    }

    /// Marks the set as moving every `period_s` seconds, no obstacle faster than
    /// `speed_bound_mps`.
    pub fn with_motion(mut self, period_s: f64, speed_bound_mps: f64) -> Self {
        self.period_s = period_s;
        self.speed_bound_mps = speed_bound_mps;
        self.flags |= OBSTACLES_DYNAMIC;
        self
    }

    /// The obstacles in use; a corrupted `count` is clamped to [`MAX_OBSTACLES`].
    pub fn as_slice(&self) -> &[ObstacleWire] {
        &self.obstacles[..(self.count as usize).min(MAX_OBSTACLES)]
    }

    /// The obstacles in use as world discs.
    pub fn discs(&self) -> impl ExactSizeIterator<Item = Disc> + '_ {
        self.as_slice().iter().map(|&o| Disc::from(o))
    }

    /// The obstacles in use with their velocity estimates.
    pub fn moving(&self) -> impl ExactSizeIterator<Item = MovingDisc> + '_ {
        self.as_slice().iter().map(|&o| MovingDisc::from(o))
    }

    /// True when [`OBSTACLES_DYNAMIC`] is set.
    pub fn is_dynamic(&self) -> bool {
        self.flags & OBSTACLES_DYNAMIC != 0
    }
}

impl Message for ObstacleSnapshot {
    const TOPIC: &'static str = crate::service::TOPIC_OBSTACLES;

    fn header(&self) -> &Header {
        &self.header
    }

    fn validate(&self, now_ns: u64) -> Result<(), MessageError> {
        self.header.check_now(now_ns)?;
        message::count_fits("count", self.count, MAX_OBSTACLES)?;
        if self.flags & !OBSTACLES_KNOWN_FLAGS != 0 {
            return Err(MessageError::UnknownCode {
                field: "flags",
                value: self.flags,
            });
        }
        message::finite("period_s", &[self.period_s])?;
        message::non_negative("period_s", self.period_s)?;
        message::ranged(
            "period_s",
            0,
            self.period_s,
            ranges::message("ObstacleSnapshot.period_s"),
        )?;
        message::finite("speed_bound_mps", &[self.speed_bound_mps])?;
        message::in_range(
            "speed_bound_mps",
            0,
            self.speed_bound_mps,
            0.0,
            MAX_SPEED_BOUND_MPS,
        )?;
        for (index, o) in self.as_slice().iter().enumerate() {
            let values = [o.x, o.y, o.r, o.vx, o.vy];
            if let Some(&value) = values.iter().find(|v| !v.is_finite()) {
                return Err(MessageError::NonFinite {
                    field: "obstacles",
                    index,
                    value,
                });
            }
            if o.r <= 0.0 {
                return Err(MessageError::NonPositiveRadius {
                    field: "obstacles",
                    index,
                    value: o.r,
                });
            }
            message::ranged(
                "obstacles.x",
                index,
                o.x,
                ranges::message("ObstacleSnapshot.obstacles.x"),
            )?;
            message::ranged(
                "obstacles.y",
                index,
                o.y,
                ranges::message("ObstacleSnapshot.obstacles.y"),
            )?;
            message::ranged(
                "obstacles.r",
                index,
                o.r,
                ranges::message("ObstacleSnapshot.obstacles.r"),
            )?;
            message::in_range(
                "obstacles.speed",
                index,
                o.vx.hypot(o.vy),
                0.0,
                self.speed_bound_mps + SPEED_TOLERANCE_MPS,
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use core::mem::{align_of, offset_of, size_of};

    use super::*;
    use crate::message::MessageErrorKind;

    type Case = (fn(&mut ObstacleSnapshot), MessageErrorKind);

    fn discs(n: usize) -> Vec<Disc> {
        (0..n)
            .map(|i| Disc::new(i as f64, -(i as f64), 0.5 + i as f64 * 0.01))
            .collect()
    }

    fn valid() -> ObstacleSnapshot {
        ObstacleSnapshot::from_slice(
            Header {
                seq: 1,
                stamp_ns: 1_000,
            },
            &discs(3),
        )
        .unwrap()
    }

    #[test]
    fn layout_is_the_documented_one() {
        assert_eq!(size_of::<ObstacleSnapshot>(), 2600);
        assert_eq!(align_of::<ObstacleSnapshot>(), 8);
        assert_eq!(size_of::<ObstacleWire>(), 40);
        assert_eq!(offset_of!(ObstacleSnapshot, header), 0);
        assert_eq!(offset_of!(ObstacleSnapshot, count), 16);
        assert_eq!(offset_of!(ObstacleSnapshot, flags), 20);
        assert_eq!(offset_of!(ObstacleSnapshot, period_s), 24);
        assert_eq!(offset_of!(ObstacleSnapshot, speed_bound_mps), 32);
        assert_eq!(offset_of!(ObstacleSnapshot, obstacles), 40);
        assert_eq!(offset_of!(ObstacleWire, r), 16);
        assert_eq!(offset_of!(ObstacleWire, vx), 24);
        assert_eq!(offset_of!(ObstacleWire, vy), 32);
    }

    #[test]
    fn from_slice_round_trips_at_0_1_and_max() {
        for n in [0, 1, MAX_OBSTACLES] {
            let d = discs(n);
            let sut = ObstacleSnapshot::from_slice(Header::default(), &d).unwrap();
            assert_eq!(sut.count as usize, n);
            assert_eq!(sut.discs().collect::<Vec<_>>(), d);
        }
    }

    #[test]
    fn from_slice_above_max_is_a_capacity_error() {
        let err =
            ObstacleSnapshot::from_slice(Header::default(), &discs(MAX_OBSTACLES + 1)).unwrap_err();
        assert_eq!(
            err,
            CapacityError {
                what: "obstacles",
                len: 65,
                capacity: 64
            }
        );
    }

    #[test]
    fn set_obstacles_zeroes_the_tail() {
        let mut sut = ObstacleSnapshot::from_slice(Header::default(), &discs(5)).unwrap();
        sut.set_obstacles(&discs(2)).unwrap();
        assert_eq!(sut.obstacles[2], ObstacleWire::default());
    }

    #[test]
    fn corrupted_count_is_clamped_on_read_and_rejected_by_validate() {
        let mut sut = valid();
        sut.count = u32::MAX;
        assert_eq!(sut.as_slice().len(), MAX_OBSTACLES);
        assert_eq!(
            sut.validate(2_000).unwrap_err().kind(),
            MessageErrorKind::CountAboveCapacity
        );
    }

    #[test]
    fn validate_accepts_a_good_snapshot_and_a_dynamic_one() {
        assert!(valid().validate(1_000).is_ok());
        let mut dynamic = valid().with_motion(0.2, 0.5);
        assert!(dynamic.is_dynamic());
        assert!(dynamic.validate(1_000).is_ok());
        dynamic.obstacles[1].vx = 0.3;
        dynamic.obstacles[1].vy = -0.4;
        assert!(dynamic.validate(1_000).is_ok());
        assert_eq!(dynamic.moving().nth(1).unwrap().speed(), 0.5);
    }

    #[test]
    fn validate_rejects_bad_obstacles() {
        let cases: [Case; 11] = [
            (|s| s.obstacles[1].x = f64::NAN, MessageErrorKind::NonFinite),
            (
                |s| s.obstacles[2].y = f64::NEG_INFINITY,
                MessageErrorKind::NonFinite,
            ),
            (
                |s| s.obstacles[0].r = f64::INFINITY,
                MessageErrorKind::NonFinite,
            ),
            (
                |s| s.obstacles[0].r = 0.0,
                MessageErrorKind::NonPositiveRadius,
            ),
            (
                |s| s.obstacles[2].r = -1.0,
                MessageErrorKind::NonPositiveRadius,
            ),
            (|s| s.period_s = -0.2, MessageErrorKind::Negative),
            (|s| s.flags = 0x80, MessageErrorKind::UnknownCode),
            (
                |s| s.obstacles[1].vy = f64::NAN,
                MessageErrorKind::NonFinite,
            ),
            // A speed above the bound (0 for this static set), a bound that is absurd.
            (|s| s.obstacles[0].vx = 0.1, MessageErrorKind::OutOfRange),
            (|s| s.speed_bound_mps = -0.5, MessageErrorKind::OutOfRange),
            (|s| s.speed_bound_mps = 1e3, MessageErrorKind::OutOfRange),
        ];
        for (mutate, kind) in cases {
            let mut sut = valid();
            mutate(&mut sut);
            assert_eq!(sut.validate(1_000).unwrap_err().kind(), kind, "{sut:?}");
        }
    }

    #[test]
    fn validate_ignores_garbage_beyond_count() {
        let mut sut = valid();
        sut.obstacles[10].r = f64::NAN;
        assert!(sut.validate(1_000).is_ok());
    }

    #[test]
    fn validate_rejects_a_stamp_from_the_future() {
        let mut sut = valid();
        sut.header.stamp_ns = 10 * crate::header::FUTURE_TOLERANCE_NS;
        assert_eq!(
            sut.validate(0).unwrap_err().kind(),
            MessageErrorKind::FutureStamp
        );
    }
}

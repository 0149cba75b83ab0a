//! Plain world types: points, discs and poses, SI units, world frame.

use serde::{Deserialize, Serialize};

/// A point in the world frame (m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point2 {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
}

impl Point2 {
    /// A point from its coordinates.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// Euclidean distance to `other` (m).
    pub fn dist(self, other: Point2) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

/// A circular obstacle: centre and radius (m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disc {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Radius (m), > 0.
    pub r: f64,
}

impl Disc {
    /// A disc from its centre and radius.
    pub const fn new(x: f64, y: f64, r: f64) -> Self {
        Self { x, y, r }
    }

    /// The centre as a point.
    pub const fn centre(&self) -> Point2 {
        Point2 {
            x: self.x,
            y: self.y,
        }
    }

    /// The same disc with its radius grown by `by` (m).
    pub fn inflated(&self, by: f64) -> Disc {
        Disc {
            r: self.r + by,
            ..*self
        }
    }

    /// True when `p` lies strictly inside the disc.
    pub fn contains(&self, p: Point2) -> bool {
        self.centre().dist(p) < self.r
    }
}

/// A circular obstacle and its velocity estimate: what a snapshot says of one obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingDisc {
    /// The disc at the snapshot's stamp.
    pub disc: Disc,
    /// Velocity estimate, x (m/s); 0 when the source gives none.
    pub vx: f64,
    /// Velocity estimate, y (m/s).
    pub vy: f64,
}

impl MovingDisc {
    /// `disc` moving at `(vx, vy)`.
    pub const fn new(disc: Disc, vx: f64, vy: f64) -> Self {
        Self { disc, vx, vy }
    }

    /// `disc` at rest (no velocity estimate).
    pub const fn still(disc: Disc) -> Self {
        Self::new(disc, 0.0, 0.0)
    }

    /// The speed estimate (m/s).
    pub fn speed(&self) -> f64 {
        self.vx.hypot(self.vy)
    }

    /// Where the centre is `t` seconds after the snapshot if the velocity holds.
    pub fn centre_at(&self, t: f64) -> Point2 {
        Point2::new(self.disc.x + self.vx * t, self.disc.y + self.vy * t)
    }
}

/// A planar pose: position (m) and heading (rad, world frame, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose2 {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading (rad).
    pub theta: f64,
}

impl Pose2 {
    /// A pose from its parts.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The position part.
    pub const fn position(&self) -> Point2 {
        Point2 {
            x: self.x,
            y: self.y,
        }
    }
}

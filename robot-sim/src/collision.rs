//! Collision judgement on the ground truth (SPEC §5): the robot is a disc.
//!
//! The clearance of a robot disc of radius `robot_radius` at a pose is the smallest gap
//! between it and any obstacle disc, `min_i (|p - c_i| - r_i - robot_radius)`, negative
//! when they overlap. [`CollisionCounter`] counts *entries* into contact: a collision is
//! the change from clearance `>= 0` to `< 0`, so a long graze is one collision.

use ipc_types::{Disc, Pose2};

/// Why a [`CollisionCounter`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum CollisionError {
    /// The robot radius must be finite and >= 0 (0 is the paper's point robot).
    #[error("robot radius must be finite and >= 0, got {0}")]
    RobotRadius(f64),
}

/// The clearance (m) between the robot disc at `pose` and the nearest of `discs`:
/// `+INFINITY` with no discs; discs with a non-finite field are ignored; a non-finite
/// pose gives `-INFINITY` (a lost robot is judged to be in collision).
pub fn clearance(pose: Pose2, discs: &[Disc], robot_radius: f64) -> f64 {
    if !(pose.x.is_finite() && pose.y.is_finite()) {
        return f64::NEG_INFINITY;
    }
    let p = pose.position();
    discs
        .iter()
        .map(|d| p.dist(d.centre()) - d.r - robot_radius)
        .filter(|c| !c.is_nan())
        .fold(f64::INFINITY, f64::min)
}

/// Counts entries into contact and tracks the smallest clearance seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionCounter {
    robot_radius: f64,
    collisions: u64,
    in_contact: bool,
    min_clearance: f64,
}

impl CollisionCounter {
    /// A counter for a robot disc of `robot_radius` (m); it starts out of contact, so a
    /// first sample inside an obstacle counts as a collision.
    pub fn new(robot_radius: f64) -> Result<Self, CollisionError> {
        if !(robot_radius.is_finite() && robot_radius >= 0.0) {
            return Err(CollisionError::RobotRadius(robot_radius));
        }
        Ok(Self {
            robot_radius,
            collisions: 0,
            in_contact: false,
            min_clearance: f64::INFINITY,
        })
    }

    /// Judges one ground-truth sample; returns its clearance.
    pub fn update(&mut self, pose: Pose2, discs: &[Disc]) -> f64 {
        let c = clearance(pose, discs, self.robot_radius);
        let contact = c < 0.0;
        if contact && !self.in_contact {
            self.collisions += 1;
        }
        self.in_contact = contact;
        self.min_clearance = self.min_clearance.min(c);
        c
    }

    /// The robot radius (m).
    pub fn robot_radius(&self) -> f64 {
        self.robot_radius
    }

    /// Entries into contact so far.
    pub fn collisions(&self) -> u64 {
        self.collisions
    }

    /// True when the last sample was in contact.
    pub fn in_contact(&self) -> bool {
        self.in_contact
    }

    /// The smallest clearance seen so far (`+INFINITY` before any obstacle was seen).
    pub fn min_clearance(&self) -> f64 {
        self.min_clearance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clearance_is_gap_between_discs() {
        let discs = [Disc::new(3.0, 0.0, 1.0), Disc::new(0.0, -5.0, 2.0)];
        let p = Pose2::new(0.0, 0.0, 1.0);
        assert!((clearance(p, &discs, 0.0) - 2.0).abs() < 1e-15);
        assert!((clearance(p, &discs, 0.25) - 1.75).abs() < 1e-15);
        assert!((clearance(Pose2::new(3.0, 0.5, 0.0), &discs, 0.1) + 0.6).abs() < 1e-15);
        assert_eq!(clearance(p, &[], 0.1), f64::INFINITY);
        assert_eq!(
            clearance(p, &[Disc::new(f64::NAN, 0.0, 1.0)], 0.1),
            f64::INFINITY
        );
        assert_eq!(
            clearance(Pose2::new(f64::NAN, 0.0, 0.0), &discs, 0.1),
            f64::NEG_INFINITY
        );
    }

    #[test]
    fn counter_counts_entries_not_samples() {
        let mut sut = CollisionCounter::new(0.2).unwrap();
        let discs = [Disc::new(0.0, 0.0, 1.0)];
        // Sweep x from -3 to 3 twice: two crossings of the disc, each many samples long.
        for _ in 0..2 {
            for i in 0..=600 {
                sut.update(Pose2::new(-3.0 + i as f64 * 0.01, 0.0, 0.0), &discs);
            }
        }
        assert_eq!(sut.collisions(), 2);
        assert!((sut.min_clearance() + 1.2).abs() < 1e-12);
        assert!(!sut.in_contact());
        // Touching exactly (clearance 0) is not a collision.
        let mut sut = CollisionCounter::new(0.0).unwrap();
        assert_eq!(sut.update(Pose2::new(1.0, 0.0, 0.0), &discs), 0.0);
        assert_eq!(sut.collisions(), 0);
        // Starting inside counts once.
        sut.update(Pose2::new(0.5, 0.0, 0.0), &discs);
        sut.update(Pose2::new(0.4, 0.0, 0.0), &discs);
        assert_eq!((sut.collisions(), sut.in_contact()), (1, true));
        assert_eq!(
            CollisionCounter::new(-0.1),
            Err(CollisionError::RobotRadius(-0.1))
        );
    }
}

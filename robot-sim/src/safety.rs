//! The reactive safety layer between the follower and the wheels, as a real robot's
//! controller has one (Nav2's collision monitor, say): every control tick it looks at the
//! next fraction of a second of the commanded motion and at each obstacle's predicted
//! position, and slows the robot down — or stops it — before the two would meet.
//!
//! The robot's motion ahead is the commanded twist held for [`SafetyParams::look_ahead_s`]
//! (the exact arc of the drive), each obstacle's predicted position its snapshot centre
//! (moved by its velocity estimate when [`SafetyParams::use_velocity`]), grown by what the
//! speed bound allows since the snapshot by each step ahead, a still one up to
//! [`SafetyParams::growth_cap`]. When the robot
//! disc (grown by `margin`) would come within reach of an obstacle, the layer tries the same
//! arc at lower speeds ([`SCALES`], down to a stop) and takes the one whose smallest
//! predicted gap is the largest — the fastest of equals. Slowing down is only done when it
//! helps: an obstacle that closes in whatever the robot does is left to the planner, which
//! makes a standing robot evade (stopping in its way would only wait for the contact).
//! Turning in place is left alone (it moves no part of the disc), and a stop keeps the
//! command's turn: a robot stopped on an arc that first swings it toward an obstacle turns
//! in place toward its path until the arc leads away. (Stopping the turn too held a robot
//! between two wandering obstacles on its evasive path until one reached it: trial 157 of
//! paper-dynamic, tuning seeds.) Pure: the caller passes the time.
//!
//! **One margin rule with the planner.** Around an obstacle whose velocity estimate says it
//! stands still, the layer's reach — robot radius + `margin` + `growth_cap`, 0.28 m by
//! default — stays below the planner's clearance (0.3 m, the daemon's default `--clearance`;
//! checked by a test in `planner-daemon`), so a path the planner accepted past a still disc,
//! even at exactly the clearance, never trips the layer. (The full bound model over the
//! look-ahead held the robot in front of such a disc for as long as it stood still.) A
//! moving obstacle may be anywhere its speed bound reaches since the snapshot, and by the
//! end of the look-ahead farther still, so the layer slows the robot before a wandering
//! obstacle's possible step into its way. A feed that sends no velocities (all zero) gets
//! the capped growth for every obstacle: the planner's bound model carries the margin for
//! moving obstacles there.
//!
//! **Two cautions.** That growth over the look-ahead ([`Caution::Ahead`], the default) reaches
//! 0.22 m + 0.5 m/s × 0.7 s at the end of a period, beyond the planner's clearance and
//! motion margin, so it stops a robot on most planned passes beside a wandering obstacle,
//! and a stopped robot evades: on the paper-dynamic tuning seeds that is 0.66 m of evasion
//! in a 10.45 m mean trip. [`Caution::Now`] keeps the robot's next half second out of the
//! region *now* only (the issue's "within its radius of an obstacle's current predicted
//! position") and leaves what the obstacle may do next to the planner. With the planner's
//! lean settings it cuts the mean trip to 9.69 m on the tuning seeds, but contacts rise
//! from 0 to 3 in 200 there and to 4 in 50 on two scenarios it was not tuned on
//! (docs/dynamic-tuning/README.md), so it is not the default: it is the robot's half of the
//! lean profile (`Caution::from(Profile::Lean)`, `robot-sim --profile lean`).

use ipc_types::{MovingDisc, Pose2, Profile};

use crate::kinematics::{DiffDrive, Twist};

/// Steps of the look-ahead.
const STEPS: usize = 10;
/// An obstacle whose velocity estimate is slower than this (m/s) stands still.
const STILL_SPEED: f64 = 0.01;
/// The speed scales tried, fastest first.
pub const SCALES: [f64; 5] = [1.0, 0.75, 0.5, 0.25, 0.0];

/// Tuning of the safety layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyParams {
    /// How far ahead the motion is checked (s), > 0; 0.5.
    pub look_ahead_s: f64,
    /// A predicted contact this soon stops the robot (s), in [0, look_ahead_s]; 0.2.
    pub stop_within_s: f64,
    /// Extra distance kept from an obstacle beyond the robot's radius (m), >= 0; 0.02.
    pub margin: f64,
    /// The largest growth of a still obstacle's region (m), >= 0; 0.06 — the margin rule in
    /// the module doc keeps `robot radius + margin + growth_cap` below the planner's
    /// clearance. A moving obstacle grows by its whole bound.
    pub growth_cap: f64,
    /// Trust the obstacles' velocity estimates (their centres move with them); `false` (the
    /// default): an obstacle may be anywhere its speed bound reaches, around its snapshot
    /// position — the safe reading when obstacles change direction at will.
    pub use_velocity: bool,
    /// How far ahead a moving obstacle's region grows ([`Caution::Ahead`] by default).
    pub caution: Caution,
}

impl Default for SafetyParams {
    fn default() -> Self {
        Self {
            look_ahead_s: 0.5,
            stop_within_s: 0.2,
            margin: 0.02,
            growth_cap: 0.06,
            use_velocity: false,
            caution: Caution::Ahead,
        }
    }
}

impl SafetyParams {
    /// The distance from a robot of `robot_radius` (m) at which a still obstacle's snapshot
    /// edge can trip the layer: the radius, the margin and the largest growth.
    pub fn reach(&self, robot_radius: f64) -> f64 {
        robot_radius + self.margin + self.growth_cap
    }
}

/// How far ahead the layer grows a moving obstacle's region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Caution {
    /// Its region grown over the look-ahead: wherever its speed bound reaches by each step
    /// ahead (the default).
    #[default]
    Ahead,
    /// Its region now only: where its speed bound reaches since the snapshot, held over
    /// the look-ahead (the lean profile; see the module doc).
    Now,
}

impl From<Profile> for Caution {
    /// The robot's half of a dynamic safety profile ([`ipc_types::profile`]): `Ahead` for
    /// the cautious profile, `Now` for the lean one.
    fn from(profile: Profile) -> Self {
        match profile {
            Profile::Cautious => Caution::Ahead,
            Profile::Lean => Caution::Now,
        }
    }
}

/// What the safety layer did to a command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limited {
    /// The command to apply.
    pub twist: Twist,
    /// The speed was reduced.
    pub slowed: bool,
    /// The speed was set to zero.
    pub stopped: bool,
}

/// The safety layer of a robot of one radius on one drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyLayer {
    params: SafetyParams,
    drive: DiffDrive,
    robot_radius: f64,
}

impl SafetyLayer {
    /// A layer for a robot disc of `robot_radius` (m) on `drive`; invalid parameters are
    /// clamped into their ranges (a layer must never fail to exist).
    pub fn new(params: SafetyParams, drive: DiffDrive, robot_radius: f64) -> Self {
        let look_ahead_s = if params.look_ahead_s.is_finite() && params.look_ahead_s > 0.0 {
            params.look_ahead_s
        } else {
            SafetyParams::default().look_ahead_s
        };
        Self {
            params: SafetyParams {
                look_ahead_s,
                stop_within_s: params.stop_within_s.clamp(0.0, look_ahead_s),
                margin: params.margin.max(0.0),
                growth_cap: params.growth_cap.max(0.0),
                use_velocity: params.use_velocity,
                caution: params.caution,
            },
            drive,
            robot_radius: robot_radius.max(0.0),
        }
    }

    /// `cmd` limited for a robot at `pose` among `obstacles`, whose snapshot is `age_s`
    /// seconds old and bounds their speed by `speed_bound` (m/s).
    pub fn limit(
        &self,
        pose: Pose2,
        cmd: Twist,
        obstacles: &[MovingDisc],
        age_s: f64,
        speed_bound: f64,
    ) -> Limited {
        let free = Limited {
            twist: cmd,
            slowed: false,
            stopped: false,
        };
        if cmd.v == 0.0 || obstacles.is_empty() {
            return free;
        }
        let age = age_s.max(0.0);
        let bound = if self.params.use_velocity {
            0.0
        } else {
            speed_bound.max(0.0)
        };
        let gap = |scale: f64| self.worst_gap(pose, cmd, scale, obstacles, age, bound);
        let full = gap(1.0);
        if full >= 0.0 {
            return free;
        }
        let (scale, best) = SCALES
            .iter()
            .map(|&s| (s, gap(s)))
            .fold((1.0, full), |b, c| if c.1 > b.1 { c } else { b });
        if scale >= 1.0 || best <= full {
            return free;
        }
        let stopped = scale == 0.0;
        Limited {
            // The same curvature at the lower speed; a stop keeps the turn (see the module
            // doc).
            twist: Twist {
                v: cmd.v * scale,
                w: if stopped { cmd.w } else { cmd.w * scale },
            },
            slowed: true,
            stopped,
        }
    }

    /// The smallest predicted gap (m) between the robot disc (grown by the margin) and the
    /// obstacles over the look-ahead, holding `cmd` scaled by `scale`; the obstacles of a
    /// snapshot `age` seconds old grow at `bound` (0 when their velocities move them
    /// instead), a moving one up to each step ahead or, with [`Caution::Now`], up to now.
    fn worst_gap(
        &self,
        pose: Pose2,
        cmd: Twist,
        scale: f64,
        obstacles: &[MovingDisc],
        age: f64,
        bound: f64,
    ) -> f64 {
        let dt = self.params.look_ahead_s / STEPS as f64;
        let reach = self.robot_radius + self.params.margin;
        let mut at = pose;
        let mut worst = f64::INFINITY;
        for k in 1..=STEPS {
            at = self.drive.step(at, cmd.v * scale, cmd.w * scale, dt);
            let t = age + k as f64 * dt;
            for m in obstacles {
                let c = if bound > 0.0 || !self.params.use_velocity {
                    m.disc.centre()
                } else {
                    m.centre_at(t)
                };
                // A moving obstacle's region now: anywhere its bound reaches since the
                // snapshot, held over the look-ahead; a still one grows by the capped
                // allowance only (the margin rules in the module doc).
                let growth = if m.vx * m.vx + m.vy * m.vy > STILL_SPEED * STILL_SPEED {
                    bound
                        * match self.params.caution {
                            Caution::Ahead => t,
                            Caution::Now => age,
                        }
                } else {
                    (bound * t).min(self.params.growth_cap)
                };
                worst = worst.min(at.position().dist(c) - m.disc.r - reach - growth);
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipc_types::Disc;

    fn layer() -> SafetyLayer {
        SafetyLayer::new(SafetyParams::default(), DiffDrive::default(), 0.2)
    }

    const AHEAD: Twist = Twist { v: 0.5, w: 0.0 };

    #[test]
    fn an_obstacle_far_ahead_changes_nothing() {
        let o = [MovingDisc::still(Disc::new(3.0, 0.0, 0.5))];
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &o, 0.0, 0.0);
        assert_eq!(l.twist, AHEAD);
        assert!(!l.slowed && !l.stopped);
    }

    #[test]
    fn a_still_obstacle_ahead_stops_the_robot_short_of_it() {
        // Edge at 0.9 m, reach 0.22 m: met after 0.68 m, beyond the 0.5 s look-ahead.
        let far = [MovingDisc::still(Disc::new(1.4, 0.0, 0.5))];
        assert!(
            !layer()
                .limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &far, 0.0, 0.0)
                .slowed
        );
        // Edge at 0.4 m: full speed would close 0.25 m of the 0.18 m left; slower keeps it.
        let near = [MovingDisc::still(Disc::new(0.9, 0.0, 0.5))];
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &near, 0.0, 0.0);
        assert!(l.slowed && l.twist.v < 0.5, "{l:?}");
        // Edge at 0.3 m: only a stop keeps the robot out of reach.
        let touching = [MovingDisc::still(Disc::new(0.75, 0.0, 0.5))];
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &touching, 0.0, 0.0);
        assert!(l.stopped && l.twist.v == 0.0, "{l:?}");
        // On an arc, the stop keeps the turn: the robot turns in place toward its path.
        let arc = Twist { v: 0.5, w: 1.5 };
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), arc, &touching, 0.0, 0.0);
        assert!(l.stopped && l.twist.v == 0.0 && l.twist.w == 1.5, "{l:?}");
    }

    #[test]
    fn a_path_past_a_still_disc_at_the_planners_clearance_is_not_held() {
        // The disc's edge 0.3 m beside the line ahead (the planner's clearance), a snapshot
        // 0.2 s old bounding speeds at 0.5 m/s: the full bound model (r + 0.5 · 0.7 s) would
        // stop the robot here for as long as the disc stands still; the capped growth keeps
        // the reach at 0.28 m.
        let beside = [MovingDisc::still(Disc::new(1.0, 0.8, 0.5))];
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &beside, 0.2, 0.5);
        assert_eq!(l.twist, AHEAD, "{l:?}");
        // 5 cm nearer, within the reach once the robot is abreast of it: held.
        let nearer = [MovingDisc::still(Disc::new(0.4, 0.75, 0.5))];
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &nearer, 0.2, 0.5);
        assert!(l.slowed, "{l:?}");
    }

    #[test]
    fn a_moving_obstacle_grows_over_the_look_ahead_or_only_to_now() {
        // The disc's edge 0.31 m from the line at x = 0.3 (reached 0.6 s ahead, beyond the
        // look-ahead; at 0.5 s the robot is 0.314 m from the edge), walking along it.
        let walking = [MovingDisc::new(Disc::new(0.3, 0.81, 0.5), 0.1, 0.0)];
        let now = SafetyLayer::new(
            SafetyParams {
                caution: Caution::Now,
                ..SafetyParams::default()
            },
            DiffDrive::default(),
            0.2,
        );
        // Grown over the look-ahead (the default), by 0.5 m/s x 0.5 s, it may step into the
        // robot's way: the robot slows, even on a fresh snapshot.
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &walking, 0.0, 0.5);
        assert!(l.slowed, "{l:?}");
        // Its region now, on a fresh snapshot, is the disc itself, 0.09 m beyond the reach
        // (0.22 m): the robot goes on.
        let l = now.limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &walking, 0.0, 0.5);
        assert_eq!(l.twist, AHEAD, "{l:?}");
        // 0.2 s later it may be anywhere within 0.1 m of there: the reach is 0.32 m, and
        // the robot slows.
        let l = now.limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &walking, 0.2, 0.5);
        assert!(l.slowed, "{l:?}");
        // Standing there, the same disc grows by the capped allowance only (0.06 m): the
        // reach is 0.28 m and the robot goes on, whatever the caution.
        let standing = [MovingDisc::still(walking[0].disc)];
        for sut in [layer(), now] {
            let l = sut.limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &standing, 0.2, 0.5);
            assert!(!l.slowed, "{l:?}");
        }
    }

    #[test]
    fn an_obstacle_that_closes_in_anyway_does_not_stop_the_robot() {
        // Coming head-on faster than the robot can keep away: a stop only waits for it, so
        // the layer keeps the speed that keeps the gap largest.
        let chasing = [MovingDisc::new(Disc::new(-0.9, 0.0, 0.5), 0.8, 0.0)];
        let trusting = SafetyLayer::new(
            SafetyParams {
                use_velocity: true,
                ..SafetyParams::default()
            },
            DiffDrive::default(),
            0.2,
        );
        let l = trusting.limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &chasing, 0.0, 0.8);
        assert_eq!(l.twist, AHEAD, "running away at full speed is best");
        // The bound reading: the obstacle may be anywhere within 0.8 m/s of where it was.
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &chasing, 0.0, 0.8);
        assert_eq!(l.twist, AHEAD, "driving away is never limited");
    }

    #[test]
    fn driving_away_from_a_close_obstacle_is_never_limited() {
        let behind = [MovingDisc::still(Disc::new(-0.65, 0.0, 0.5))];
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), AHEAD, &behind, 0.0, 0.5);
        assert_eq!(l.twist, AHEAD);
        // Turning in place is left alone.
        let turn = Twist { v: 0.0, w: 3.0 };
        let l = layer().limit(Pose2::new(0.0, 0.0, 0.0), turn, &behind, 0.0, 0.5);
        assert_eq!(l.twist, turn);
    }
}

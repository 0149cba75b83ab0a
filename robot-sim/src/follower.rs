//! Pure-pursuit path follower for the differential drive (pure: `dt` is passed in).
//!
//! Each call projects the robot onto the path, walks `lookahead` metres further along the
//! path to a target point, and steers on the circular arc through it (pure pursuit,
//! curvature `2 sin(alpha) / L_d`, `alpha` the bearing of the target relative to the
//! heading, `L_d` its distance). When `|alpha|` exceeds the turn-in-place angle the robot
//! stops and turns towards the target (`w = heading_gain * alpha`, capped so that one step
//! does not overshoot). Speed is the cruise speed scaled by `cos(alpha)`, reduced linearly
//! inside the slow-down radius of the goal and capped so one step does not pass the goal;
//! the result is saturated by [`DiffDrive::saturate`] (curvature kept), and never negative.
//!
//! Progress is the index of the path segment the robot projects onto. For the same path
//! it only moves forward (greedily to the next segment while that one is at least as
//! close); a different path resets it to the segment nearest to the robot.

use std::f64::consts::PI;

use ipc_types::{Point2, Pose2};

use crate::kinematics::{DiffDrive, wrap_angle};

/// Inside the slow-down radius the speed falls linearly, but not below this fraction
/// of the cruise speed, so the robot does not creep towards the goal forever.
const MIN_SPEED_FRACTION: f64 = 0.1;

/// Follower tuning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerParams {
    /// Distance along the path from the robot's projection to the target point (m), > 0.
    pub lookahead: f64,
    /// The goal is reached within this distance of the last path point (m), > 0.
    pub goal_tolerance: f64,
    /// Speed on open path (m/s), in (0, v_max].
    pub cruise_speed: f64,
    /// Turn-in-place gain (1/s): `w = heading_gain * alpha`, > 0.
    pub heading_gain: f64,
    /// Distance to the goal below which the speed is reduced (m), >= 0.
    pub slow_down_radius: f64,
    /// Bearing error above which the robot stops and turns in place (rad), in (0, pi].
    pub turn_in_place: f64,
}

impl Default for FollowerParams {
    /// lookahead 0.4 m, tolerance 0.05 m, cruise 0.5 m/s (the paper's v_max), gain 4 /s,
    /// slow-down 0.5 m, turn in place above 60 degrees.
    fn default() -> Self {
        Self {
            lookahead: 0.4,
            goal_tolerance: 0.05,
            cruise_speed: 0.5,
            heading_gain: 4.0,
            slow_down_radius: 0.5,
            turn_in_place: PI / 3.0,
        }
    }
}

/// Why a [`Follower`] could not be built (the offending value is given).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FollowerError {
    /// `lookahead` must be finite and > 0.
    #[error("lookahead must be finite and > 0, got {0}")]
    Lookahead(f64),
    /// `goal_tolerance` must be finite and > 0.
    #[error("goal_tolerance must be finite and > 0, got {0}")]
    GoalTolerance(f64),
    /// `cruise_speed` must lie in (0, v_max].
    #[error("cruise_speed must be in (0, v_max = {v_max}], got {value}")]
    CruiseSpeed {
        /// The given cruise speed.
        value: f64,
        /// The drive's limit.
        v_max: f64,
    },
    /// `heading_gain` must be finite and > 0.
    #[error("heading_gain must be finite and > 0, got {0}")]
    HeadingGain(f64),
    /// `slow_down_radius` must be finite and >= 0.
    #[error("slow_down_radius must be finite and >= 0, got {0}")]
    SlowDownRadius(f64),
    /// `turn_in_place` must lie in (0, pi].
    #[error("turn_in_place must be in (0, pi], got {0}")]
    TurnInPlace(f64),
}

/// One control output.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Linear speed (m/s), in [0, v_max].
    pub v: f64,
    /// Angular speed (rad/s), in [-w_max, w_max].
    pub w: f64,
    /// True when the robot is within the goal tolerance of the last path point.
    pub reached: bool,
    /// Index of the path segment (its first point) the robot projects onto; never
    /// decreases while the path stays the same.
    pub progress_index: usize,
}

/// A pure-pursuit follower; remembers the path and the progress along it.
#[derive(Debug, Clone)]
pub struct Follower {
    params: FollowerParams,
    drive: DiffDrive,
    path: Vec<Point2>,
    /// `cum[i]` = path length from point 0 to point i.
    cum: Vec<f64>,
    progress: usize,
}

fn finite_positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

impl Follower {
    /// A follower for `drive` (whose limits it respects), with validated `params`.
    pub fn new(params: FollowerParams, drive: DiffDrive) -> Result<Self, FollowerError> {
        let p = params;
        if !finite_positive(p.lookahead) {
            return Err(FollowerError::Lookahead(p.lookahead));
        }
        if !finite_positive(p.goal_tolerance) {
            return Err(FollowerError::GoalTolerance(p.goal_tolerance));
        }
        if !(finite_positive(p.cruise_speed) && p.cruise_speed <= drive.v_max()) {
            return Err(FollowerError::CruiseSpeed {
                value: p.cruise_speed,
                v_max: drive.v_max(),
            });
        }
        if !finite_positive(p.heading_gain) {
            return Err(FollowerError::HeadingGain(p.heading_gain));
        }
        if !(p.slow_down_radius.is_finite() && p.slow_down_radius >= 0.0) {
            return Err(FollowerError::SlowDownRadius(p.slow_down_radius));
        }
        if !(p.turn_in_place > 0.0 && p.turn_in_place <= PI) {
            return Err(FollowerError::TurnInPlace(p.turn_in_place));
        }
        Ok(Self {
            params,
            drive,
            path: Vec::new(),
            cum: Vec::new(),
            progress: 0,
        })
    }

    /// The tuning in use.
    pub fn params(&self) -> &FollowerParams {
        &self.params
    }

    /// The command that drives the robot at `pose` along `path` for the next `dt` seconds.
    /// An empty path or a non-finite pose gives a zero command (not reached, progress 0).
    pub fn command(&mut self, pose: Pose2, path: &[Point2], dt: f64) -> Command {
        let finite = pose.x.is_finite() && pose.y.is_finite() && pose.theta.is_finite();
        if path.is_empty() || !finite {
            return Command::default();
        }
        let pos = pose.position();
        if path != self.path.as_slice() {
            self.load(path);
            self.progress = self.nearest_segment(pos);
        } else {
            self.advance(pos);
        }
        let goal = path[path.len() - 1];
        let d_goal = pos.dist(goal);
        let s_proj = self.projection(pos);
        let remaining = self.total() - s_proj;
        let p = &self.params;
        let stop = Command {
            progress_index: self.progress,
            ..Command::default()
        };
        if d_goal <= p.goal_tolerance && remaining <= p.lookahead + p.goal_tolerance {
            return Command {
                reached: true,
                ..stop
            };
        }
        let target = self.point_at(s_proj + p.lookahead);
        let l_d = pos.dist(target);
        let alpha = if l_d > 1e-9 {
            wrap_angle((target.y - pos.y).atan2(target.x - pos.x) - pose.theta)
        } else {
            0.0
        };
        let dt_ok = dt.is_finite() && dt > 0.0;
        if alpha.abs() > p.turn_in_place {
            let mut w = (p.heading_gain * alpha.abs()).min(self.drive.w_max());
            if dt_ok {
                w = w.min(alpha.abs() / dt);
            }
            return Command {
                w: w.copysign(alpha),
                ..stop
            };
        }
        let mut v = p.cruise_speed * alpha.cos();
        let to_go = d_goal.max(remaining);
        if to_go < p.slow_down_radius {
            v *= (to_go / p.slow_down_radius).max(MIN_SPEED_FRACTION);
        }
        if dt_ok {
            v = v.min(d_goal / dt);
        }
        let w = if l_d > 1e-9 {
            v * 2.0 * alpha.sin() / l_d
        } else {
            0.0
        };
        let t = self.drive.saturate(v.max(0.0), w);
        Command {
            v: t.v.max(0.0),
            w: t.w,
            ..stop
        }
    }

    /// [`Follower::command`] driving backwards: the robot follows `path` with its rear
    /// first (pure pursuit on the pose turned by π, then the speed negated), so it can back
    /// away from an obstacle in front of it without turning round first. `v` is in
    /// `[-v_max, 0]`.
    pub fn command_reverse(&mut self, pose: Pose2, path: &[Point2], dt: f64) -> Command {
        let mirrored = Pose2::new(
            pose.x,
            pose.y,
            wrap_angle(pose.theta + std::f64::consts::PI),
        );
        let c = self.command(mirrored, path, dt);
        Command { v: -c.v, ..c }
    }

    /// Forgets the path: the next call starts afresh.
    pub fn reset(&mut self) {
        self.path.clear();
        self.cum.clear();
        self.progress = 0;
    }

    fn load(&mut self, path: &[Point2]) {
        self.path.clear();
        self.path.extend_from_slice(path);
        self.cum.clear();
        let mut s = 0.0;
        self.cum.push(s);
        for w in path.windows(2) {
            s += w[0].dist(w[1]);
            self.cum.push(s);
        }
    }

    fn segments(&self) -> usize {
        self.path.len().saturating_sub(1)
    }

    fn total(&self) -> f64 {
        self.cum.last().copied().unwrap_or(0.0)
    }

    /// Parameter in [0, 1] of the point of segment `i` nearest to `p`, and its distance.
    fn on_segment(&self, i: usize, p: Point2) -> (f64, f64) {
        let (a, b) = (self.path[i], self.path[i + 1]);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (t, p.dist(Point2::new(a.x + t * dx, a.y + t * dy)))
    }

    fn nearest_segment(&self, p: Point2) -> usize {
        let mut best = (0, f64::INFINITY);
        for i in 0..self.segments() {
            let d = self.on_segment(i, p).1;
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    fn advance(&mut self, p: Point2) {
        while self.progress + 1 < self.segments()
            && self.on_segment(self.progress + 1, p).1 <= self.on_segment(self.progress, p).1
        {
            self.progress += 1;
        }
    }

    /// Arc length of the robot's projection onto the current segment.
    fn projection(&self, p: Point2) -> f64 {
        if self.segments() == 0 {
            return 0.0;
        }
        let i = self.progress;
        let t = self.on_segment(i, p).0;
        self.cum[i] + t * (self.cum[i + 1] - self.cum[i])
    }

    /// The path point at arc length `s` (clamped to the path), searching from the progress.
    fn point_at(&self, s: f64) -> Point2 {
        let last = self.path[self.path.len() - 1];
        if s >= self.total() {
            return last;
        }
        let mut i = self.progress;
        while i + 1 < self.segments() && self.cum[i + 1] < s {
            i += 1;
        }
        let len = self.cum[i + 1] - self.cum[i];
        let t = if len > 0.0 {
            ((s - self.cum[i]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (self.path[i], self.path[i + 1]);
        Point2::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sut() -> Follower {
        Follower::new(FollowerParams::default(), DiffDrive::default()).unwrap()
    }

    #[test]
    fn follower_rejects_bad_parameters() {
        let d = DiffDrive::default();
        let p = FollowerParams::default();
        let bad = |q: FollowerParams| Follower::new(q, d).err();
        assert_eq!(
            bad(FollowerParams {
                lookahead: 0.0,
                ..p
            }),
            Some(FollowerError::Lookahead(0.0))
        );
        assert!(matches!(
            bad(FollowerParams {
                cruise_speed: 0.6,
                ..p
            }),
            Some(FollowerError::CruiseSpeed { .. })
        ));
        assert!(matches!(
            bad(FollowerParams {
                turn_in_place: 4.0,
                ..p
            }),
            Some(FollowerError::TurnInPlace(_))
        ));
        assert!(matches!(
            bad(FollowerParams {
                slow_down_radius: f64::NAN,
                ..p
            }),
            Some(FollowerError::SlowDownRadius(_))
        ));
    }

    #[test]
    fn empty_path_or_bad_pose_gives_zero_command() {
        let mut sut = sut();
        assert_eq!(sut.command(Pose2::default(), &[], 0.05), Command::default());
        let path = [Point2::new(1.0, 0.0), Point2::new(2.0, 0.0)];
        assert_eq!(
            sut.command(Pose2::new(f64::NAN, 0.0, 0.0), &path, 0.05),
            Command::default()
        );
    }

    #[test]
    fn non_finite_path_points_give_a_bounded_command() {
        let mut sut = sut();
        let path = [
            Point2::new(0.0, 0.0),
            Point2::new(f64::NAN, 1.0),
            Point2::new(2.0, 0.0),
        ];
        let c = sut.command(Pose2::default(), &path, 0.05);
        assert!(c.v.is_finite() && c.w.is_finite() && c.v >= 0.0 && c.v <= 0.5 && c.w.abs() <= 3.0);
    }

    #[test]
    fn large_heading_error_turns_in_place_towards_the_target() {
        let mut sut = sut();
        let path = [Point2::new(0.0, 0.0), Point2::new(0.0, 2.0)];
        let c = sut.command(Pose2::new(0.0, 0.0, -PI / 2.0), &path, 0.05);
        assert_eq!(c.v, 0.0);
        assert!(c.w.abs() > 0.0 && c.w.abs() <= 3.0);
        // Left or right is the same (pi); on the left side it turns left.
        let c = sut.command(Pose2::new(0.0, 0.0, 0.0), &path, 0.05);
        assert_eq!(c.v, 0.0);
        assert!((c.w - 3.0).abs() < 1e-12, "{c:?}"); // 4 * pi/2 capped at w_max
        // A tiny remaining error is not overshot within one step.
        let c = sut.command(Pose2::new(0.0, 0.0, 0.0), &path, 1.0);
        assert!(c.w <= PI / 2.0 + 1e-12);
    }

    #[test]
    fn reached_within_tolerance_of_the_last_point() {
        let mut sut = sut();
        let path = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0)];
        let c = sut.command(Pose2::new(0.97, 0.02, 0.0), &path, 0.05);
        assert!(c.reached && c.v == 0.0 && c.w == 0.0, "{c:?}");
        let c = sut.command(Pose2::new(0.9, 0.0, 0.0), &path, 0.05);
        assert!(!c.reached && c.v > 0.0);
        // A closed loop does not count as reached at its start.
        let lp = [
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 2.0),
            Point2::new(0.0, 0.0),
        ];
        let c = sut.command(Pose2::new(0.01, 0.0, 0.0), &lp, 0.05);
        assert!(!c.reached && c.progress_index == 0, "{c:?}");
    }

    #[test]
    fn new_path_resets_progress_and_same_path_never_goes_back() {
        let mut sut = sut();
        let path: Vec<Point2> = (0..11).map(|i| Point2::new(i as f64, 0.0)).collect();
        let c = sut.command(Pose2::new(6.5, 0.3, 0.0), &path, 0.05);
        assert_eq!(c.progress_index, 6);
        // Robot pushed back: the same path keeps its progress.
        let c = sut.command(Pose2::new(2.0, 0.0, 0.0), &path, 0.05);
        assert_eq!(c.progress_index, 6);
        // A new path starting behind: progress = nearest segment to the robot.
        let shifted: Vec<Point2> = path.iter().map(|p| Point2::new(p.x, p.y + 0.1)).collect();
        let c = sut.command(Pose2::new(2.0, 0.0, 0.0), &shifted, 0.05);
        assert_eq!(c.progress_index, 1); // (2, 0.1) ends segment 1; ties go to the first
    }
}

//! The simulator's pure core: one [`Sim::step`] per sampling time, no clock, no IPC.
//!
//! [`Sim`] owns the ground-truth pose of a [`DiffDrive`], the wheel [`Encoders`] and the
//! [`Odometry`] built on them, the path [`Follower`], the [`CollisionCounter`], the current
//! goal and its `goal_seq`, the distance travelled on the current trip, and the latest
//! accepted path and obstacle set. Each step it decides (see [`Motion`]):
//!
//! 1. **Reached**: the odometry pose is within the follower's `goal_tolerance` of the goal.
//!    The robot stays stopped and reached until a new goal ([`Sim::set_goal`]) — or until an
//!    evasive path ([`PATH_EVADE`]) for the current goal arrives: the planner sends one when an
//!    obstacle is about to reach the robot where it stands, and while the latest path is
//!    evasive the robot follows it and is not "reached".
//! 2. Otherwise it **follows** the latest path only if the path was planned for the current
//!    goal (`goal_seq`; a path tagged [`NO_SEQ`] counts as the scenario goal 0), is fresh
//!    (`now - header.stamp_ns <= max_path_age_ns`), has a followable status (OK, STANDOFF, EVADE) and at least two
//!    waypoints. The follower steers on the **odometry** pose, what a real robot knows.
//! 3. Otherwise it **stops** (`v = w = 0`) for a [`StopReason`], checked in this order: no
//!    path yet, a path for another goal, stale, unsafe, no path found by the planner.
//!    It resumes as soon as a path passes every check.
//!
//! At the end of a standoff path ([`PATH_STANDOFF`]: the goal is covered) the robot waits
//! (`ROBOT_WAITING`); following an evasive path sets `ROBOT_EVADING`, and an evasive path
//! whose end lies behind the robot is driven backwards (a DWMR backs away as easily as it
//! drives on, where turning round first would take up to a second).
//!
//! The command is applied to the truth (exact arc), measured by the encoders (noise only
//! when configured) and integrated by the odometry; collisions and the minimum clearance are
//! judged on the **truth** against the latest obstacle set with the robot's radius.

use ipc_types::{
    Disc, Header, MAX_OBSTACLES, MAX_WAYPOINTS, MovingDisc, NO_SEQ, ObstacleSnapshot, PATH_EVADE,
    PATH_STANDOFF, PATH_UNSAFE, PlannedPath, Point2, Pose2, ROBOT_COLLIDING, ROBOT_EVADING,
    ROBOT_REACHED, ROBOT_SAFETY_SLOW, ROBOT_SAFETY_STOP, ROBOT_STOPPED_NO_PATH,
    ROBOT_STOPPED_STALE, ROBOT_STOPPED_UNSAFE, ROBOT_WAITING, RobotState, path_is_followable,
};

use crate::collision::{CollisionCounter, CollisionError};
use crate::follower::{Follower, FollowerError, FollowerParams};
use crate::kinematics::{DiffDrive, Twist, wrap_angle};
use crate::odometry::{EncoderError, EncoderNoise, Encoders, Odometry, OdometryError};
use crate::safety::{SafetyLayer, SafetyParams};

/// Everything a [`Sim`] is built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimParams {
    /// The robot's drive (wheel radius, track, speed limits).
    pub drive: DiffDrive,
    /// Follower tuning (its `goal_tolerance` also decides "reached").
    pub follower: FollowerParams,
    /// Encoder ticks per wheel revolution.
    pub ticks_per_rev: u32,
    /// Encoder noise (off by default).
    pub noise: EncoderNoise,
    /// Seed of the encoder noise.
    pub seed: u64,
    /// Robot disc radius for the collision judgement (m).
    pub robot_radius: f64,
    /// A path older than this (ns, by its header stamp) is stale: the robot stops.
    pub max_path_age_ns: u64,
    /// The reactive safety layer ([`SafetyLayer`]); `None`: off.
    pub safety: Option<SafetyParams>,
}

impl Default for SimParams {
    /// Paper drive and follower defaults, 1024 ticks, no noise, radius 0.2 m, 0.6 s max age,
    /// the safety layer on with its defaults.
    fn default() -> Self {
        Self {
            drive: DiffDrive::default(),
            follower: FollowerParams::default(),
            ticks_per_rev: 1024,
            noise: EncoderNoise::default(),
            seed: 0,
            robot_radius: 0.2,
            max_path_age_ns: 600_000_000,
            safety: Some(SafetyParams::default()),
        }
    }
}

/// Why a [`Sim`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The follower parameters are invalid.
    #[error(transparent)]
    Follower(#[from] FollowerError),
    /// The encoder parameters are invalid.
    #[error(transparent)]
    Encoders(#[from] EncoderError),
    /// The odometry parameters are invalid.
    #[error(transparent)]
    Odometry(#[from] OdometryError),
    /// The robot radius is invalid.
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// The start pose or the goal is not finite.
    #[error("start pose and goal must be finite")]
    NonFinite,
}

/// Why the robot is stopped (not reached, not following).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// No path has been accepted yet ([`ROBOT_STOPPED_NO_PATH`]).
    WaitingForPath,
    /// The latest path was planned for another goal ([`ROBOT_STOPPED_NO_PATH`]).
    OtherGoal,
    /// The latest path is older than the maximum age ([`ROBOT_STOPPED_STALE`]).
    Stale,
    /// The latest path is flagged [`PATH_UNSAFE`] ([`ROBOT_STOPPED_UNSAFE`]).
    Unsafe,
    /// The planner found no path, or the path has under two waypoints ([`ROBOT_STOPPED_NO_PATH`]).
    NoPath,
}

impl StopReason {
    /// The `ROBOT_STOPPED_*` status bit of this reason.
    pub const fn status_bit(self) -> u32 {
        match self {
            Self::WaitingForPath | Self::OtherGoal | Self::NoPath => ROBOT_STOPPED_NO_PATH,
            Self::Stale => ROBOT_STOPPED_STALE,
            Self::Unsafe => ROBOT_STOPPED_UNSAFE,
        }
    }

    /// A short description for logs.
    pub const fn describe(self) -> &'static str {
        match self {
            Self::WaitingForPath => "waiting for a first path",
            Self::OtherGoal => "the latest path is for another goal",
            Self::Stale => "the path is stale",
            Self::Unsafe => "the path is flagged unsafe",
            Self::NoPath => "the planner found no path",
        }
    }
}

/// What the robot did in the last step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Following the latest path.
    Following,
    /// Stopped, and why.
    Stopped(StopReason),
    /// At the goal (stays so until a new goal).
    Reached,
}

/// The simulated robot (see the module docs).
#[derive(Debug, Clone)]
pub struct Sim {
    drive: DiffDrive,
    tolerance: f64,
    max_path_age_ns: u64,
    encoders: Encoders,
    odometry: Odometry,
    follower: Follower,
    collisions: CollisionCounter,
    truth: Pose2,
    goal: Point2,
    goal_seq: u64,
    distance: f64,
    trip_started_ns: Option<u64>,
    path: Option<PlannedPath>,
    points: Vec<Point2>,
    obstacles: Vec<Disc>,
    /// The obstacles with their velocity estimates, and the stamp of their snapshot.
    moving: Vec<MovingDisc>,
    moving_stamp_ns: u64,
    speed_bound: f64,
    safety: Option<SafetyLayer>,
    /// What the safety layer did in the last step: (slowed, stopped).
    limited: (bool, bool),
    motion: Motion,
    twist: Twist,
    /// At the end of a standoff path.
    waiting: bool,
    /// Driving the latest path backwards (an evasive path behind the robot).
    reverse: bool,
    steps: u64,
}

impl Sim {
    /// A robot at `start` (truth and odometry) heading for `goal` with `goal_seq` 0.
    pub fn new(params: SimParams, start: Pose2, goal: Point2) -> Result<Self, SimError> {
        let finite = [start.x, start.y, start.theta, goal.x, goal.y];
        if !finite.iter().all(|v| v.is_finite()) {
            return Err(SimError::NonFinite);
        }
        Ok(Self {
            drive: params.drive,
            tolerance: params.follower.goal_tolerance,
            max_path_age_ns: params.max_path_age_ns,
            encoders: Encoders::new(params.ticks_per_rev, params.noise, params.seed)?,
            odometry: Odometry::new(params.drive, params.ticks_per_rev, start)?,
            follower: Follower::new(params.follower, params.drive)?,
            collisions: CollisionCounter::new(params.robot_radius)?,
            truth: start,
            goal,
            goal_seq: 0,
            distance: 0.0,
            trip_started_ns: None,
            path: None,
            points: Vec::with_capacity(MAX_WAYPOINTS),
            obstacles: Vec::with_capacity(MAX_OBSTACLES),
            moving: Vec::with_capacity(MAX_OBSTACLES),
            moving_stamp_ns: 0,
            speed_bound: 0.0,
            safety: params
                .safety
                .map(|p| SafetyLayer::new(p, params.drive, params.robot_radius)),
            limited: (false, false),
            motion: Motion::Stopped(StopReason::WaitingForPath),
            twist: Twist::default(),
            waiting: false,
            reverse: false,
            steps: 0,
        })
    }

    /// Switches to goal `seq` at `goal` when `seq` is newer than the current one: a new trip
    /// from the current pose (reached cleared, trip distance and start time reset). Returns
    /// false (and changes nothing) for an old or repeated `seq` or a non-finite goal.
    pub fn set_goal(&mut self, seq: u64, goal: Point2) -> bool {
        if seq == NO_SEQ || seq <= self.goal_seq || !(goal.x.is_finite() && goal.y.is_finite()) {
            return false;
        }
        self.goal = goal;
        self.goal_seq = seq;
        self.distance = 0.0;
        self.trip_started_ns = None;
        self.follower.reset();
        if self.motion == Motion::Reached {
            self.motion = Motion::Stopped(StopReason::WaitingForPath);
        }
        true
    }

    /// Takes `path` as the latest path, unless it was planned for an older goal than the
    /// current one (then it is ignored and false is returned). A path for a newer goal is
    /// kept but not followed until that goal arrives. The caller validates the message.
    pub fn accept_path(&mut self, path: &PlannedPath) -> bool {
        if path_goal(path) < self.goal_seq {
            return false;
        }
        self.points.clear();
        self.points.extend(path.points());
        self.path = Some(*path);
        // An evasive path that starts behind the robot is driven backwards.
        let pose = self.odometry.pose();
        self.reverse = path.status == PATH_EVADE
            && self.points.last().is_some_and(|end| {
                let bearing = (end.y - pose.y).atan2(end.x - pose.x);
                wrap_angle(bearing - pose.theta).abs() > std::f64::consts::FRAC_PI_2
            });
        true
    }

    /// Replaces the obstacle set the collisions are judged against (at most
    /// [`MAX_OBSTACLES`] are kept), without velocities.
    pub fn set_obstacles(&mut self, discs: impl IntoIterator<Item = Disc>) {
        self.obstacles.clear();
        self.obstacles.extend(discs.into_iter().take(MAX_OBSTACLES));
        self.moving.clear();
        self.moving
            .extend(self.obstacles.iter().copied().map(MovingDisc::still));
    }

    /// Takes a (validated) snapshot: the obstacles the collisions are judged against, and
    /// their velocity estimates and stamp for the safety layer.
    pub fn set_snapshot(&mut self, snapshot: &ObstacleSnapshot) {
        self.set_obstacles(snapshot.discs());
        self.moving.clear();
        self.moving.extend(snapshot.moving().take(MAX_OBSTACLES));
        self.moving_stamp_ns = snapshot.header.stamp_ns;
        self.speed_bound = snapshot.speed_bound_mps;
    }

    /// Advances `dt` seconds at time `now_ns` (see the module docs) and returns the state
    /// after the step; `header = { seq: step count, stamp_ns: now_ns }`. A non-finite or
    /// non-positive `dt` does not move the robot.
    pub fn step(&mut self, now_ns: u64, dt: f64) -> RobotState {
        let dt = if dt.is_finite() && dt > 0.0 { dt } else { 0.0 };
        self.trip_started_ns.get_or_insert(now_ns);
        self.check_reached();
        if self.motion != Motion::Reached {
            self.motion = match self.decide(now_ns) {
                Ok(()) => Motion::Following,
                Err(reason) => Motion::Stopped(reason),
            };
        }
        self.waiting = false;
        self.limited = (false, false);
        self.twist = if self.motion == Motion::Following {
            let pose = self.odometry.pose();
            let c = if self.reverse {
                self.follower.command_reverse(pose, &self.points, dt)
            } else {
                self.follower.command(pose, &self.points, dt)
            };
            self.waiting = c.reached && self.path.is_some_and(|p| p.status == PATH_STANDOFF);
            self.guard(now_ns, Twist { v: c.v, w: c.w })
        } else {
            Twist::default()
        };
        self.apply(dt);
        self.check_reached();
        let state = self.state(now_ns);
        self.steps += 1;
        state
    }

    /// What the robot did in the last step (before the first: waiting for a path).
    pub fn motion(&self) -> Motion {
        self.motion
    }

    /// The ground-truth pose.
    pub fn truth(&self) -> Pose2 {
        self.truth
    }

    /// The odometry estimate.
    pub fn odometry_pose(&self) -> Pose2 {
        self.odometry.pose()
    }

    /// The current goal and its seq (0: the scenario's goal).
    pub fn goal(&self) -> (Point2, u64) {
        (self.goal, self.goal_seq)
    }

    /// Ground-truth distance travelled on the current trip (m).
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// `now_ns` of the first step of the current trip.
    pub fn trip_started_ns(&self) -> Option<u64> {
        self.trip_started_ns
    }

    /// The latest accepted path.
    pub fn path(&self) -> Option<&PlannedPath> {
        self.path.as_ref()
    }

    /// The collision counter (episodes, contact now, minimum clearance).
    pub fn collisions(&self) -> &CollisionCounter {
        &self.collisions
    }

    /// Ok when the latest path may be followed now, else why not.
    fn decide(&self, now_ns: u64) -> Result<(), StopReason> {
        let Some(path) = &self.path else {
            return Err(StopReason::WaitingForPath);
        };
        if path_goal(path) != self.goal_seq {
            return Err(StopReason::OtherGoal);
        }
        if now_ns.saturating_sub(path.header.stamp_ns) > self.max_path_age_ns {
            return Err(StopReason::Stale);
        }
        match path.status {
            s if path_is_followable(s) && self.points.len() >= 2 => Ok(()),
            PATH_UNSAFE => Err(StopReason::Unsafe),
            ipc_types::PATH_STALE => Err(StopReason::Stale),
            _ => Err(StopReason::NoPath), // PATH_NO_PATH, or OK with under two waypoints
        }
    }

    fn check_reached(&mut self) {
        if self.odometry.pose().position().dist(self.goal) <= self.tolerance {
            self.motion = Motion::Reached;
        }
        if self.motion == Motion::Reached && self.evading() {
            self.motion = Motion::Following;
        }
    }

    /// `cmd` through the safety layer (if any).
    fn guard(&mut self, now_ns: u64, cmd: Twist) -> Twist {
        let Some(layer) = &self.safety else {
            return cmd;
        };
        let age = now_ns.saturating_sub(self.moving_stamp_ns) as f64 / 1e9;
        let l = layer.limit(
            self.odometry.pose(),
            cmd,
            &self.moving,
            age,
            self.speed_bound,
        );
        self.limited = (l.slowed, l.stopped);
        l.twist
    }

    /// True while the latest path is an evasive path for the current goal.
    fn evading(&self) -> bool {
        self.path
            .is_some_and(|p| p.status == PATH_EVADE && path_goal(&p) == self.goal_seq)
    }

    /// Moves the truth by the command, measures it with the encoders, integrates odometry,
    /// judges collisions.
    fn apply(&mut self, dt: f64) {
        let Twist { v, w } = self.twist;
        self.truth = self.drive.step(self.truth, v, w, dt);
        self.distance += v.abs() * dt;
        let wheels = self.drive.wheel_speeds(self.twist);
        let ticks = self.encoders.measure(wheels.right * dt, wheels.left * dt);
        self.odometry.update(ticks, dt);
        self.collisions.update(self.truth, &self.obstacles);
    }

    fn state(&self, now_ns: u64) -> RobotState {
        let mut status = match self.motion {
            Motion::Following => 0,
            Motion::Stopped(reason) => reason.status_bit(),
            Motion::Reached => ROBOT_REACHED,
        };
        if self.collisions.in_contact() {
            status |= ROBOT_COLLIDING;
        }
        if self.waiting {
            status |= ROBOT_WAITING;
        }
        if self.limited.1 {
            status |= ROBOT_SAFETY_STOP;
        } else if self.limited.0 {
            status |= ROBOT_SAFETY_SLOW;
        }
        if self.motion == Motion::Following && self.evading() {
            status |= ROBOT_EVADING;
        }
        RobotState {
            header: Header {
                seq: self.steps,
                stamp_ns: now_ns,
            },
            odom: self.odometry.pose().into(),
            truth: self.truth.into(),
            v_mps: self.twist.v,
            omega_radps: self.twist.w,
            distance_m: self.distance,
            goal_x: self.goal.x,
            goal_y: self.goal.y,
            goal_seq: self.goal_seq,
            path_seq: self.path.map_or(NO_SEQ, |p| p.header.seq),
            status,
            collisions: u32::try_from(self.collisions.collisions()).unwrap_or(u32::MAX),
            min_clearance_m: self.collisions.min_clearance(),
        }
    }
}

/// The goal a path was planned for; [`NO_SEQ`] (no goal message yet) is the scenario goal 0.
fn path_goal(path: &PlannedPath) -> u64 {
    if path.goal_seq == NO_SEQ {
        0
    } else {
        path.goal_seq
    }
}

#[cfg(test)]
mod tests;

//! What a ground-truth contact looked like, so every contact can be explained: when it
//! began, how fast the robot and the obstacle that touched it were moving, how deep it went,
//! what the robot was doing and which path status it had. The study and the soak both
//! record contacts with [`Contact::explain`] from the same messages a monitor receives.

use ipc_types::{
    MovingDisc, Point2, ROBOT_COLLIDING, ROBOT_EVADING, ROBOT_REACHED, ROBOT_SAFETY_STOP,
    ROBOT_STOPPED_NO_PATH, ROBOT_STOPPED_STALE, ROBOT_STOPPED_UNSAFE, ROBOT_WAITING, RobotState,
    path_status_name,
};

/// One contact episode's first moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// When the contact began (s since the run started).
    pub t_s: f64,
    /// The robot's ground-truth position.
    pub at: Point2,
    /// The robot's speed (m/s) in the step that made the contact.
    pub robot_speed: f64,
    /// Index of the obstacle the robot touched (the deepest).
    pub obstacle: usize,
    /// That obstacle's speed estimate (m/s).
    pub obstacle_speed: f64,
    /// How far the robot disc overlaps it (m, > 0).
    pub depth: f64,
    /// The status of the path the robot had (`PATH_*`), if any.
    pub path_status: Option<u32>,
    /// What the robot was doing, from its status bits.
    pub doing: Doing,
}

/// What the robot was doing when a contact began.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Doing {
    /// Following its path.
    Following,
    /// Following an evasive path.
    Evading,
    /// Waiting at a standoff point.
    Waiting,
    /// At its goal.
    AtGoal,
    /// Stopped by the safety layer.
    SafetyStop,
    /// Stopped: the path was stale.
    StoppedStale,
    /// Stopped: the path was unsafe.
    StoppedUnsafe,
    /// Stopped: there was no path.
    StoppedNoPath,
}

impl Doing {
    /// From a robot state's status bits.
    pub fn of(status: u32) -> Self {
        [
            (ROBOT_REACHED, Doing::AtGoal),
            (ROBOT_WAITING, Doing::Waiting),
            (ROBOT_SAFETY_STOP, Doing::SafetyStop),
            (ROBOT_STOPPED_STALE, Doing::StoppedStale),
            (ROBOT_STOPPED_UNSAFE, Doing::StoppedUnsafe),
            (ROBOT_STOPPED_NO_PATH, Doing::StoppedNoPath),
            (ROBOT_EVADING, Doing::Evading),
        ]
        .into_iter()
        .find(|(bit, _)| status & bit != 0)
        .map_or(Doing::Following, |(_, d)| d)
    }

    /// True when the robot was not moving on a path.
    pub fn stopped(self) -> bool {
        !matches!(self, Doing::Following | Doing::Evading)
    }

    /// A short name for tables and CSV.
    pub fn name(self) -> &'static str {
        match self {
            Doing::Following => "following",
            Doing::Evading => "evading",
            Doing::Waiting => "waiting",
            Doing::AtGoal => "at_goal",
            Doing::SafetyStop => "safety_stop",
            Doing::StoppedStale => "stopped_stale",
            Doing::StoppedUnsafe => "stopped_unsafe",
            Doing::StoppedNoPath => "stopped_no_path",
        }
    }
}

impl Contact {
    /// The contact of `state` (a state whose `ROBOT_COLLIDING` bit is set) with the deepest
    /// of `obstacles` for a robot disc of `robot_radius`, at `t_s`; `None` when the state
    /// is not in contact.
    pub fn explain(
        t_s: f64,
        state: &RobotState,
        obstacles: &[MovingDisc],
        robot_radius: f64,
        path_status: Option<u32>,
    ) -> Option<Contact> {
        if state.status & ROBOT_COLLIDING == 0 {
            return None;
        }
        let at = Point2::new(state.truth.x, state.truth.y);
        let (obstacle, m) = obstacles.iter().enumerate().min_by(|a, b| {
            let gap = |m: &MovingDisc| at.dist(m.disc.centre()) - m.disc.r;
            gap(a.1).total_cmp(&gap(b.1))
        })?;
        Some(Contact {
            t_s,
            at,
            robot_speed: state.v_mps.abs(),
            obstacle,
            obstacle_speed: m.speed(),
            depth: robot_radius - (at.dist(m.disc.centre()) - m.disc.r),
            path_status,
            doing: Doing::of(state.status),
        })
    }

    /// One line: `t=12.34s v=0.00 obstacle 2 at 0.45 m/s depth 0.031 m stopped_no_path path NO_PATH`.
    pub fn describe(&self) -> String {
        let status = self
            .path_status
            .and_then(path_status_name)
            .unwrap_or("none");
        format!(
            "t={:.2}s v={:.2} obstacle {} at {:.2} m/s depth {:.3} m {} path {status}",
            self.t_s,
            self.robot_speed,
            self.obstacle,
            self.obstacle_speed,
            self.depth,
            self.doing.name()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ipc_types::{Disc, PATH_NO_PATH, Pose2, PoseWire};

    fn state(x: f64, status: u32, v: f64) -> RobotState {
        RobotState {
            truth: PoseWire::from(Pose2::new(x, 0.0, 0.0)),
            v_mps: v,
            status,
            ..RobotState::default()
        }
    }

    #[test]
    fn explains_the_deepest_obstacle_and_what_the_robot_did() {
        let obstacles = [
            MovingDisc::new(Disc::new(5.0, 0.0, 1.0), 0.0, 0.0),
            MovingDisc::new(Disc::new(1.1, 0.0, 1.0), 0.3, 0.4),
        ];
        let s = state(0.0, ROBOT_COLLIDING | ROBOT_STOPPED_NO_PATH, 0.0);
        let c = Contact::explain(3.5, &s, &obstacles, 0.2, Some(PATH_NO_PATH)).unwrap();
        assert_eq!(c.obstacle, 1);
        assert!((c.obstacle_speed - 0.5).abs() < 1e-12);
        assert!((c.depth - 0.1).abs() < 1e-12, "{}", c.depth);
        assert_eq!(c.doing, Doing::StoppedNoPath);
        assert!(c.doing.stopped());
        assert_eq!(
            c.describe(),
            "t=3.50s v=0.00 obstacle 1 at 0.50 m/s depth 0.100 m stopped_no_path path NO_PATH"
        );
        assert_eq!(
            Contact::explain(0.0, &state(0.0, 0, 0.0), &obstacles, 0.2, None),
            None
        );
        assert_eq!(Doing::of(ROBOT_COLLIDING), Doing::Following);
        assert!(!Doing::of(ROBOT_EVADING).stopped());
    }
}

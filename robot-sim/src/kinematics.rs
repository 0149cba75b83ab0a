//! Differential wheeled mobile robot kinematics (paper §II-A, SPEC §5).
//!
//! The state is a [`Pose2`] `(x, y, theta)`. Wheel speeds and body velocities are related by
//! paper eq 1, `v = (w_r + w_l) r / 2`, `w = (w_r - w_l) r / D`; the body velocities are
//! limited to `|v| <= v_max`, `|w| <= w_max` (0.5 m/s and 3 rad/s in the paper).
//! Over a sampling time `t_s` with constant `(v, w)` the robot moves along a circular arc of
//! radius `rho = v / w`; [`integrate_arc`] evaluates the paper's rotation-matrix form
//! `[x y]' = R(theta_0) [rho sin(w t_s), rho (1 - cos(w t_s))]' + [x_0 y_0]'`,
//! `theta = theta_0 + w t_s`, written in terms of the travelled distance so that the
//! straight line (`w = 0`) is its continuous limit. Everything here is pure: `dt` is passed in.

use std::f64::consts::PI;

use ipc_types::Pose2;
use nalgebra::{Rotation2, Vector2};

/// The paper's linear speed limit (m/s).
pub const PAPER_V_MAX: f64 = 0.5;
/// The paper's angular speed limit (rad/s).
pub const PAPER_W_MAX: f64 = 3.0;

/// Below this turning angle (rad) per step, [`integrate_arc`] uses Taylor series for
/// `sin(phi)/phi` and `(1 - cos(phi))/phi`; their truncation error there is below 1e-18.
const SMALL_ANGLE: f64 = 1e-4;

/// Why a [`DiffDrive`] could not be built. Every value must be finite and > 0.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DiffDriveError {
    /// The wheel radius `r` (m).
    #[error("wheel radius must be finite and > 0, got {0}")]
    WheelRadius(f64),
    /// The track (distance between the wheels) `D` (m).
    #[error("track must be finite and > 0, got {0}")]
    Track(f64),
    /// The linear speed limit (m/s).
    #[error("v_max must be finite and > 0, got {0}")]
    VMax(f64),
    /// The angular speed limit (rad/s).
    #[error("w_max must be finite and > 0, got {0}")]
    WMax(f64),
}

/// Body velocities: linear `v` (m/s, forward positive) and angular `w` (rad/s, CCW positive).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Linear speed (m/s).
    pub v: f64,
    /// Angular speed (rad/s).
    pub w: f64,
}

/// Wheel angular speeds (rad/s), right and left.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelSpeeds {
    /// Right wheel (rad/s).
    pub right: f64,
    /// Left wheel (rad/s).
    pub left: f64,
}

/// A differential-drive robot: wheel radius, track and body speed limits (validated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiffDrive {
    wheel_radius: f64,
    track: f64,
    v_max: f64,
    w_max: f64,
}

impl Default for DiffDrive {
    /// A small research robot (r = 0.05 m, D = 0.3 m) with the paper's limits.
    fn default() -> Self {
        Self {
            wheel_radius: 0.05,
            track: 0.3,
            v_max: PAPER_V_MAX,
            w_max: PAPER_W_MAX,
        }
    }
}

fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

impl DiffDrive {
    /// A robot with wheel radius `r` and track `D` (m) and the paper's speed limits.
    pub fn new(wheel_radius: f64, track: f64) -> Result<Self, DiffDriveError> {
        Self::with_limits(wheel_radius, track, PAPER_V_MAX, PAPER_W_MAX)
    }

    /// A robot with explicit speed limits `v_max` (m/s) and `w_max` (rad/s).
    pub fn with_limits(
        wheel_radius: f64,
        track: f64,
        v_max: f64,
        w_max: f64,
    ) -> Result<Self, DiffDriveError> {
        if !positive(wheel_radius) {
            return Err(DiffDriveError::WheelRadius(wheel_radius));
        }
        if !positive(track) {
            return Err(DiffDriveError::Track(track));
        }
        if !positive(v_max) {
            return Err(DiffDriveError::VMax(v_max));
        }
        if !positive(w_max) {
            return Err(DiffDriveError::WMax(w_max));
        }
        Ok(Self {
            wheel_radius,
            track,
            v_max,
            w_max,
        })
    }

    /// Wheel radius `r` (m).
    pub fn wheel_radius(&self) -> f64 {
        self.wheel_radius
    }

    /// Track `D`, the distance between the wheels (m).
    pub fn track(&self) -> f64 {
        self.track
    }

    /// Linear speed limit (m/s).
    pub fn v_max(&self) -> f64 {
        self.v_max
    }

    /// Angular speed limit (rad/s).
    pub fn w_max(&self) -> f64 {
        self.w_max
    }

    /// Paper eq 1: body velocities from wheel speeds.
    pub fn twist(&self, wheels: WheelSpeeds) -> Twist {
        let r = self.wheel_radius;
        Twist {
            v: (wheels.right + wheels.left) * r / 2.0,
            w: (wheels.right - wheels.left) * r / self.track,
        }
    }

    /// The inverse of eq 1: `w_r = (v + w D / 2) / r`, `w_l = (v - w D / 2) / r`.
    pub fn wheel_speeds(&self, twist: Twist) -> WheelSpeeds {
        let half = twist.w * self.track / 2.0;
        WheelSpeeds {
            right: (twist.v + half) / self.wheel_radius,
            left: (twist.v - half) / self.wheel_radius,
        }
    }

    /// `(v, w)` brought within the limits by one common scale factor
    /// `s = min(1, v_max / |v|, w_max / |w|)`, so the direction and the curvature `w / v`
    /// (hence the arc the robot follows) are always preserved; only the speed along it drops.
    /// A NaN component counts as 0 and an infinite one is first clamped to its limit
    /// (its curvature is meaningless), so the result is always finite and within limits.
    pub fn saturate(&self, v: f64, w: f64) -> Twist {
        let v = sanitize(v, self.v_max);
        let w = sanitize(w, self.w_max);
        let s = 1.0_f64.min(self.v_max / v.abs()).min(self.w_max / w.abs());
        Twist { v: v * s, w: w * s }
    }

    /// [`saturate`](Self::saturate) for wheel commands: the wheel speeds scaled by the same
    /// common factor (eq 1 is linear, so the ratio `w_r / w_l` is preserved).
    pub fn saturate_wheels(&self, wheels: WheelSpeeds) -> WheelSpeeds {
        let t = self.twist(wheels);
        self.wheel_speeds(self.saturate(t.v, t.w))
    }

    /// The pose after `dt` seconds at constant `(v, w)`, by the exact arc ([`integrate_arc`]).
    /// The command is used as given (call [`saturate`](Self::saturate) first to enforce the
    /// limits); a non-finite `v`, `w` or `dt` leaves the pose unchanged.
    pub fn step(&self, pose: Pose2, v: f64, w: f64, dt: f64) -> Pose2 {
        if !(v.is_finite() && w.is_finite() && dt.is_finite()) {
            return pose;
        }
        integrate_arc(pose, v * dt, w * dt)
    }
}

fn sanitize(x: f64, limit: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else if x.is_infinite() {
        limit.copysign(x)
    } else {
        x
    }
}

/// The pose after travelling the signed distance `ds` (m) while turning by `dtheta` (rad)
/// along one circular arc (a straight line when `dtheta == 0`), starting from `pose`.
///
/// Paper form with `rho = ds / dtheta`: the chord in the robot frame is
/// `(rho sin(dtheta), rho (1 - cos(dtheta)))`, rotated by `R(theta_0)` into the world.
/// It is evaluated as `ds * (sin(phi)/phi, (1 - cos(phi))/phi)` with `phi = dtheta`, the
/// second factor as `2 sin^2(phi/2) / phi` (no cancellation) and both by Taylor series when
/// `|phi| < 1e-4`, so tiny turns are as accurate as large ones. The heading is wrapped to
/// `(-pi, pi]`. Non-finite inputs leave the pose unchanged.
pub fn integrate_arc(pose: Pose2, ds: f64, dtheta: f64) -> Pose2 {
    if !(ds.is_finite() && dtheta.is_finite()) {
        return pose;
    }
    let phi = dtheta;
    let (along, across) = if phi.abs() < SMALL_ANGLE {
        let phi2 = phi * phi;
        (1.0 - phi2 / 6.0, phi / 2.0 * (1.0 - phi2 / 12.0))
    } else {
        let half = (phi / 2.0).sin();
        (phi.sin() / phi, 2.0 * half * half / phi)
    };
    let chord = Rotation2::new(pose.theta) * Vector2::new(ds * along, ds * across);
    Pose2::new(
        pose.x + chord.x,
        pose.y + chord.y,
        wrap_angle(pose.theta + phi),
    )
}

/// `a` wrapped to `(-pi, pi]`; non-finite input is returned unchanged.
pub fn wrap_angle(a: f64) -> f64 {
    if !a.is_finite() || (a > -PI && a <= PI) {
        return a;
    }
    let w = a.rem_euclid(2.0 * PI); // [0, 2 pi)
    if w > PI { w - 2.0 * PI } else { w }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Pose2, b: Pose2, tol: f64) -> bool {
        (a.x - b.x).abs() <= tol
            && (a.y - b.y).abs() <= tol
            && wrap_angle(a.theta - b.theta).abs() <= tol
    }

    #[test]
    fn diff_drive_rejects_bad_parameters() {
        assert_eq!(
            DiffDrive::new(0.0, 0.3),
            Err(DiffDriveError::WheelRadius(0.0))
        );
        assert_eq!(DiffDrive::new(0.05, -1.0), Err(DiffDriveError::Track(-1.0)));
        assert!(matches!(
            DiffDrive::new(f64::NAN, 0.3),
            Err(DiffDriveError::WheelRadius(_))
        ));
        assert_eq!(
            DiffDrive::with_limits(0.05, 0.3, f64::INFINITY, 3.0),
            Err(DiffDriveError::VMax(f64::INFINITY))
        );
        assert_eq!(
            DiffDrive::with_limits(0.05, 0.3, 0.5, 0.0),
            Err(DiffDriveError::WMax(0.0))
        );
        let sut = DiffDrive::new(0.05, 0.3).unwrap();
        assert_eq!((sut.v_max(), sut.w_max()), (0.5, 3.0));
    }

    #[test]
    fn eq1_matches_the_paper_and_round_trips() {
        let sut = DiffDrive::new(0.05, 0.3).unwrap();
        let t = sut.twist(WheelSpeeds {
            right: 12.0,
            left: 8.0,
        });
        assert!((t.v - 0.5).abs() < 1e-15); // (12 + 8) * 0.05 / 2
        assert!((t.w - 2.0 / 3.0).abs() < 1e-15); // (12 - 8) * 0.05 / 0.3
        for &(v, w) in &[(0.3, 1.2), (-0.4, 0.0), (0.0, -3.0), (0.123, -0.456)] {
            let back = sut.twist(sut.wheel_speeds(Twist { v, w }));
            assert!(
                (back.v - v).abs() < 1e-14 && (back.w - w).abs() < 1e-14,
                "{v} {w}"
            );
        }
    }

    #[test]
    fn saturate_scales_both_and_keeps_curvature() {
        let sut = DiffDrive::default();
        assert_eq!(sut.saturate(0.2, -1.0), Twist { v: 0.2, w: -1.0 });
        let t = sut.saturate(1.0, 2.0); // v over by 2x
        assert!((t.v - 0.5).abs() < 1e-15 && (t.w - 1.0).abs() < 1e-15);
        let t = sut.saturate(0.4, -6.0); // w over by 2x
        assert!((t.v - 0.2).abs() < 1e-15 && (t.w + 3.0).abs() < 1e-15);
        let t = sut.saturate(-2.0, 12.0); // both over, w binds
        assert!((t.w - 3.0).abs() < 1e-15 && (t.w / t.v - 12.0 / -2.0).abs() < 1e-12);
        assert_eq!(sut.saturate(f64::NAN, 1.0), Twist { v: 0.0, w: 1.0 });
        let t = sut.saturate(f64::INFINITY, f64::NEG_INFINITY);
        assert_eq!(t, Twist { v: 0.5, w: -3.0 });
        let ws = sut.saturate_wheels(WheelSpeeds {
            right: 40.0,
            left: 20.0,
        });
        let t = sut.twist(ws);
        assert!(t.v <= 0.5 + 1e-12 && t.w.abs() <= 3.0 + 1e-12);
        assert!((ws.right / ws.left - 2.0).abs() < 1e-12);
    }

    #[test]
    fn full_circle_returns_to_start_with_radius_v_over_w() {
        let sut = DiffDrive::default();
        let (v, w) = (0.4, 1.6); // rho = 0.25 m
        let start = Pose2::new(1.0, -2.0, 0.7);
        let n = 1000;
        let dt = 2.0 * PI / w / n as f64;
        let centre = (
            start.x - 0.25 * start.theta.sin(),
            start.y + 0.25 * start.theta.cos(),
        );
        let mut p = start;
        for _ in 0..n {
            p = sut.step(p, v, w, dt);
            let rho = (p.x - centre.0).hypot(p.y - centre.1);
            assert!((rho - 0.25).abs() < 1e-12, "rho = {rho}");
        }
        assert!(close(p, start, 1e-11), "{p:?}");
    }

    #[test]
    fn straight_line_and_pure_rotation() {
        let sut = DiffDrive::default();
        let p = sut.step(Pose2::new(1.0, 1.0, PI / 6.0), 0.5, 0.0, 2.0);
        assert!(close(
            p,
            Pose2::new(1.0 + 3f64.sqrt() / 2.0, 1.5, PI / 6.0),
            1e-15
        ));
        let p = sut.step(Pose2::new(1.0, 1.0, 3.0), 0.0, 3.0, 0.5);
        assert_eq!((p.x, p.y), (1.0, 1.0));
        assert!((p.theta - wrap_angle(4.5)).abs() < 1e-15);
    }

    #[test]
    fn tiny_turn_is_continuous_with_straight_line() {
        let start = Pose2::new(0.0, 0.0, 0.3);
        for &phi in &[1e-12, 1e-6, 9.99e-5, 1.0001e-4, 1e-3] {
            let p = integrate_arc(start, 1.0, phi);
            // Exact chord of an arc of length 1 turning by phi: length 2 sin(phi/2)/phi,
            // direction theta + phi/2.
            let c = 2.0 * (phi / 2.0).sin() / phi;
            let ex = c * (0.3 + phi / 2.0).cos();
            let ey = c * (0.3 + phi / 2.0).sin();
            assert!(
                (p.x - ex).abs() < 1e-15 && (p.y - ey).abs() < 1e-15,
                "phi {phi}"
            );
        }
    }

    #[test]
    fn two_half_steps_equal_one_step() {
        let sut = DiffDrive::default();
        let start = Pose2::new(-3.0, 2.0, -2.5);
        for &(v, w) in &[
            (0.5, 3.0),
            (0.3, -0.7),
            (0.5, 1e-6),
            (-0.2, 2.0),
            (0.0, -3.0),
        ] {
            let one = sut.step(start, v, w, 0.8);
            let two = sut.step(sut.step(start, v, w, 0.4), v, w, 0.4);
            assert!(close(one, two, 1e-14), "{v} {w}: {one:?} vs {two:?}");
        }
    }

    #[test]
    fn negative_dt_undoes_a_step_and_bad_input_is_ignored() {
        let sut = DiffDrive::default();
        let start = Pose2::new(0.5, 0.25, 1.0);
        let back = sut.step(sut.step(start, 0.4, -2.0, 0.3), 0.4, -2.0, -0.3);
        assert!(close(back, start, 1e-15));
        assert_eq!(sut.step(start, f64::NAN, 1.0, 0.1), start);
        assert_eq!(sut.step(start, 0.1, 1.0, f64::INFINITY), start);
    }

    #[test]
    fn wrap_angle_lands_in_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-15);
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-15);
        assert!(wrap_angle(f64::NAN).is_nan());
    }
}

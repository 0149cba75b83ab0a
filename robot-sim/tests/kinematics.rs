//! Properties of the DWMR model over random commands.

use ipc_types::Pose2;
use proptest::prelude::*;
use robot_sim::kinematics::wrap_angle;
use robot_sim::{DiffDrive, Twist};

proptest! {
    #[test]
    fn saturate_respects_limits_and_keeps_curvature(v in -10.0..10.0_f64, w in -50.0..50.0_f64) {
        let sut = DiffDrive::default();
        let t = sut.saturate(v, w);
        prop_assert!(t.v.abs() <= 0.5 + 1e-12 && t.w.abs() <= 3.0 + 1e-12);
        prop_assert!(t.v * v >= 0.0 && t.w * w >= 0.0);
        // Same direction in the (v, w) plane: the cross product vanishes.
        prop_assert!((t.v * w - t.w * v).abs() <= 1e-9 * (1.0 + v.abs() + w.abs()));
        if v.abs() <= 0.5 && w.abs() <= 3.0 {
            prop_assert_eq!(t, Twist { v, w });
        }
    }

    #[test]
    fn steps_compose(v in -0.5..0.5_f64, w in -3.0..3.0_f64, a in 0.0..1.0_f64, b in 0.0..1.0_f64,
                     theta in -3.2..3.2_f64) {
        let sut = DiffDrive::default();
        let start = Pose2::new(0.3, -0.7, theta);
        let one = sut.step(start, v, w, a + b);
        let two = sut.step(sut.step(start, v, w, a), v, w, b);
        prop_assert!((one.x - two.x).abs() < 1e-12 && (one.y - two.y).abs() < 1e-12);
        prop_assert!(wrap_angle(one.theta - two.theta).abs() < 1e-12);
    }

    #[test]
    fn wheel_speeds_round_trip(v in -0.5..0.5_f64, w in -3.0..3.0_f64) {
        let sut = DiffDrive::new(0.033, 0.16).unwrap();
        let t = sut.twist(sut.wheel_speeds(Twist { v, w }));
        prop_assert!((t.v - v).abs() < 1e-13 && (t.w - w).abs() < 1e-13);
    }
}

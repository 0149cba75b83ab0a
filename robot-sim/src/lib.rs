//! Differential wheeled mobile robot (DWMR): kinematics, odometry, path follower.

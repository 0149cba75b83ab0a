//! Wheel encoders and encoder odometry (paper §II-A, SPEC §5).
//!
//! [`Encoders`] turn the true rotation of each wheel over one time step into whole tick
//! counts. The fractional part of every count is carried to the next step, so the cumulative
//! count always stays within half a tick of the (noisy) rotation: quantisation alone never
//! makes the estimate drift. Optional noise, off by default, from a generator seeded once:
//! a multiplicative *slip* error per wheel and step, and an additive Gaussian *tick* error.
//! [`Odometry`] integrates measured ticks into a pose with the same exact-arc formula as the
//! ground truth ([`integrate_arc`]), so with noise off the two agree up to the quantisation.

use std::f64::consts::TAU;

use ipc_types::Pose2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use crate::kinematics::{DiffDrive, Twist, integrate_arc};

/// Encoder noise. Both parts are standard deviations; zero (the default) switches them off.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EncoderNoise {
    /// Relative error of each wheel's measured rotation per step: the encoder sees
    /// `true * (1 + slip * n)`, `n ~ N(0, 1)` drawn per wheel and step (e.g. 0.02).
    pub slip: f64,
    /// Additive error per wheel and step, in ticks: `tick_sigma * n`, `n ~ N(0, 1)`.
    pub tick_sigma: f64,
}

/// Why [`Encoders`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum EncoderError {
    /// Ticks per revolution must be > 0.
    #[error("ticks_per_rev must be > 0")]
    TicksPerRev,
    /// The slip deviation must be finite and >= 0.
    #[error("slip must be finite and >= 0, got {0}")]
    Slip(f64),
    /// The tick deviation must be finite and >= 0.
    #[error("tick_sigma must be finite and >= 0, got {0}")]
    TickSigma(f64),
}

/// Why an [`Odometry`] could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum OdometryError {
    /// Ticks per revolution must be > 0.
    #[error("ticks_per_rev must be > 0")]
    TicksPerRev,
}

/// Tick counts of both wheels over one step (signed: negative when a wheel turns backwards).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WheelTicks {
    /// Right wheel.
    pub right: i64,
    /// Left wheel.
    pub left: i64,
}

/// Two quantising wheel encoders with optional, seeded noise.
#[derive(Debug, Clone)]
pub struct Encoders {
    ticks_per_rad: f64,
    noise: EncoderNoise,
    rng: ChaCha8Rng,
    /// Fractional tick counts carried over, right and left, each in [-0.5, 0.5].
    carry: [f64; 2],
}

impl Encoders {
    /// Encoders with `ticks_per_rev` ticks per wheel revolution; the noise draws come from
    /// a `ChaCha8Rng` seeded with `seed`, so a run is reproducible per seed.
    pub fn new(ticks_per_rev: u32, noise: EncoderNoise, seed: u64) -> Result<Self, EncoderError> {
        if ticks_per_rev == 0 {
            return Err(EncoderError::TicksPerRev);
        }
        if !(noise.slip.is_finite() && noise.slip >= 0.0) {
            return Err(EncoderError::Slip(noise.slip));
        }
        if !(noise.tick_sigma.is_finite() && noise.tick_sigma >= 0.0) {
            return Err(EncoderError::TickSigma(noise.tick_sigma));
        }
        Ok(Self {
            ticks_per_rad: f64::from(ticks_per_rev) / TAU,
            noise,
            rng: ChaCha8Rng::seed_from_u64(seed),
            carry: [0.0; 2],
        })
    }

    /// The ticks counted while the wheels turn by `right_rad` and `left_rad` (rad, true
    /// rotation over the step, e.g. wheel speed times `dt`). Non-finite rotations count as 0.
    /// Draws two normals per noise part in use, right wheel first.
    pub fn measure(&mut self, right_rad: f64, left_rad: f64) -> WheelTicks {
        let right = self.count(0, right_rad);
        let left = self.count(1, left_rad);
        WheelTicks { right, left }
    }

    fn count(&mut self, wheel: usize, rad: f64) -> i64 {
        let mut ticks = if rad.is_finite() {
            rad * self.ticks_per_rad
        } else {
            0.0
        };
        if self.noise.slip > 0.0 {
            let n: f64 = self.rng.sample(StandardNormal);
            ticks *= 1.0 + self.noise.slip * n;
        }
        if self.noise.tick_sigma > 0.0 {
            let n: f64 = self.rng.sample(StandardNormal);
            ticks += self.noise.tick_sigma * n;
        }
        let total = self.carry[wheel] + ticks;
        let whole = total.round();
        self.carry[wheel] = total - whole;
        // An absurd rotation saturates instead of wrapping (`as` clamps to the i64 range).
        whole as i64
    }
}

/// Dead reckoning from encoder ticks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Odometry {
    drive: DiffDrive,
    rad_per_tick: f64,
    pose: Pose2,
    twist: Twist,
}

impl Odometry {
    /// Odometry for `drive` (its wheel radius and track) and encoders of `ticks_per_rev`,
    /// starting at `start`.
    pub fn new(drive: DiffDrive, ticks_per_rev: u32, start: Pose2) -> Result<Self, OdometryError> {
        if ticks_per_rev == 0 {
            return Err(OdometryError::TicksPerRev);
        }
        let rad_per_tick = TAU / f64::from(ticks_per_rev);
        Ok(Self {
            drive,
            rad_per_tick,
            pose: start,
            twist: Twist::default(),
        })
    }

    /// Integrates one step's ticks over `dt` seconds by eq 1 and the exact arc, and returns
    /// the new pose estimate. `dt` only feeds the velocity estimate ([`twist`](Self::twist));
    /// with a non-positive or non-finite `dt` that estimate is zero.
    pub fn update(&mut self, ticks: WheelTicks, dt: f64) -> Pose2 {
        let right = ticks.right as f64 * self.rad_per_tick;
        let left = ticks.left as f64 * self.rad_per_tick;
        let r = self.drive.wheel_radius();
        let ds = (right + left) * r / 2.0;
        let dtheta = (right - left) * r / self.drive.track();
        self.pose = integrate_arc(self.pose, ds, dtheta);
        self.twist = if dt.is_finite() && dt > 0.0 {
            Twist {
                v: ds / dt,
                w: dtheta / dt,
            }
        } else {
            Twist::default()
        };
        self.pose
    }

    /// The current pose estimate.
    pub fn pose(&self) -> Pose2 {
        self.pose
    }

    /// The body velocities measured over the last step.
    pub fn twist(&self) -> Twist {
        self.twist
    }

    /// Restarts dead reckoning from `pose` (velocity estimate cleared).
    pub fn reset(&mut self, pose: Pose2) {
        self.pose = pose;
        self.twist = Twist::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encoders_reject_bad_parameters() {
        let off = EncoderNoise::default();
        assert_eq!(
            Encoders::new(0, off, 1).err(),
            Some(EncoderError::TicksPerRev)
        );
        let bad = EncoderNoise { slip: -0.1, ..off };
        assert_eq!(
            Encoders::new(100, bad, 1).err(),
            Some(EncoderError::Slip(-0.1))
        );
        let bad = EncoderNoise {
            tick_sigma: f64::NAN,
            ..off
        };
        assert!(matches!(
            Encoders::new(100, bad, 1),
            Err(EncoderError::TickSigma(_))
        ));
        let drive = DiffDrive::default();
        assert_eq!(
            Odometry::new(drive, 0, Pose2::default()),
            Err(OdometryError::TicksPerRev)
        );
    }

    #[test]
    fn quantisation_carries_remainders() {
        let mut sut = Encoders::new(100, EncoderNoise::default(), 0).unwrap();
        let step = TAU / 100.0 * 0.3; // 0.3 tick per step
        let (mut total, mut counted) = (0.0, 0_i64);
        for _ in 0..10_000 {
            let t = sut.measure(step, -2.0 * step);
            assert!(t.right == 0 || t.right == 1, "{t:?}");
            total += 0.3;
            counted += t.right;
            assert!((counted as f64 - total).abs() <= 0.5 + 1e-9);
        }
        assert_eq!(counted, 3000);
        assert_eq!(sut.measure(f64::NAN, 0.0), WheelTicks { right: 0, left: 0 });
    }

    #[test]
    fn odometry_integrates_ticks_by_eq1() {
        let drive = DiffDrive::new(0.05, 0.3).unwrap();
        let mut sut = Odometry::new(drive, 1000, Pose2::default()).unwrap();
        // Both wheels one revolution: straight ahead by 2 pi r.
        let p = sut.update(
            WheelTicks {
                right: 1000,
                left: 1000,
            },
            2.0,
        );
        assert!((p.x - TAU * 0.05).abs() < 1e-15 && p.y == 0.0 && p.theta == 0.0);
        assert!((sut.twist().v - TAU * 0.05 / 2.0).abs() < 1e-15);
        // Opposite half revolutions: turn in place by (pi - (-pi)) r / D.
        sut.reset(Pose2::default());
        let p = sut.update(
            WheelTicks {
                right: 500,
                left: -500,
            },
            1.0,
        );
        assert!(p.x.abs() < 1e-15 && p.y.abs() < 1e-15);
        assert!((p.theta - crate::kinematics::wrap_angle(TAU * 0.05 / 0.3)).abs() < 1e-12);
    }
}

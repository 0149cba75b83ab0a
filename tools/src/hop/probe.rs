//! The messages a hop run sends: real message types of the system, filled to full size,
//! with one field borrowed to carry the echo's receive time back in the pong.

use ipc_types::{
    Header, MAX_OBSTACLES, MAX_WAYPOINTS, Message, ObstacleSnapshot, ObstacleWire, PATH_OK,
    PlannedPath, PoseWire, RobotState,
};

/// A message type a hop run can send: a full-size template, and where the echo writes the
/// time it received the ping (`CLOCK_MONOTONIC` ns).
///
/// The pong's header is `{ seq: <the ping's seq>, stamp_ns: <the echo's publish time> }`.
pub trait Probe: Message {
    /// `--message` name.
    const NAME: &'static str;

    /// A representative message with every array entry in use (the copy into shared memory
    /// is the full struct whatever the count, but a realistic message costs nothing).
    fn template() -> Self;

    /// Sets the header.
    fn set_header(&mut self, header: Header);

    /// Writes the echo's receive time into the borrowed field.
    fn set_echo_rx_ns(&mut self, ns: u64);

    /// Reads the echo's receive time back.
    fn echo_rx_ns(&self) -> u64;
}

impl Probe for RobotState {
    const NAME: &'static str = "state";

    fn template() -> Self {
        let pose = PoseWire {
            x: 1.0,
            y: 2.0,
            theta: 0.5,
        };
        Self {
            odom: pose,
            truth: pose,
            v_mps: 0.5,
            omega_radps: 0.1,
            ..Self::default()
        }
    }

    fn set_header(&mut self, header: Header) {
        self.header = header;
    }

    /// Borrowed field: `goal_seq`.
    fn set_echo_rx_ns(&mut self, ns: u64) {
        self.goal_seq = ns;
    }

    fn echo_rx_ns(&self) -> u64 {
        self.goal_seq
    }
}

impl Probe for ObstacleSnapshot {
    const NAME: &'static str = "obstacles";

    fn template() -> Self {
        let mut s = Self {
            count: MAX_OBSTACLES as u32,
            period_s: 0.2,
            ..Self::default()
        };
        for (i, o) in s.obstacles.iter_mut().enumerate() {
            *o = ObstacleWire {
                x: i as f64,
                y: 1.0,
                r: 0.5,
                ..ObstacleWire::default()
            };
        }
        s
    }

    fn set_header(&mut self, header: Header) {
        self.header = header;
    }

    /// Borrowed field: `period_s`, holding the bits of the u64 (lossless).
    fn set_echo_rx_ns(&mut self, ns: u64) {
        self.period_s = f64::from_bits(ns);
    }

    fn echo_rx_ns(&self) -> u64 {
        self.period_s.to_bits()
    }
}

impl Probe for PlannedPath {
    const NAME: &'static str = "path";

    fn template() -> Self {
        let mut p = Self {
            status: PATH_OK,
            count: MAX_WAYPOINTS as u32,
            ..Self::default()
        };
        for (i, w) in p.waypoints.iter_mut().enumerate() {
            *w = [i as f64 * 0.1, 1.0];
        }
        p
    }

    fn set_header(&mut self, header: Header) {
        self.header = header;
    }

    /// Borrowed field: `obstacles_stamp_ns`.
    fn set_echo_rx_ns(&mut self, ns: u64) {
        self.obstacles_stamp_ns = ns;
    }

    fn echo_rx_ns(&self) -> u64 {
        self.obstacles_stamp_ns
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn carries<T: Probe>() {
        let mut m = T::template();
        for ns in [1, 123_456_789_012_345, u64::MAX / 3] {
            m.set_echo_rx_ns(ns);
            assert_eq!(m.echo_rx_ns(), ns, "{}", T::NAME);
        }
        m.set_header(Header {
            seq: 7,
            stamp_ns: 9,
        });
        assert_eq!(
            *m.header(),
            Header {
                seq: 7,
                stamp_ns: 9
            }
        );
    }

    #[test]
    fn every_probe_carries_the_echo_time_losslessly() {
        carries::<RobotState>();
        carries::<ObstacleSnapshot>();
        carries::<PlannedPath>();
    }

    #[test]
    fn templates_are_valid_messages() {
        let now = ipc_types::now_ns();
        assert!(RobotState::template().validate(now).is_ok());
        assert!(ObstacleSnapshot::template().validate(now).is_ok());
        assert!(PlannedPath::template().validate(now).is_ok());
    }
}

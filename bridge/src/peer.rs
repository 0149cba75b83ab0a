//! A bare Zenoh peer of the bridge's own configuration, for tests and tools: connects to a
//! bridge and puts raw bytes on a key (e.g. wrong-size or invalid messages).

use std::time::{Duration, Instant};

use anyhow::{Result, anyhow, bail};
use zenoh::Wait;

/// A Zenoh session connected to one endpoint.
pub struct Peer {
    session: zenoh::Session,
}

impl Peer {
    /// Connects to `endpoint` (`tcp/HOST:PORT`) and waits, at most `timeout`, for the link.
    pub fn connect(endpoint: &str, timeout: Duration) -> Result<Peer> {
        let session = crate::open_session(None, Some(endpoint))?;
        let deadline = Instant::now() + timeout;
        while session.info().peers_zid().wait().count() == 0 {
            if Instant::now() >= deadline {
                bail!("no link to {endpoint} within {timeout:?}");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        Ok(Peer { session })
    }

    /// Puts `bytes` on `key` once a subscriber of the key is known (at most `timeout`).
    pub fn put(&self, key: &str, bytes: Vec<u8>, timeout: Duration) -> Result<()> {
        let publisher = self
            .session
            .declare_publisher(key.to_owned())
            .wait()
            .map_err(|e| anyhow!("declare a publisher on {key}: {e}"))?;
        let deadline = Instant::now() + timeout;
        while !publisher
            .matching_status()
            .wait()
            .map(|s| s.matching())
            .unwrap_or(false)
        {
            if Instant::now() >= deadline {
                bail!("no subscriber of {key} within {timeout:?}");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        publisher
            .put(bytes)
            .wait()
            .map_err(|e| anyhow!("put on {key}: {e}"))
    }
}

impl Drop for Peer {
    fn drop(&mut self) {
        let _ = self.session.close().wait();
    }
}

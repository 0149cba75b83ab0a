//! [`Recorder`]: a recording in a thread of this process (`launch --record`, `soak --record`).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::Duration;

use anyhow::{Context, Result, anyhow};

use super::{RecordConfig, RecordStats, record};

/// A recording running in a thread of this process (`launch --record`, `soak --record`).
/// Dropping it without [`Recorder::stop`] stops the recording too (and completes the file).
pub struct Recorder {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<Result<RecordStats>>>,
}

impl Recorder {
    /// Starts recording and returns once the recorder is subscribed to every topic.
    pub fn start(cfg: RecordConfig) -> Result<Recorder> {
        let stop = Arc::new(AtomicBool::new(false));
        let (ready_tx, ready_rx) = mpsc::channel();
        let flag = Arc::clone(&stop);
        let thread = std::thread::Builder::new()
            .name("recorder".into())
            .spawn(move || {
                record(&cfg, &flag, move || {
                    let _ = ready_tx.send(());
                })
            })
            .context("start the recorder thread")?;
        if ready_rx.recv_timeout(Duration::from_secs(10)).is_err() {
            stop.store(true, Ordering::Relaxed);
            return match thread.join() {
                Ok(Err(e)) => Err(e),
                _ => Err(anyhow!("the recorder did not start within 10 s")),
            };
        }
        Ok(Recorder {
            stop,
            thread: Some(thread),
        })
    }

    /// Stops recording (within one 100 ms tick), completes the file and returns the stats.
    pub fn stop(mut self) -> Result<RecordStats> {
        self.stop.store(true, Ordering::Relaxed);
        let thread = self
            .thread
            .take()
            .context("the recorder was stopped already")?;
        thread
            .join()
            .map_err(|_| anyhow!("the recorder thread panicked"))?
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

//! SIGTERM and SIGINT end `WaitSet::wait_and_process` on a node from `open_node`.
//! Its own test binary: signals are process-wide.
#![allow(unsafe_code)] // libc::kill
#![allow(clippy::unwrap_used)] // a test binary

use core::time::Duration;
use std::time::Instant;

use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::Goal;
use node_runtime::transport::{Inbox, PrivateDomain, Svc, open_node};

fn run_until_signal(signal: libc::c_int) -> (WaitSetRunResult, Duration) {
    let domain = PrivateDomain::new("signal").unwrap();
    let node = open_node("signal", domain.config()).unwrap();
    let inbox = Inbox::<Goal>::open(&node, "ns").unwrap();
    let waitset = WaitSetBuilder::new().create::<Svc>().unwrap();
    let _notification = waitset.attach_notification(inbox.listener()).unwrap();
    // The signal may land on any thread; the interval makes the WaitSet look at the
    // termination flag at least every 50 ms even when its epoll_wait is not interrupted.
    let _tick = waitset.attach_interval(Duration::from_millis(50)).unwrap();
    let killer = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(150));
        // SAFETY: plain syscalls on our own pid.
        unsafe { libc::kill(libc::getpid(), signal) };
    });
    let t0 = Instant::now();
    let result = waitset
        .wait_and_process(|_| CallbackProgression::Continue)
        .unwrap();
    killer.join().unwrap();
    (result, t0.elapsed())
}

#[test]
fn sigterm_and_sigint_end_wait_and_process() {
    for signal in [libc::SIGTERM, libc::SIGINT] {
        let (result, elapsed) = run_until_signal(signal);
        assert!(
            matches!(
                result,
                WaitSetRunResult::TerminationRequest | WaitSetRunResult::Interrupt
            ),
            "signal {signal}: {result:?}"
        );
        assert!(
            elapsed >= Duration::from_millis(100),
            "returned before the signal: {elapsed:?}"
        );
        assert!(
            elapsed < Duration::from_secs(5),
            "signal {signal}: {elapsed:?}"
        );
    }
}

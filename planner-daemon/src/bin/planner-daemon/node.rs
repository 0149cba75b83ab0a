//! The planner daemon's iceoryx2 side: node, ports, the WaitSet loop and the logs. The
//! decisions are made, and the messages built, by the pure [`Replanner`]; this is the only
//! module of the planner that touches iceoryx2, the clock or the logs.
//!
//! Ports (namespace `ns`): `Inbox<ObstacleSnapshot>` on `replan/ns/obstacles` (attached with a
//! deadline of `--stale-periods` obstacle periods), `Inbox<Goal>` on `replan/ns/goal`
//! (attached), `Inbox<RobotState>` on `replan/ns/robot_state` (drained before planning, never
//! waited on) and `Topic<PlannedPath>` on `replan/ns/path`. A 10 s interval logs a summary.
//!
//! Each wake collects what happened, then acts once: a new valid snapshot or a new goal
//! replans (unless the robot reports the current goal reached: idle until a new goal; a new
//! goal with the next snapshot due within the budget is planned on that snapshot,
//! [`crate::cadence`]); the
//! first missed deadline of an outage cleans up dead nodes and re-publishes the last path as
//! stale ([`ipc_types::PATH_STALE`]) so the robot stops; SIGINT/SIGTERM end the loop.

use std::time::{Duration, Instant};

use anyhow::Context;
use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetRunResult;
use ipc_types::{Goal, ObstacleSnapshot, PlannedPath, RobotState, now_ns};
use node_runtime::transport::{Inbox, Svc, Topic, iceoryx_config, open_node};
use planner::Planner;
use planner::replan::publish;
use planner::replan::{Attempt, Cycle, Missed, Rejected, Replanner, Skip};
use planner_daemon::flags::ROBOT_CLEARANCE;
use tracing::{debug, info, trace, warn};

use crate::args::Args;
use crate::cadence::Cadence;

/// The iceoryx2 node name.
pub const NODE_NAME: &str = "planner";
/// How often the INFO summary is logged.
pub const SUMMARY_PERIOD: Duration = Duration::from_secs(10);

/// Runs the daemon until SIGINT/SIGTERM (`Ok`), or fails at start-up (bad input: exit 2)
/// or on an iceoryx2 error.
pub fn run(args: Args) -> anyhow::Result<()> {
    let scenario = args.node.load_scenario()?;
    let namespace = args.node.namespace(&scenario)?;
    let clearance = args.planner.clearance_or(ROBOT_CLEARANCE);
    let planner = Planner::new(args.planner_config(&scenario, clearance), args.planner.seed)?;
    let replanner = Replanner::new(planner, args.budget(), scenario.start, scenario.goal)
        .with_config(args.replan_config());
    let stale_after = args.stale_after(&scenario);

    let config = iceoryx_config(args.node.iox_prefix.as_deref())?;
    let node = open_node(NODE_NAME, &config)?;
    let obstacles = Inbox::<ObstacleSnapshot>::open(&node, &namespace)?;
    let states = Inbox::<RobotState>::open(&node, &namespace)?;
    let goals = Inbox::<Goal>::open(&node, &namespace)?;
    let paths = Topic::<PlannedPath>::open(&node, &namespace)?;
    let waitset = WaitSetBuilder::new()
        .create::<Svc>()
        .context("cannot create the WaitSet")?;
    let obstacle_guard = waitset
        .attach_deadline(obstacles.listener(), stale_after)
        .context("cannot attach the obstacle listener")?;
    let goal_guard = waitset
        .attach_notification(goals.listener())
        .context("cannot attach the goal listener")?;
    let summary_guard = waitset
        .attach_interval(SUMMARY_PERIOD)
        .context("cannot attach the summary interval")?;

    let mut daemon = Daemon {
        node: &node,
        obstacles: &obstacles,
        states: &states,
        goals: &goals,
        paths,
        replanner,
        stale_after,
        cadence: Cadence::default(),
        goal_pending: false,
        log: LogState::default(),
    };
    info!(
        namespace,
        scenario = %args.node.world.scenario.display(),
        algorithm = %args.planner.algorithm,
        variant = %args.planner.variant,
        budget_ms = args.budget_ms,
        clearance_m = clearance,
        motion_periods = args.motion_periods,
        profile = %args.profile.profile(),
        stale_ms = stale_after.as_millis() as u64,
        "ready"
    );
    // Whatever arrived before the listeners existed (history) is read once up front.
    let mut wake = Wake {
        goal: true,
        obstacles: true,
        ..Wake::default()
    };
    loop {
        daemon.act(wake);
        wake = Wake::default();
        let result = waitset
            .wait_and_process_once(|id| {
                wake.goal |= id.has_event_from(&goal_guard);
                wake.obstacles |= id.has_event_from(&obstacle_guard);
                wake.missed |= id.has_missed_deadline(&obstacle_guard);
                wake.summary |= id.has_event_from(&summary_guard);
                CallbackProgression::Continue
            })
            .context("WaitSet failed")?;
        match result {
            WaitSetRunResult::TerminationRequest => {
                info!("stopping on signal");
                return Ok(());
            }
            // epoll_wait also fails with EINTR when the process is stopped and continued
            // (SIGSTOP/SIGTSTP, then SIGCONT), which iceoryx2 reports as `Interrupt`: wait
            // again. A real SIGINT/SIGTERM is still pending, and the next wait reports it.
            WaitSetRunResult::Interrupt => debug!("WaitSet interrupted: waiting again"),
            _ => {}
        }
    }
}

/// What one WaitSet wake reported.
#[derive(Debug, Clone, Copy, Default)]
struct Wake {
    goal: bool,
    obstacles: bool,
    missed: bool,
    summary: bool,
}

/// What has been logged already (WARN once per streak or outage, INFO once per idle period).
#[derive(Debug, Default)]
struct LogState {
    last_status: u32,
    idle: bool,
    waiting_logged: bool,
    overrun_warned: bool,
}

/// The ports and the state the loop works on.
struct Daemon<'a> {
    node: &'a Node<Svc>,
    obstacles: &'a Inbox<ObstacleSnapshot>,
    states: &'a Inbox<RobotState>,
    goals: &'a Inbox<Goal>,
    paths: Topic<PlannedPath>,
    replanner: Replanner,
    stale_after: Duration,
    cadence: Cadence,
    /// A new goal not planned for yet (deferred to the next snapshot).
    goal_pending: bool,
    log: LogState,
}

impl Daemon<'_> {
    /// Handles one wake: goal, then snapshot, then a missed deadline, then at most one plan.
    fn act(&mut self, wake: Wake) {
        if wake.goal && self.take_goal() {
            self.goal_pending = true;
        }
        let snapshot = wake.obstacles && self.take_snapshot();
        if wake.missed && !wake.obstacles {
            self.deadline_missed();
        }
        // A new goal alone, with the next snapshot due within the budget, is planned on it
        // (or at the first wake after it was due, should it not come or be rejected).
        let budget = self.replanner.budget().time().unwrap_or(Duration::ZERO);
        let deferred =
            self.goal_pending && !snapshot && self.cadence.defer_goal(Instant::now(), budget);
        if deferred {
            debug!("new goal: planned on the next snapshot, due within the budget");
        } else if snapshot || self.goal_pending {
            self.goal_pending = false;
            self.replan();
        }
        if wake.summary {
            self.summary();
        }
        // While idle or during an outage nothing is sent: hand the last path (history) to
        // subscribers that joined since (a restarted simulator) on every wake anyway.
        if let Err(e) = self.paths.refresh() {
            debug!("cannot refresh the path topic: {e:#}");
        }
    }

    fn take_goal(&mut self) -> bool {
        let Some(goal) = self.goals.drain_latest() else {
            return false;
        };
        trace!(seq = goal.header.seq, "goal received");
        match self.replanner.accept_goal(&goal, now_ns()) {
            Ok(true) => {
                info!(seq = goal.header.seq, x = goal.x, y = goal.y, "new goal");
                true
            }
            Ok(false) => false,
            Err(rejected) => {
                log_reject(&rejected);
                false
            }
        }
    }

    fn take_snapshot(&mut self) -> bool {
        if self.obstacles.take_publisher_died() {
            info!("the obstacle feed's publisher is gone");
        }
        let Some(snapshot) = self.obstacles.drain_latest() else {
            return false;
        };
        trace!(
            seq = snapshot.header.seq,
            count = snapshot.count,
            "snapshot received"
        );
        match self.replanner.accept_snapshot(&snapshot, now_ns()) {
            Ok(outage_ended) => {
                self.cadence.snapshot(Instant::now());
                if outage_ended {
                    info!(seq = snapshot.header.seq, "obstacle snapshots are back");
                }
                true
            }
            Err(rejected) => {
                log_reject(&rejected);
                false
            }
        }
    }

    fn take_state(&mut self) {
        if let Some(state) = self.states.drain_latest()
            && let Err(rejected) = self.replanner.accept_state(&state, now_ns())
        {
            log_reject(&rejected);
        }
    }

    fn deadline_missed(&mut self) {
        self.node.try_cleanup_dead_nodes();
        let stale_ms = self.stale_after.as_millis() as u64;
        match self.replanner.deadline_missed() {
            Missed::Started => {
                warn!(
                    stale_ms,
                    "no obstacle snapshot in time: the last path is stale, the robot stops"
                );
                if let Some(last) = self.replanner.last_path().copied() {
                    let msg = publish::stale_message(&last, self.paths.next_header());
                    self.send(&msg);
                }
            }
            Missed::Continues if !self.log.waiting_logged && !self.replanner.in_outage() => {
                self.log.waiting_logged = true;
                info!(stale_ms, "waiting for the first obstacle snapshot");
            }
            Missed::Continues => {}
        }
    }

    fn replan(&mut self) {
        self.take_state();
        let trapped = self.replanner.trapped();
        // A snapshot that cuts the current path gets a safe path at once, the full plan after.
        if let Some(early) = self.replanner.plan_early() {
            self.publish(&early);
        }
        match self.replanner.plan() {
            Ok(attempt) => {
                self.log.idle = false;
                self.publish(&attempt);
            }
            Err(Skip::Reached) => {
                if !self.log.idle {
                    self.log.idle = true;
                    info!(
                        goal_seq = self.replanner.goal().seq,
                        "goal reached: watching for threats until a new goal"
                    );
                }
            }
            Err(reason) => debug!(?reason, "not planning"),
        }
        if self.replanner.trapped() > trapped {
            warn!(
                trapped = self.replanner.trapped(),
                "trapped: an obstacle will reach the standing robot and no reachable point is \
                 safer (closed in from every side); it stays where it is"
            );
        }
    }

    fn publish(&mut self, attempt: &Attempt) {
        if let Err(e) = &attempt.result {
            warn!("planning failed: {e:#}");
        }
        let header = self.paths.next_header();
        let cycle = self.replanner.finish(attempt, header);
        let shortfall = attempt.result.as_ref().ok().and_then(|p| p.shortfall);
        if attempt.held() {
            info!(
                obstacles_seq = cycle.msg.obstacles_seq,
                "planning ran out of time before a collision-free path: the current path, \
                 still clear, is published again (reason held)"
            );
        }
        if let Some(why) = attempt.not_held() {
            info!(
                obstacles_seq = cycle.msg.obstacles_seq,
                why = why.describe(),
                "planning ran out of time before a collision-free path, and the current path \
                 was not kept"
            );
        }
        self.log_cycle(&cycle, shortfall);
        self.send(&cycle.msg);
    }

    fn log_cycle(&mut self, cycle: &Cycle, shortfall: Option<planner::plan::Shortfall>) {
        let msg = &cycle.msg;
        let status = status_name(msg.status);
        let planning_ms = msg.planning_ns as f64 / 1e6;
        debug!(
            alg = ipc_types::algorithm_name(msg.algorithm).unwrap_or("?"),
            evals = msg.evals,
            iterations = msg.iterations,
            cost = msg.cost,
            length = msg.length_m,
            planning_ms,
            status,
            phase = if msg.phase == ipc_types::PATH_PHASE_EARLY {
                "early"
            } else {
                "final"
            },
            obstacles_seq = msg.obstacles_seq,
            "planned"
        );
        let reason = ipc_types::path_reason_name(msg.reason).unwrap_or("?");
        if msg.status != self.log.last_status
            && matches!(msg.status, ipc_types::PATH_STANDOFF | ipc_types::PATH_EVADE)
        {
            info!(
                status,
                reason, "the robot is sent to a standoff or evasion point"
            );
        }
        self.log.last_status = msg.status;
        if cycle.bad_streak_started {
            let why = shortfall.map_or("the published path enters an inflated obstacle", |s| {
                s.describe()
            });
            warn!(
                status,
                reason,
                why,
                min_clearance_m = msg.min_clearance_m,
                cost = msg.cost,
                "path is not collision-free (warned once per streak)"
            );
        } else if cycle.recovered {
            info!(
                min_clearance_m = msg.min_clearance_m,
                "collision-free path again"
            );
        }
        if cycle.overrun {
            let budget_ms = msg.budget_ns as f64 / 1e6;
            if self.log.overrun_warned {
                debug!(planning_ms, budget_ms, "planning overran the budget");
            } else {
                self.log.overrun_warned = true;
                warn!(
                    planning_ms,
                    budget_ms,
                    "planning overran the budget by more than 5 ms (warned once per summary period)"
                );
            }
        }
    }

    fn send(&mut self, msg: &PlannedPath) {
        match self.paths.send(msg) {
            Ok(receivers) => trace!(seq = msg.header.seq, receivers, "path published"),
            Err(e) => warn!("cannot publish the path: {e:#}"),
        }
    }

    fn summary(&mut self) {
        self.log.overrun_warned = false;
        release_free_heap();
        if let Some(s) = self.replanner.take_summary() {
            info!(
                replans = s.replans,
                p50_ms = s.p50_ms,
                max_ms = s.max_ms,
                overruns = s.overruns,
                rejects = self.replanner.rejects().total(),
                trapped = self.replanner.trapped(),
                "summary"
            );
        }
    }
}

/// Hands the heap's free pages back to the kernel (glibc `malloc_trim`), every summary
/// period: each plan allocates and frees its seeds, convergence curve and exact-solver
/// graph, and glibc otherwise keeps the fragmented pages, so the resident set creeps up by
/// a few kB per minute although the live heap is constant.
fn release_free_heap() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    #[allow(unsafe_code)]
    // SAFETY: malloc_trim has no preconditions; it is thread-safe and only returns free
    // memory to the kernel.
    unsafe {
        libc::malloc_trim(0);
    }
}

fn log_reject(rejected: &Rejected) {
    let topic = rejected.stream.name();
    let kind = rejected.error.kind().name();
    if rejected.count == 1 {
        warn!(
            topic,
            kind, "rejected a message: {} (further rejects of this kind at DEBUG)", rejected.error
        );
    } else {
        debug!(
            topic,
            kind,
            count = rejected.count,
            "rejected a message: {}",
            rejected.error
        );
    }
}

/// The log name of a `PATH_*` status.
fn status_name(status: u32) -> &'static str {
    ipc_types::path_status_name(status).unwrap_or("?")
}

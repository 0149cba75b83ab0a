#!/usr/bin/env python3
"""A robot controller in Python for the replan system, over the iceoryx2 binding 0.10.

Takes robot-sim's place: follows the planner's newest path with pure pursuit on a simulated
unicycle at 50 Hz and publishes `replan::RobotState.v2` every step. It follows a path whose
status is followable (OK, STANDOFF, EVADE), planned for its goal and fresh; at the end of a
STANDOFF path it waits (ROBOT_WAITING); it stops on UNSAFE, NO_PATH, STALE or an old path.

    python3 controller.py --scenario scenarios/paper-dynamic.toml [--namespace NS]
        [--iox-prefix P] [--until-reached [--timeout-s S]] [--json]

Exit codes (the project's convention): 0 the goal reached (--until-reached) or stopped by
SIGINT/SIGTERM; 1 a failure at run time (iceoryx2, the goal not reached within --timeout-s);
2 bad input (a flag, the scenario file). Errors are one line on stderr.
"""

from __future__ import annotations

import json
import math
import resource
import sys
import time

import checks
import replan_msgs as msg
from follower import GOAL_TOLERANCE, Follower, integrate_arc
from options import BadInput, parse_args

ROBOT_RADIUS = 0.2


class Controller:
    def __init__(self, args, iox2, transport):
        self.args = args
        self.x, self.y, self.th = args.start
        self.goal, self.goal_seq = args.goal, 0
        self.v = self.w = self.distance = 0.0
        self.path, self.points, self.obstacles = None, [], []
        self.follower = Follower()
        self.status, self.seq = -1, 0
        self.trip_start = time.monotonic()
        self.reached_at: float | None = None  # since when at the goal
        self.time_to_goal: float | None = None
        self.collisions, self.in_contact, self.min_clearance = 0, False, math.inf
        self.trackers = {t: checks.SeqTracker() for t in ("path", "obstacles", "goal")}
        self.rejects: dict[str, int] = {}
        self.paths_accepted = 0

        node = transport.open_node("py-controller", transport.iceoryx_config(args.iox_prefix))
        self.node, ns = node, args.namespace
        self.paths = transport.Inbox(node, ns, msg.TOPIC_PATH, msg.PlannedPath)
        self.goals = transport.Inbox(node, ns, msg.TOPIC_GOAL, msg.Goal)
        self.obstacle_inbox = transport.Inbox(node, ns, msg.TOPIC_OBSTACLES, msg.ObstacleSnapshot)
        self.states = transport.Topic(node, ns, msg.TOPIC_ROBOT_STATE, msg.RobotState)
        self.waitset = iox2.WaitSetBuilder.new().create(iox2.ServiceType.Ipc)
        self.tick = self.waitset.attach_interval(iox2.Duration.from_millis(args.dt_ms))
        self.path_wake = self.waitset.attach_notification(self.paths.listener)

    # receiving -----------------------------------------------------------------------------
    def _admit(self, topic: str, m, check) -> bool:
        try:
            check(m, checks.now_ns())
            self.trackers[topic].check(m.header)
            return True
        except checks.Rejected as e:
            key = f"{topic}:{e}"
            self.rejects[key] = self.rejects.get(key, 0) + 1
            if self.rejects[key] == 1:  # once per kind, not per message
                print(f"controller: rejected a {topic} message ({e})", file=sys.stderr)
            return False

    def take_path(self) -> None:
        p = self.paths.drain_latest()
        if p is None or not self._admit("path", p, checks.check_path) or path_goal(p) < self.goal_seq:
            return
        self.path = p
        self.points = [tuple(p.waypoints[i]) for i in range(p.count)]
        self.paths_accepted += 1

    def take_goal(self) -> None:
        g = self.goals.drain_latest()
        if g is None or not self._admit("goal", g, checks.check_goal) or g.header.seq <= self.goal_seq:
            return
        self.goal, self.goal_seq = (g.x, g.y), g.header.seq
        self.distance, self.trip_start, self.time_to_goal = 0.0, time.monotonic(), None
        self.follower = Follower()
        print(f"controller: new goal {self.goal_seq} at ({g.x:.2f}, {g.y:.2f})")

    def take_obstacles(self) -> None:
        o = self.obstacle_inbox.drain_latest()
        if o is not None and self._admit("obstacles", o, checks.check_obstacles):
            self.obstacles = [(d.x, d.y, d.r) for d in o.obstacles[: o.count]]

    # stepping ------------------------------------------------------------------------------
    def stop_bit(self, now_ns: int) -> int:
        """0 when the latest path may be followed now, else the ROBOT_STOPPED_* bit."""
        p = self.path
        if p is None or path_goal(p) != self.goal_seq:
            return msg.ROBOT_STOPPED_NO_PATH
        if now_ns - p.header.stamp_ns > self.args.max_path_age_ns:
            return msg.ROBOT_STOPPED_STALE
        if checks.followable(p.status) and len(self.points) >= 2:
            return 0
        return {msg.PATH_UNSAFE: msg.ROBOT_STOPPED_UNSAFE, msg.PATH_STALE: msg.ROBOT_STOPPED_STALE}.get(
            p.status, msg.ROBOT_STOPPED_NO_PATH
        )

    def step(self, dt: float) -> None:
        status = self.stop_bit(checks.now_ns())
        evading = status == 0 and self.path.status == msg.PATH_EVADE
        at_goal = math.hypot(self.x - self.goal[0], self.y - self.goal[1]) <= GOAL_TOLERANCE
        self.v = self.w = 0.0
        if at_goal and not evading:  # an EVADE path leads away from the goal: follow it
            status = msg.ROBOT_REACHED
        elif status == 0:
            self.v, self.w, at_end = self.follower.command(self.x, self.y, self.th, self.points, dt)
            if at_end and self.path.status == msg.PATH_STANDOFF:
                status = msg.ROBOT_WAITING  # the goal is covered: wait for the rest
            if evading:
                status |= msg.ROBOT_EVADING
        self.x, self.y, self.th = integrate_arc(self.x, self.y, self.th, self.v, self.w, dt)
        self.distance += abs(self.v) * dt
        self.judge_collisions()
        if self.in_contact:
            status |= msg.ROBOT_COLLIDING
        if status & msg.ROBOT_REACHED:
            self.reached_at = self.reached_at or time.monotonic()
            if self.time_to_goal is None:
                self.time_to_goal = time.monotonic() - self.trip_start
                print(f"controller: goal reached in {self.time_to_goal:.2f} s, {self.distance:.3f} m")
        else:
            self.reached_at = None
        if status & msg.ROBOT_STOPPED_STALE and not self.status & msg.ROBOT_STOPPED_STALE:
            self.node.try_cleanup_dead_nodes()  # the planner may have died: free its ports
        if status != self.status and self.args.verbose:
            print(f"controller: status {status:#x}")
        self.status = status
        self.publish()

    def judge_collisions(self) -> None:
        clearance = min(
            (math.hypot(self.x - ox, self.y - oy) - r - ROBOT_RADIUS for ox, oy, r in self.obstacles),
            default=math.inf,
        )
        self.min_clearance = min(self.min_clearance, clearance)
        if clearance < 0 and not self.in_contact:
            self.collisions += 1
        self.in_contact = clearance < 0

    def publish(self) -> None:
        s = msg.RobotState()
        s.odom = s.truth = msg.PoseWire(self.x, self.y, self.th)  # no encoders simulated
        s.v_mps, s.omega_radps, s.distance_m = self.v, self.w, self.distance
        s.goal_x, s.goal_y, s.goal_seq = self.goal[0], self.goal[1], self.goal_seq
        s.path_seq = self.path.header.seq if self.path is not None else msg.NO_SEQ
        s.status, s.collisions, s.min_clearance_m = self.status, self.collisions, self.min_clearance
        s.header.seq, s.header.stamp_ns = self.seq, checks.now_ns()  # stamped last
        self.states.send(s)
        self.seq += 1

    # the loop ------------------------------------------------------------------------------
    def run(self, iox2) -> str:
        """Steps until a signal, or with --until-reached the goal (or the time-out)."""
        a = self.args
        deadline = time.monotonic() + a.timeout_s if a.until_reached else math.inf
        last = time.monotonic()
        while True:
            now = time.monotonic()
            if a.until_reached and self.reached_at is not None and now - self.reached_at >= a.linger_s:
                return "reached"  # REACHED published for linger_s: the planner saw it
            if now >= deadline:
                return "timeout"
            timeout = iox2.Duration.from_secs_f64(min(deadline - now, 0.5))
            ids, result = self.waitset.wait_and_process_with_timeout(timeout)
            if result in (iox2.WaitSetRunResult.TerminationRequest, iox2.WaitSetRunResult.Interrupt):
                return "signal"  # reported once: stop now
            if any(i.has_event_from(self.path_wake) for i in ids):
                self.take_path()
            if any(i.has_event_from(self.tick) for i in ids):
                now = time.monotonic()
                dt, last = min(now - last, 5 * a.dt_ms / 1e3), now
                self.take_goal()
                self.take_obstacles()
                self.take_path()
                self.step(dt)

    def summary(self, result: str) -> dict:
        ru = resource.getrusage(resource.RUSAGE_SELF)
        return {
            "result": result,
            "reached": self.reached_at is not None,
            "time_to_goal_s": None if self.time_to_goal is None else round(self.time_to_goal, 3),
            "distance_m": round(self.distance, 3),
            "pose": [round(self.x, 3), round(self.y, 3), round(self.th, 3)],
            "paths_accepted": self.paths_accepted,
            "states_published": self.seq,
            "rejects": self.rejects,
            "collisions": self.collisions,
            "min_clearance_m": round(self.min_clearance, 3) if math.isfinite(self.min_clearance) else None,
            "cpu_s": round(ru.ru_utime + ru.ru_stime, 3),
            "max_rss_mb": round(ru.ru_maxrss / 1024, 1),
        }


def path_goal(p) -> int:
    """The goal a path was planned for; NO_SEQ counts as the scenario's goal 0."""
    return 0 if p.goal_seq == msg.NO_SEQ else p.goal_seq


def main(argv=None) -> int:
    try:
        args = parse_args(argv)
    except BadInput as e:
        print(f"controller: error: {e}", file=sys.stderr)
        return 2
    try:
        import iceoryx2 as iox2

        import replan_iox

        iox2.set_log_level_from_env_or(iox2.LogLevel.Warn)
        controller = Controller(args, iox2, replan_iox)
        result = controller.run(iox2)
    except ImportError as e:
        print(f"controller: error: {e} (pip install iceoryx2==0.10.0)", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # SIGINT before the signal handlers were installed
        return 0
    except Exception as e:  # the binding's errors (IncompatibleTypes, ...), one line
        if type(e).__name__ == "NodeWaitFailure":  # a signal during start-up
            return 0
        print(f"controller: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    s = controller.summary(result)
    print(json.dumps(s) if args.json else "\n".join(f"  {k:18} {v}" for k, v in s.items()))
    return 1 if result == "timeout" else 0


if __name__ == "__main__":
    sys.exit(main())

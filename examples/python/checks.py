"""What a receiver rejects: ports of the Rust `validate()` of each message (ipc-types/src)
and of `SeqTracker`. `check(...)` raises `Rejected(kind)`, kind as in MessageErrorKind."""

from __future__ import annotations

import math
import time

import replan_msgs as msg


def now_ns() -> int:
    """CLOCK_MONOTONIC in ns: the one clock every replan message is stamped with (a
    `time.time_ns()` stamp lies decades in the future of every receiver)."""
    return time.clock_gettime_ns(time.CLOCK_MONOTONIC)


class Rejected(Exception):
    """A message a receiver must not use; the argument is the kind (`non_finite`, ...)."""


def _stamp(stamp_ns: int, now: int) -> None:
    if stamp_ns > now + msg.FUTURE_TOLERANCE_NS:
        raise Rejected("future_stamp")


def _finite(*values: float) -> None:
    if not all(math.isfinite(v) for v in values):
        raise Rejected("non_finite")


def _non_negative(*values: float) -> None:
    if any(math.isnan(v) for v in values):
        raise Rejected("non_finite")
    if any(v < 0 for v in values):
        raise Rejected("negative")


def check_path(p: msg.PlannedPath, now: int) -> None:
    for stamp in (p.header.stamp_ns, p.obstacles_stamp_ns, p.state_stamp_ns):
        _stamp(stamp, now)
    if p.count > msg.MAX_WAYPOINTS:
        raise Rejected("count_above_capacity")
    if (
        p.status > msg.PATH_EVADE
        or p.phase > msg.PATH_PHASE_EARLY
        or p.reason > msg.PATH_REASON_HELD
        or p.algorithm > msg.ALGORITHM_EXACT
    ):
        raise Rejected("unknown_code")
    _non_negative(p.cost, p.length_m, p.duration_s)
    if math.isnan(p.min_clearance_m):
        raise Rejected("non_finite")
    for i in range(p.count):
        _finite(*p.waypoints[i])
    if followable(p.status) and p.count < 2:
        raise Rejected("too_few_waypoints")


def check_obstacles(o: msg.ObstacleSnapshot, now: int) -> None:
    _stamp(o.header.stamp_ns, now)
    if o.count > msg.MAX_OBSTACLES:
        raise Rejected("count_above_capacity")
    if o.flags & ~msg.OBSTACLES_KNOWN_FLAGS:
        raise Rejected("unknown_code")
    _finite(o.period_s, o.speed_bound_mps)
    _non_negative(o.period_s)
    if not 0 <= o.speed_bound_mps <= msg.MAX_SPEED_BOUND_MPS:
        raise Rejected("out_of_range")
    for d in o.obstacles[: o.count]:
        _finite(d.x, d.y, d.r, d.vx, d.vy)
        if d.r <= 0:
            raise Rejected("non_positive_radius")
        if math.hypot(d.vx, d.vy) > o.speed_bound_mps + 1e-9:
            raise Rejected("out_of_range")


def check_goal(g: msg.Goal, now: int) -> None:
    _stamp(g.header.stamp_ns, now)
    _finite(g.x, g.y)


def followable(status: int) -> bool:
    """ipc_types::path_is_followable: OK, STANDOFF and EVADE."""
    return status in (msg.PATH_OK, msg.PATH_STANDOFF, msg.PATH_EVADE)


class SeqTracker:
    """Accepts a growing seq with a stamp that does not go back, or a restarted publisher
    (seq back, stamp forward); rejects a repeat or anything else, and then forgets nothing."""

    def __init__(self) -> None:
        self.last: tuple[int, int] | None = None

    def check(self, header: msg.Header) -> None:
        seq, stamp = header.seq, header.stamp_ns
        if self.last is not None:
            last_seq, last_stamp = self.last
            if not ((seq > last_seq and stamp >= last_stamp) or stamp > last_stamp):
                raise Rejected("duplicate" if (seq, stamp) == self.last else "seq_regression")
        self.last = (seq, stamp)

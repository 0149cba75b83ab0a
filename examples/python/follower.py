"""Unicycle kinematics and a pure-pursuit path follower: ports of robot-sim's kinematics.rs
and follower.rs with their defaults (|v| <= 0.5 m/s, |w| <= 3 rad/s, lookahead 0.4 m)."""

from __future__ import annotations

import math

V_MAX = 0.5
W_MAX = 3.0
LOOKAHEAD = 0.4
GOAL_TOLERANCE = 0.05
CRUISE = 0.5
HEADING_GAIN = 4.0
SLOW_DOWN_RADIUS = 0.5
TURN_IN_PLACE = math.pi / 3.0
MIN_SPEED_FRACTION = 0.1


def wrap_angle(a: float) -> float:
    """`a` in (-pi, pi]."""
    if -math.pi < a <= math.pi:
        return a
    w = a % (2.0 * math.pi)
    return w - 2.0 * math.pi if w > math.pi else w


def saturate(v: float, w: float) -> tuple[float, float]:
    """Scales (v, w) by one factor so |v| <= V_MAX and |w| <= W_MAX (curvature kept)."""
    s = min(1.0, V_MAX / abs(v) if v else 1.0, W_MAX / abs(w) if w else 1.0)
    return v * s, w * s


def integrate_arc(x: float, y: float, th: float, v: float, w: float, dt: float):
    """The pose after driving (v, w) for dt along the exact arc."""
    ds, phi = v * dt, w * dt
    if abs(phi) < 1e-4:
        along, across = 1.0 - phi * phi / 6.0, phi / 2.0 * (1.0 - phi * phi / 12.0)
    else:
        along, across = math.sin(phi) / phi, 2.0 * math.sin(phi / 2.0) ** 2 / phi
    c, s = math.cos(th), math.sin(th)
    ax, ay = ds * along, ds * across
    return x + c * ax - s * ay, y + s * ax + c * ay, wrap_angle(th + phi)


class Follower:
    """Pure pursuit on a polyline; progress (the segment the robot projects onto) only moves
    forward on the same path and restarts at the nearest segment on a new one."""

    def __init__(self) -> None:
        self.path: list[tuple[float, float]] = []
        self.cum: list[float] = []
        self.progress = 0

    def _load(self, path) -> None:
        self.path = path
        self.cum = [0.0]
        for (ax, ay), (bx, by) in zip(path, path[1:]):
            self.cum.append(self.cum[-1] + math.hypot(bx - ax, by - ay))

    def _project(self, i: int, px: float, py: float) -> tuple[float, float]:
        """(t, distance) of the point's projection onto segment i."""
        (ax, ay), (bx, by) = self.path[i], self.path[i + 1]
        dx, dy = bx - ax, by - ay
        len2 = dx * dx + dy * dy
        t = min(max(((px - ax) * dx + (py - ay) * dy) / len2, 0.0), 1.0) if len2 > 0 else 0.0
        return t, math.hypot(px - (ax + t * dx), py - (ay + t * dy))

    def _point_at(self, s: float) -> tuple[float, float]:
        if s >= self.cum[-1]:
            return self.path[-1]
        i = self.progress
        while i + 2 < len(self.path) and self.cum[i + 1] < s:
            i += 1
        seg = self.cum[i + 1] - self.cum[i]
        t = min(max((s - self.cum[i]) / seg, 0.0), 1.0) if seg > 0 else 0.0
        (ax, ay), (bx, by) = self.path[i], self.path[i + 1]
        return ax + t * (bx - ax), ay + t * (by - ay)

    def command(self, x: float, y: float, th: float, path, dt: float):
        """(v, w, at_end): the command for the next dt; at_end once the end is reached."""
        if len(path) < 2:
            return 0.0, 0.0, False
        segments = len(path) - 1
        if path != self.path:
            self._load(path)
            self.progress = min(range(segments), key=lambda i: self._project(i, x, y)[1])
        else:
            while (
                self.progress + 1 < segments
                and self._project(self.progress + 1, x, y)[1] <= self._project(self.progress, x, y)[1]
            ):
                self.progress += 1
        gx, gy = path[-1]
        d_end = math.hypot(gx - x, gy - y)
        t, _ = self._project(self.progress, x, y)
        i = self.progress
        s_proj = self.cum[i] + t * (self.cum[i + 1] - self.cum[i])
        remaining = self.cum[-1] - s_proj
        if d_end <= GOAL_TOLERANCE and remaining <= LOOKAHEAD + GOAL_TOLERANCE:
            return 0.0, 0.0, True
        tx, ty = self._point_at(s_proj + LOOKAHEAD)
        l_d = math.hypot(tx - x, ty - y)
        alpha = wrap_angle(math.atan2(ty - y, tx - x) - th) if l_d > 1e-9 else 0.0
        if abs(alpha) > TURN_IN_PLACE:
            w = min(HEADING_GAIN * abs(alpha), W_MAX, abs(alpha) / dt)
            return 0.0, math.copysign(w, alpha), False
        v = CRUISE * math.cos(alpha)
        to_go = max(d_end, remaining)
        if to_go < SLOW_DOWN_RADIUS:
            v *= max(to_go / SLOW_DOWN_RADIUS, MIN_SPEED_FRACTION)
        v = min(v, d_end / dt)
        w = v * 2.0 * math.sin(alpha) / l_d if l_d > 1e-9 else 0.0
        v, w = saturate(max(v, 0.0), w)
        return max(v, 0.0), w, False

"""The controller's command line: flags and the scenario file (start, goal, period, name).
Anything wrong raises BadInput (the caller prints one line and exits 2)."""

from __future__ import annotations

import argparse
import math
import re

STATIC_PERIOD_S = 0.2  # ipc_types::STATIC_PERIOD_S: the feed's heartbeat of a static world


class BadInput(Exception):
    """Bad input: exit 2."""


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        raise BadInput(message)


def parse_args(argv):
    ap = Parser(prog="controller", description="A robot controller in Python for the replan system.")
    ap.add_argument("--scenario", default="scenarios/paper-dynamic.toml")
    ap.add_argument("--namespace", help="service namespace (default: the scenario's name)")
    ap.add_argument("--iox-prefix", help="iceoryx2 domain (default: $REPLAN_IOX2_PREFIX)")
    ap.add_argument("--dt-ms", type=int, default=20, help="control period, 1..1000 ms")
    ap.add_argument("--stale-periods", type=float, default=3.0, help="path age limit, periods")
    ap.add_argument("--until-reached", action="store_true", help="exit 0 once at the goal")
    ap.add_argument("--timeout-s", type=float, default=120.0, help="with --until-reached: exit 1 after")
    ap.add_argument("--linger-s", type=float, default=0.3, help="publish REACHED this long first")
    ap.add_argument("--verbose", action="store_true", help="print every status change")
    ap.add_argument("--json", action="store_true", help="the summary as one JSON line")
    a = ap.parse_args(argv)
    for flag, ok in [("--dt-ms", 1 <= a.dt_ms <= 1000), ("--stale-periods", 0 < a.stale_periods < 1e6),
                     ("--timeout-s", 0 < a.timeout_s < 1e9), ("--linger-s", 0 <= a.linger_s < 60)]:
        if not ok:
            raise BadInput(f"{flag}: {getattr(a, flag[2:].replace('-', '_'))} is out of range")
    try:
        import tomllib  # Python 3.11+

        with open(a.scenario, "rb") as f:
            sc = tomllib.load(f)
        a.start = (*map(float, sc["start"]), float(sc.get("start_heading", 0.0)))
        a.goal = tuple(map(float, sc["goal"]))
        period = float(sc.get("dynamics", {}).get("period_s", STATIC_PERIOD_S))
        a.namespace = a.namespace or sc["name"]
    except Exception as e:  # unreadable, not TOML, a key missing or of the wrong type
        raise BadInput(f"{a.scenario}: {type(e).__name__}: {e}") from None
    if len(a.start) != 3 or len(a.goal) != 2 or not all(map(math.isfinite, a.start + a.goal + (period,))):
        raise BadInput(f"{a.scenario}: start and goal must be two finite numbers")
    if not re.fullmatch(r"[A-Za-z0-9_-]{1,64}", a.namespace):
        raise BadInput(f"--namespace: `{a.namespace}` is not 1 to 64 of A-Z a-z 0-9 _ -")
    a.max_path_age_ns = int(a.stale_periods * period * 1e9)
    return a

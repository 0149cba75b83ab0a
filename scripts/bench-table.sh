#!/usr/bin/env bash
# Issue 12's evaluation-speed figures as a markdown table: the criterion medians of the
# planner's `cost` bench (one evaluation) and of the optimizers bench's `loop_path` (a whole
# minimize, per evaluation) against `replay_path` (the same points evaluated bare).
#
#   scripts/bench-table.sh --run > docs/bench/eval.md   # runs both benches, then prints
#   scripts/bench-table.sh > docs/bench/eval.md         # prints the last run's medians
#
# Run from the repository root. The figures depend on the machine and its load; the table
# records the load average before and after the run.
set -euo pipefail
crit=target/criterion
cost_cmd="cargo bench -p planner --bench cost -- --warm-up-time 1 --measurement-time 3"
loop_cmd="cargo bench -p planner --bench optimizers -- --warm-up-time 1 --measurement-time 3 'loop_path|replay_path'"
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
if [[ ${1:-} == --run ]]; then
  eval "$cost_cmd" >&2
  eval "$loop_cmd" >&2
  load_after=$(cut -d' ' -f1-3 /proc/loadavg)
else
  load_before="not recorded (printed from earlier runs)"
  load_after="-"
fi
python3 - "$crit" "$cost_cmd" "$loop_cmd" "$load_before" "$load_after" <<'EOF'
import json, os, sys
crit, cost_cmd, loop_cmd, before, after = sys.argv[1:]

def median_ns(d):
    with open(os.path.join(crit, d, "new", "estimates.json")) as f:
        return json.load(f)["median"]["point_estimate"]

def elements(d):
    with open(os.path.join(crit, d, "new", "benchmark.json")) as f:
        return json.load(f)["throughput"]["Elements"]

def fmt(ns):
    return f"{ns / 1000:.2f} µs" if ns >= 1000 else f"{ns:.0f} ns"

cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
print("# Evaluation speed (issue 12)\n")
print(f"Machine: {cpu}, {os.cpu_count()} cores; load average before the run: {before}, after: {after}.")
print("On a loaded machine the figures are upper bounds of a quiet machine's, and the loop and")
print("replay of one algorithm are measured one after the other, so a change of load between")
print("them moves their ratio.\n")
print(f"One evaluation, criterion medians (`{cost_cmd}`):\n")
print("| case | median |\n|---|---|")
rows = [
    ("paper-static, straight line (n = 3, 4 discs)", "cost/straight_line"),
    ("paper-static, near-optimal vector", "cost/near_optimal"),
    ("random vectors, 4 discs", "samples100/obstacles4"),
    ("random vectors, 64 discs", "samples100/obstacles64"),
    ("random world, 4 discs, exact route's fit", "world/discs4_route_fit"),
    ("random world, 4 discs, straight line", "world/discs4_straight_line"),
    ("random world, 64 discs, exact route's fit", "world/discs64_route_fit"),
    ("random world, 64 discs, straight line", "world/discs64_straight_line"),
    ("full `evaluate` (clearance, duration), near-optimal", "evaluate_near_optimal"),
]
for name, d in rows:
    if os.path.exists(os.path.join(crit, d, "new")):
        print(f"| {name} | {fmt(median_ns(d))} |")
print(f"\nThe optimizer loop per evaluation (`{loop_cmd}`): paper-static, N = 100, 3000")
print("evaluations, seed 1; `replay` evaluates the points that run evaluated, in order, bare.\n")
print("| algorithm | evaluations | loop / evaluation | replay / evaluation | loop / replay |")
print("|---|---|---|---|---|")
for alg in ["hybrid", "hho", "avoa", "woa", "gwo", "sca"]:
    lp, rp = f"loop_path/{alg}", f"replay_path/{alg}"
    if not (os.path.exists(os.path.join(crit, lp, "new")) and os.path.exists(os.path.join(crit, rp, "new"))):
        continue
    n = elements(lp)
    l, r = median_ns(lp) / n, median_ns(rp) / n
    print(f"| {alg} | {n} | {fmt(l)} | {fmt(r)} | {l / r:.2f} |")
EOF

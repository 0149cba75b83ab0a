#!/usr/bin/env bash
# Regenerates docs/quality-results (issue 12): the random-world benchmark on the HOLDOUT seeds
# (the tune seeds 0..N were the only ones looked at while tuning) and paper-static at 20 ms.
# Time budgets: the figures depend on the machine and its load.
#
# Usage: scripts/quality-results.sh [OUT_DIR] (default docs/quality-results). Run from the
# repository root after `cargo build --release -p study -p planner-daemon`.
set -euo pipefail
out=${1:-docs/quality-results}
mkdir -p "$out"
worlds=target/release/worlds
plan=target/release/plan
"$worlds" --set holdout --worlds 100 --discs 8-20 \
  --variants paper,refined,refined-h3,refined-h5 --budgets-ms 5,20,50 --out "$out"
"$worlds" --set holdout --worlds 100 --discs 32-32 --variants refined,refined-h3 \
  --budgets-ms 20 --out "$out"
"$worlds" --set holdout --worlds 100 --discs 64-64 --variants refined,refined-h3 \
  --budgets-ms 50 --out "$out"
# paper-static, nominal start and goal, 20 ms, seeds 0..19: auto handles vs three.
{
  echo "seed,handles_flag,handles,length,exact_length,gap,collision_free"
  for handles in auto 3; do
    for seed in $(seq 0 19); do
      "$plan" --scenario scenarios/paper-static.toml --budget-ms 20 --seed "$seed" \
        --handles "$handles" --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
print(",".join(str(v) for v in [sys.argv[1], sys.argv[2], len(d["handling_points"]), d["length"],
      d["exact_length"], d["gap"], str(d["collision_free"]).lower()]))' "$seed" "$handles"
    done
  done
} > "$out/paper-static-20ms.csv"
python3 - "$out/paper-static-20ms.csv" > "$out/paper-static-20ms.md" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("paper-static, nominal start/goal, refined hybrid, 20 ms, seeds 0..19\n")
print("| --handles | median n | median gap | worst gap | collision-free |")
print("|---|---|---|---|---|")
for flag in ["auto", "3"]:
    r = [x for x in rows if x["handles_flag"] == flag]
    gaps = sorted(float(x["gap"]) for x in r)
    n = statistics.median(int(x["handles"]) for x in r)
    free = sum(x["collision_free"] == "true" for x in r)
    print(f"| {flag} | {n:g} | {100*statistics.median(gaps):.2f} % | {100*gaps[-1]:.2f} % | {free}/{len(r)} |")
PY
cat "$out"/*.md

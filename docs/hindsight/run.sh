#!/bin/bash
# The shortest contact-free trip with full foresight (study/src/hindsight.rs) for the
# reported dynamic trials, against what the study's robots drove (docs/results/trials.csv).
#
#   docs/hindsight/run.sh [SCENARIO [FIRST [N [RESULTS]]]]
#
# Writes docs/hindsight/NAME-c0.3.csv and NAME-c0.2.csv (the study's clearance, and contact
# only: the robot's radius) and NAME-summary.txt (summary.py). Deterministic but for the `ms`
# column. The own scenarios against their committed study:
#
#   for s in dyn-goal-among dyn-fast dyn-corridor dyn-crowded dyn-obst24; do
#     docs/hindsight/run.sh scenarios/$s.toml 0 50 docs/dynamic-results/$s/trials.csv; done
set -euo pipefail
cd "$(dirname "$0")/../.."
scenario=${1:-scenarios/paper-dynamic.toml}
first=${2:-0}
n=${3:-50}
results=${4:-docs/results/trials.csv}
name=$(basename "$scenario" .toml)
out=docs/hindsight
cargo build --release -p study --example hindsight
for c in 0.3 0.2; do
  ./target/release/examples/hindsight "$scenario" --first-trial "$first" --trials "$n" \
    --clearance "$c" > "$out/$name-c$c.csv"
done
docs/hindsight/summary.py "$out/$name" "$results" "$first" "$n" | tee "$out/$name-summary.txt"

#!/bin/bash
# Regenerates docs/lean-results/: the refined planner's dynamic closed loop with the lean
# profile (`montecarlo --lean`: the safety layer keeps out of a moving obstacle's region now
# only, the time-aware cost weighs 0.3, motion margins leave half of a gap open) on the
# reported paper-dynamic trials 0-49 and on the project's own dynamic scenarios, 50 trials
# each, 10 000 evaluations per replan. The default profile's figures are docs/results and
# docs/dynamic-results; docs/dynamic-tuning/README.md compares the two. `./run.sh NAME` runs one.
set -u
cd "$(dirname "$0")/../.."
cargo build --release --bin montecarlo || exit 1
for s in ${1:-paper-dynamic dyn-crowded dyn-fast dyn-goal-among dyn-corridor dyn-obst24}; do
  echo "=== $s ($(date +%H:%M:%S), load $(cut -d' ' -f1 /proc/loadavg))"
  ./target/release/montecarlo --scenario "scenarios/$s.toml" --algorithms refined --lean \
    --out "docs/lean-results/$s" 2>&1 | tail -3
done

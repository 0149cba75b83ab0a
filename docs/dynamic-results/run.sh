#!/bin/bash
# Regenerates docs/dynamic-results/: the refined planner's dynamic closed loop (the daemons'
# own replanning logic on a simulated clock, 50 trials, 10 000 evaluations per replan) on the
# project's own dynamic scenarios. dyn-crowded was used while tuning the safety logic (issue
# 11); dyn-fast, dyn-goal-among, dyn-corridor and dyn-obst24 (the soak's 24-obstacle field) were
# not, and are the held-out check. `./run.sh NAME` runs one. docs/lean-results/run.sh runs the
# same with --lean into its own directory (OUT=DIR and FLAGS="..." here).
set -u
cd "$(dirname "$0")/../.."
out=${OUT:-docs/dynamic-results}
cargo build --release --bin montecarlo || exit 1
for s in ${1:-dyn-crowded dyn-fast dyn-goal-among dyn-corridor dyn-obst24}; do
  echo "=== $s ($(date +%H:%M:%S), load $(cut -d' ' -f1 /proc/loadavg))"
  # shellcheck disable=SC2086 # FLAGS is a list of montecarlo flags
  ./target/release/montecarlo --scenario "scenarios/$s.toml" --algorithms refined ${FLAGS:-} \
    --out "$out/$s" 2>&1 | tail -3
done

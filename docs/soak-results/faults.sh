#!/bin/bash
# Regenerates docs/soak-results/faults/: the figures the fault tests measure (robot stopped
# after a kill -9 or a paused feed, restarted daemon ready, robot following again, the
# kill/restart cycles' iceoryx2 entries), one JSON file per test, from the README's fault
# tests themselves (`tests/e2e/faults.rs`, `REPLAN_FIGURES_DIR`). About 3 minutes; run on a
# quiet machine (the figures are wall-clock times).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --bins
out=docs/soak-results/faults
rm -rf "$out"
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"
REPLAN_FIGURES_DIR="$PWD/$out" cargo test --release -p integration-tests --test e2e faults:: \
  -- --test-threads=1 --nocapture 2>&1 | grep -E '^(FIGURE|test result)'
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"
ls "$out"

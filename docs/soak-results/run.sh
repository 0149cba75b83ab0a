#!/bin/bash
# Regenerates docs/soak-results/ (about 18 minutes): the 10-minute soak, the pinned run, and
# the 64-obstacle and 50 ms-period runs. Run on a quiet machine; each run writes
# <name>/soak.json, <name>/latency.svg and <name>/output.txt (the printed table).
set -u
cd "$(dirname "$0")/../.."
cargo build --release --bins || exit 1
S=scenarios/paper-dynamic.toml
OUT=docs/soak-results
run() {
  name=$1; shift
  mkdir -p "$OUT/$name"
  echo "=== $name: soak --scenario $S $* ($(date +%H:%M:%S), load $(cut -d' ' -f1 /proc/loadavg))"
  ./target/release/soak --scenario $S "$@" --out "$OUT/$name" > "$OUT/$name/output.txt" 2>&1
  echo "exit $?"
  tail -18 "$OUT/$name/output.txt"
}
run ten --duration-s 600
run pinned --duration-s 120 --pin-planner 1 --pin-others 0
run obst64-b50 --duration-s 60 --obstacles 64
run obst64-b20 --duration-s 60 --obstacles 64 --budget-ms 20
run p50-b50 --duration-s 60 --period-ms 50
run p50-b30 --duration-s 60 --period-ms 50 --budget-ms 30
run p50-b20 --duration-s 60 --period-ms 50 --budget-ms 20

#!/bin/bash
# Regenerates docs/soak-results/ (about 49 minutes): the 10-minute soaks on paper-dynamic
# with its 4 obstacles and with 24, the pinned run, the 64-obstacle and 50 ms-period runs, and
# the two 10-minute soaks of the lean profile with the closing horizon (not the default:
# docs/dynamic-tuning/README.md). `run.sh NAME` runs one of them.
# The 10-minute runs check issue 11's limits (0 contacts, <= 2 % of final paths not OK, early
# path p99 <= 10 ms, final path p99 <= budget + 2 ms): their exit status says whether they held. Run on a quiet machine; each run writes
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
SAFE="--max-contacts 0 --max-early-p99-ms 10 --max-p99-ms 52"
only=${1:-}
want() { [ -z "$only" ] || [ "$only" = "$1" ]; }
want ten && run ten --duration-s 600 $SAFE --max-not-ok-pct 2
want obst24 && run obst24 --duration-s 600 --obstacles 24 $SAFE
want obst64-b50 && run obst64-b50 --duration-s 120 --obstacles 64
want pinned && run pinned --duration-s 120 --pin-planner 1 --pin-others 0
want obst64-b20 && run obst64-b20 --duration-s 60 --obstacles 64 --budget-ms 20
want p50-b50 && run p50-b50 --duration-s 60 --period-ms 50
want p50-b30 && run p50-b30 --duration-s 60 --period-ms 50 --budget-ms 30
want p50-b20 && run p50-b20 --duration-s 60 --period-ms 50 --budget-ms 20
want lean-closing-ten && run lean-closing-ten --duration-s 600 --lean --closing-s 0.3 $SAFE --max-not-ok-pct 2
want lean-closing-obst24 && run lean-closing-obst24 --duration-s 600 --obstacles 24 --lean --closing-s 0.3 $SAFE

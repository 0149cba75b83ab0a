#!/bin/bash
# Regenerates docs/soak-results/hop/: one IPC hop measured alone (`hop`, nothing else of the
# system running), for the three message types, with the receiver asleep (waitset, the
# daemons' case) and busy-polling (spin), as JSON (`--json`). About 3 minutes; run on a quiet machine.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --bin hop
out=docs/soak-results/hop
mkdir -p "$out"
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"
for m in state obstacles path; do
  ./target/release/hop --message "$m" --wait both --count 3000 --rate-hz 100 --json \
    | python3 -m json.tool > "$out/$m.json"
done
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"

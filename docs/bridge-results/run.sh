#!/bin/bash
# Regenerates docs/bridge-results/ (about 6 minutes): a split launch, a 180 s soak across the
# bridge, and the bridged hop for the smallest and the largest message. Run on a quiet machine.
set -u
cd "$(dirname "$0")/../.."
cargo build --release --bins || exit 1
OUT=docs/bridge-results
port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"
./target/release/launch --split --port "$(port)" --json > "$OUT/launch-split.json"
mkdir -p "$OUT/soak-split"
./target/release/soak --split --duration-s 180 --live-s 30 --out "$OUT/soak-split" > "$OUT/soak-split/soak.txt" 2>&1
./target/release/hop --message state --wait waitset --bridge --count 3000 --rate-hz 100 > "$OUT/hop-state.txt" 2>&1
./target/release/hop --message path --wait waitset --bridge --count 2000 --rate-hz 100 > "$OUT/hop-path.txt" 2>&1
# No absolute paths in the committed files.
sed -i "s|$PWD/||g" "$OUT"/soak-split/* "$OUT"/*.txt "$OUT"/*.json
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"

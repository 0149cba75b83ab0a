#!/bin/bash
# Regenerates docs/bridge-results/ (about 13 minutes): a split launch, a 10-minute soak across the
# bridge, and the bridged hop for the smallest and the largest message. Run on a quiet machine.
# With --zenoh-build: only the build cost of zenoh alone (a scratch crate depending on zenoh with
# the bridge's features, a fresh target dir under /tmp), into zenoh-build.txt.
set -u
cd "$(dirname "$0")/../.."
if [ "${1:-}" = --zenoh-build ]; then
  dir=$(mktemp -d)
  mkdir -p "$dir/src"
  printf '[package]\nname = "zbuild"\nversion = "0.1.0"\nedition = "2021"\n\n[dependencies]\nzenoh = { version = "1.10", default-features = false, features = ["transport_tcp"] }\n\n[profile.release]\ndebug = "line-tables-only"\n' > "$dir/Cargo.toml"
  echo 'fn main() { let _ = zenoh::Config::default(); }' > "$dir/src/main.rs"
  cp Cargo.lock "$dir/"
  { uptime; ( cd "$dir" && time cargo build --release 2>&1 | grep -c Compiling ); uptime; } > docs/bridge-results/zenoh-build.txt 2>&1
  rm -rf "$dir"
  exit 0
fi
cargo build --release --bins || exit 1
OUT=docs/bridge-results
port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"
./target/release/launch --split --port "$(port)" --json > "$OUT/launch-split.json"
mkdir -p "$OUT/soak-split"
./target/release/soak --split --duration-s 600 --live-s 60 --out "$OUT/soak-split" > "$OUT/soak-split/soak.txt" 2>&1
./target/release/hop --message state --wait waitset --bridge --count 3000 --rate-hz 100 > "$OUT/hop-state.txt" 2>&1
./target/release/hop --message path --wait waitset --bridge --count 2000 --rate-hz 100 > "$OUT/hop-path.txt" 2>&1
# No absolute paths in the committed files.
sed -i "s|$PWD/||g" "$OUT"/soak-split/* "$OUT"/*.txt "$OUT"/*.json
echo "load $(cut -d' ' -f1-3 /proc/loadavg)"

#!/bin/bash
# The soak with and without `--record` (issue 13), in alternating pairs so that a change of
# the machine's load hits both alike: plain-1, record-1, plain-2, record-2, ... Each run writes
# <name>/soak.json, <name>/latency.svg and <name>/output.txt (the printed table, with the
# load average at its start); the recordings go to $REC_DIR (default: a temp dir, removed;
# their sizes are in the "recorded" line of output.txt). Then prints one summary row per run.
#   DUR=60 PAIRS=2 docs/record-results/run.sh        # about 5 minutes
set -u
cd "$(dirname "$0")/../.."
cargo build --release --bins || exit 1
S=scenarios/paper-dynamic.toml
OUT=docs/record-results
DUR=${DUR:-60}
PAIRS=${PAIRS:-2}
REC_DIR=${REC_DIR:-$(mktemp -d)}
run() {
  name=$1; shift
  mkdir -p "$OUT/$name"
  {
    echo "=== $name: soak --scenario $S --duration-s $DUR $* ($(date -u +%FT%TZ), load $(cat /proc/loadavg))"
    ./target/release/soak --scenario $S --duration-s "$DUR" --live-s 0 "$@" --out "$OUT/$name" 2>&1
    echo "exit $?"
  } > "$OUT/$name/output.txt"
  tail -5 "$OUT/$name/output.txt"
}
for i in $(seq 1 "$PAIRS"); do
  run "plain-$i"
  run "record-$i" --record "$REC_DIR/record-$i.mcap"
done
[ -z "${KEEP:-}" ] && rm -rf "$REC_DIR"
# No machine paths in the committed files.
sed -i -e "s|$PWD/||g" -e "s|$REC_DIR/|REC_DIR/|g" "$OUT"/*-*/*.txt "$OUT"/*-*/*.json "$OUT"/*-*/*.log
python3 - "$OUT" <<'PY'
import json, pathlib, sys
print("| run | load at start | latency p50 / p99 / max (ms) | overruns | hop p99 obstacles / path / state (us) | planner CPU % | monitor CPU % | monitor RSS kB | recorded (missed) |")
print("|---|---|---|---|---|---|---|---|---|")
for d in sorted(pathlib.Path(sys.argv[1]).glob("*-*/soak.json")):
    r = json.loads(d.read_text())
    l, h = r["latency_ms"], r["hop_us"]
    planner = r["daemons"][1]["usage"] or {}
    mon = r["observer"] or {}
    rec = r.get("recording")
    recorded = "-" if rec is None else (f"{sum(t['received'] for t in rec['topics'])} "
        f"({sum(t['missed'] for t in rec['topics'])}), {rec['bytes'] / 1e6:.1f} MB")
    print(f"| {d.parent.name} | {r['run']['loadavg_1m'][0]:.2f} | {l['p50']:.1f} / {l['p99']:.1f} / {l['max']:.1f} "
          f"| {r['counts']['overruns']} | {h['obstacles']['p99']:.0f} / {h['path']['p99']:.0f} / {h['robot_state']['p99']:.0f} "
          f"| {planner.get('cpu_pct', float('nan')):.1f} | {mon.get('cpu_pct', float('nan')):.2f} | {mon.get('rss_end_kb', 0)} | {recorded} |")
PY

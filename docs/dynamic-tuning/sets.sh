#!/bin/bash
# Runs named sets of trials of the refined planner's dynamic closed loop (10 000 evaluations per
# replan, so the figures do not depend on the machine) and keeps each set's trials.csv and
# report.md under OUT/SCENARIO-FIRST/, with OUT/summary.txt. run.sh covers the paper-dynamic
# tuning seeds; this covers the rest of the record in README.md here:
#
#   docs/dynamic-tuning/sets.sh OUT "dyn-fast:100 dyn-obst24:100" [montecarlo flags]
#
# SCENARIO:FIRST is scenarios/SCENARIO.toml, trials FIRST..FIRST+49. MONTECARLO=BINARY runs
# another build (a baseline) instead of this one's.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=$1
sets=$2
shift 2
bin=${MONTECARLO:-}
if [ -z "$bin" ]; then
  cargo build --release --bin montecarlo
  bin=./target/release/montecarlo
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for set in $sets; do
  scenario=${set%:*}
  first=${set#*:}
  "$bin" --scenario "scenarios/$scenario.toml" --algorithms refined \
    --first-trial "$first" --trials 50 --out "$tmp/$set" "$@" >/dev/null
  mkdir -p "$out/$scenario-$first"
  cp "$tmp/$set/trials.csv" "$tmp/$set/report.md" "$out/$scenario-$first/"
done
python3 - "$out" $sets <<'PY' | tee "$out/summary.txt"
import csv, sys
out, sets = sys.argv[1], sys.argv[2:]
print("set                   contact-free  reached  mean driven (m)  evading (m)")
contacts = []
for s in sets:
    scenario, first = s.split(":")
    rs = list(csv.DictReader(open(f"{out}/{scenario}-{first}/trials.csv")))
    mean = lambda k: sum(float(r[k]) for r in rs) / len(rs)
    print(f"{scenario + '-' + first:<20}  {sum(int(r['collisions']) == 0 for r in rs):>5}/{len(rs)}"
          f"  {sum(r['reached'] == 'true' for r in rs):>5}/{len(rs)}"
          f"  {mean('length'):>14.3f}  {mean('driven_evade'):>11.3f}")
    contacts += [(s, r) for r in rs if int(r["collisions"]) > 0]
for s, r in contacts:
    print(f"contact, {s} trial {r['trial']}: {r['contacts']}")
PY

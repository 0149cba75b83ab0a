#!/bin/bash
# The tuning record of the dynamic safety logic (issue 11): the refined planner's closed loop on
# paper-dynamic over the four sets of seeds it was tuned on (trials 100-149, 200-249, 300-349,
# 400-449; the reported study uses 0-49), 10 000 evaluations per replan, so the figures do not
# depend on the machine. Keeps each set's trials.csv and report.md under OUT/seeds-N/ and
# writes OUT/summary.txt.
#
#   docs/dynamic-tuning/run.sh                          # this build -> docs/dynamic-tuning/now
#   docs/dynamic-tuning/run.sh - docs/dynamic-tuning/lean --lean   # with montecarlo flags
#   docs/dynamic-tuning/run.sh BINARY OUT               # another montecarlo build (a baseline)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:--}
out=${2:-docs/dynamic-tuning/now}
shift $(($# < 2 ? $# : 2))
if [ "$bin" = - ]; then bin=; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
MONTECARLO=$bin docs/dynamic-tuning/sets.sh "$tmp" \
  "paper-dynamic:100 paper-dynamic:200 paper-dynamic:300 paper-dynamic:400" "$@" >/dev/null
for first in 100 200 300 400; do
  mkdir -p "$out/seeds-$first"
  cp "$tmp/paper-dynamic-$first/trials.csv" "$tmp/paper-dynamic-$first/report.md" "$out/seeds-$first/"
done
python3 - "$out" <<'PY' | tee "$out/summary.txt"
import csv, sys
out = sys.argv[1]
rows = []
print("set      contact-free  reached  mean driven (m)  exact (m)")
for first in (100, 200, 300, 400):
    rs = list(csv.DictReader(open(f"{out}/seeds-{first}/trials.csv")))
    rows += rs
    mean = lambda k: sum(float(r[k]) for r in rs) / len(rs)
    print(f"{first}-{first + 49}  {sum(int(r['collisions']) == 0 for r in rs):>5}/{len(rs)}"
          f"  {sum(r['reached'] == 'true' for r in rs):>5}/{len(rs)}"
          f"  {mean('length'):>14.3f}  {mean('exact_length'):>9.3f}")
n = len(rows)
mean = lambda k: sum(float(r[k]) for r in rows) / n
L, X = mean("length"), mean("exact_length")
print(f"all      {sum(int(r['collisions']) == 0 for r in rows):>5}/{n}"
      f"  {sum(r['reached'] == 'true' for r in rows):>5}/{n}  {L:>14.3f}  {X:>9.3f}")
print(f"driven {L:.3f} m = {100 * (L / X - 1):+.1f} % on the exact path of the first snapshot;"
      f" along OK paths {mean('driven_ok'):.3f}, evading {mean('driven_evade'):.3f},"
      f" to standoffs {mean('driven_standoff'):.3f}")
for r in rows:
    if int(r["collisions"]) > 0:
        print(f"contact, trial {r['trial']}: {r['contacts']}")
PY

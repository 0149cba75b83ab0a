#!/bin/bash
# The shortest contact-free trip with full foresight (study/src/hindsight.rs) for the
# reported dynamic trials, against what the study's robots drove (docs/results/trials.csv).
#
#   docs/hindsight/run.sh [SCENARIO [FIRST [N [RESULTS]]]]
#
# Writes docs/hindsight/NAME-c0.3.csv and NAME-c0.2.csv (the study's clearance, and contact
# only: the robot's radius) and NAME-summary.txt. Deterministic but for the `ms` column.
set -euo pipefail
cd "$(dirname "$0")/../.."
scenario=${1:-scenarios/paper-dynamic.toml}
first=${2:-0}
n=${3:-50}
results=${4:-docs/results/trials.csv}
name=$(basename "$scenario" .toml)
out=docs/hindsight
cargo build --release -p study --example hindsight
for c in 0.3 0.2; do
  ./target/release/examples/hindsight "$scenario" --first-trial "$first" --trials "$n" \
    --clearance "$c" > "$out/$name-c$c.csv"
done
python3 - "$out/$name" "$results" "$first" "$n" <<'PY' | tee "$out/$name-summary.txt"
import csv, statistics as st, sys
stem, results, first, n = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
ks = range(first, first + n)
fore = {c: {int(r["trial"]): r for r in csv.DictReader(open(f"{stem}-c{c}.csv"))} for c in ("0.3", "0.2")}
study = {}
for r in csv.DictReader(open(results)):
    if r["mode"] == "dynamic" and int(r["trial"]) in ks:
        study.setdefault(r["algorithm"], {})[int(r["trial"])] = r
def mean(xs):
    return f"{st.mean(xs):.3f}" if xs else "-"
print(f"{stem.split('/')[-1]}, trials {first}-{first + n - 1}; foresight on a 5 cm lattice, moves of up to 3 periods")
for c in ("0.3", "0.2"):
    found = [k for k in ks if fore[c][k]["length_m"]]
    print(f"clearance {c} m: a trip exists in {len(found)} / {n}; mean length {mean([float(fore[c][k]['length_m']) for k in found])} m"
          f"; none: {[k for k in ks if k not in found]}")
ref = study.get("refined", {})
both = [k for k in ks if k in ref and fore["0.3"][k]["length_m"]]
if ref:
    ex = [float(ref[k]["exact_length"]) for k in both]
    fs = [float(fore["0.3"][k]["length_m"]) for k in both]
    print(f"over the {len(both)} trials with a trip at 0.3 m: exact path of the first snapshot {mean(ex)} m, foresight {mean(fs)} m")
    print("algorithm  driven (all)  driven (those)  vs foresight  reached")
    for a in sorted(study):
        rs = study[a]
        dv = [float(rs[k]["length"]) for k in both if k in rs]
        print(f"{a:9}  {mean([float(r['length']) for r in rs.values()]):>12}  {mean(dv):>14}  "
              f"{100 * (st.mean(dv) / st.mean(fs) - 1):+11.1f} %  {sum(r['reached'] == 'true' for r in rs.values())} / {len(rs)}")
    worst = sorted(both, key=lambda k: float(fore["0.3"][k]["length_m"]) - float(ref[k]["length"]))[:5]
    print("refined, the five largest excesses over foresight (trial: driven / foresight m, reached):")
    for k in worst:
        print(f"  {k}: {float(ref[k]['length']):.2f} / {float(fore['0.3'][k]['length_m']):.2f}, {ref[k]['reached']}")
PY

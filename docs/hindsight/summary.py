#!/usr/bin/env python3
"""Compare the foresight trips of one scenario (STEM-c0.3.csv, STEM-c0.2.csv, written by
docs/hindsight/run.sh) with what the study's robots drove (a study's trials.csv), over trials
FIRST..FIRST+N-1; prints the summary that run.sh stores as STEM-summary.txt.

    docs/hindsight/summary.py STEM RESULTS FIRST N
"""
import csv
import statistics as st
import sys

stem, results, first, n = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
ks = range(first, first + n)
fore = {
    c: {int(r["trial"]): r for r in csv.DictReader(open(f"{stem}-c{c}.csv"))}
    for c in ("0.3", "0.2")
}
study = {}
for r in csv.DictReader(open(results)):
    if r["mode"] == "dynamic" and int(r["trial"]) in ks:
        study.setdefault(r["algorithm"], {})[int(r["trial"])] = r


def mean(xs):
    return f"{st.mean(xs):.3f}" if xs else "-"


def length(c, k):
    return float(fore[c][k]["length_m"])


print(f"{stem.split('/')[-1]}, trials {first}-{first + n - 1}; foresight on a 5 cm lattice, moves of up to 3 periods")
for c in ("0.3", "0.2"):
    found = [k for k in ks if fore[c][k]["length_m"]]
    print(
        f"clearance {c} m: a trip exists in {len(found)} / {n}; mean length "
        f"{mean([length(c, k) for k in found])} m; none: {[k for k in ks if k not in found]}"
    )
ref = study.get("refined", {})
both = [k for k in ks if k in ref and fore["0.3"][k]["length_m"]]
if ref:
    ex = [float(ref[k]["exact_length"]) for k in both]
    fs = [length("0.3", k) for k in both]
    print(
        f"over the {len(both)} trials with a trip at 0.3 m: exact path of the first snapshot "
        f"{mean(ex)} m, foresight {mean(fs)} m"
    )
    print("algorithm  driven (all)  driven (those)  vs foresight  reached")
    for a in sorted(study):
        rs = study[a]
        dv = [float(rs[k]["length"]) for k in both if k in rs]
        print(
            f"{a:9}  {mean([float(r['length']) for r in rs.values()]):>12}  {mean(dv):>14}  "
            f"{100 * (st.mean(dv) / st.mean(fs) - 1):+11.1f} %  "
            f"{sum(r['reached'] == 'true' for r in rs.values())} / {len(rs)}"
        )
    missed = [k for k in both if ref[k]["reached"] != "true"]
    print(
        f"refined, not reached although a trip exists at 0.3 m: {len(missed)} "
        f"(trial: goal covered s of 60): "
        + ", ".join(f"{k}: {float(ref[k]['goal_covered_s']):.1f}" for k in missed)
    )
    reached = [k for k in both if ref[k]["reached"] == "true"]
    if reached:
        least = min(reached, key=lambda k: float(ref[k]["length"]) / length("0.3", k))
        print(
            f"refined, the least excess over foresight of a reached trial: "
            f"{100 * (float(ref[least]['length']) / length('0.3', least) - 1):+.2f} % (trial {least}; "
            "below 0: the lattice's cost)"
        )
    worst = sorted(both, key=lambda k: length("0.3", k) - float(ref[k]["length"]))[:5]
    print("refined, the five largest excesses over foresight (trial: driven / foresight m, reached):")
    for k in worst:
        print(f"  {k}: {float(ref[k]['length']):.2f} / {length('0.3', k):.2f}, {ref[k]['reached']}")

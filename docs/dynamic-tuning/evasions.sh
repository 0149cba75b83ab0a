#!/bin/bash
# Where the default profile's evasions begin, and how often its goal path jumps to a much
# longer route: the trace example (study/examples/trace.rs --csv, one row per planning cycle) over
# the paper-dynamic tuning trials FIRST..FIRST+49 (default 100), summarised into
# docs/dynamic-tuning/evasions.txt (or OUT).
#
#   docs/dynamic-tuning/evasions.sh [FIRST [OUT]]
set -euo pipefail
cd "$(dirname "$0")/../.."
first=${1:-100}
out=${2:-docs/dynamic-tuning/evasions.txt}
cargo build --release -p study --example trace
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
seq "$first" $((first + 49)) | xargs -P "$(nproc)" -I{} sh -c \
  './target/release/examples/trace scenarios/paper-dynamic.toml --trial {} --csv > '"$tmp"'/{}.csv 2>/dev/null'
python3 - "$tmp" "$first" <<'PY' | tee "$out"
import csv, sys
tmp, first = sys.argv[1], int(sys.argv[2])
SAFETY_STOP, EVADING = 1 << 7, 1 << 8
starts = {"safety stop": 0, "evading already": 0, "standing": 0, "moving": 0}
episodes = flips = 0
chatter = 0.0
for k in range(first, first + 50):
    prev_status, prev_len, cluster = None, None, None
    for r in csv.DictReader(open(f"{tmp}/{k}.csv")):
        t, driven, length = float(r["t_s"]), float(r["driven_m"]), float(r["length_m"])
        status, v_before, bits_before = r["status"], float(r["v_before_mps"]), int(r["bits_before"])
        if status == "EVADE" and prev_status != "EVADE":
            episodes += 1
            if bits_before & SAFETY_STOP:
                starts["safety stop"] += 1
            elif bits_before & EVADING:
                starts["evading already"] += 1
            elif abs(v_before) < 0.02:
                starts["standing"] += 1
            else:
                starts["moving"] += 1
            # Evasions less than 3 s apart form one back-and-forth cluster.
            if cluster and t - cluster[1] < 3.0:
                cluster[1] = t
            else:
                if cluster:
                    chatter += cluster[3] - cluster[2]
                cluster = [t, t, driven, driven]
        if status == "EVADE" and cluster:
            cluster[1], cluster[3] = t, driven
        if status == "OK":
            if prev_status == "OK" and length > prev_len + 1.0:
                flips += 1
            prev_len = length
        prev_status = status
    if cluster:
        chatter += cluster[3] - cluster[2]
print(f"paper-dynamic trials {first}-{first + 49}, default profile, refined planner")
print(f"evasion episodes: {episodes} ({episodes / 50:.2f} a trial)")
print("the cycle before an episode began, the robot reported: "
      + ", ".join(f"{k} {n}" for k, n in starts.items()))
print(f"distance driven from the start to the end of evasion clusters (evasions < 3 s apart): "
      f"{chatter / 50:.2f} m a trial")
print(f"goal paths 1 m or more longer than the goal path of the cycle before: {flips} "
      f"({flips / 50:.2f} a trial)")
PY

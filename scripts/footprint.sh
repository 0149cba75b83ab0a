#!/usr/bin/env bash
# Footprint of the three daemons, the figures of the README's "Running on a robot": binary
# size (as built and stripped), then the peak resident set (VmHWM) and the CPU time
# (utime + stime from /proc/<pid>/stat) of each daemon over DURATION_S seconds (default 20,
# about one trip of the default scenario), in a domain and namespace of their own.
#
#   cargo build --release --bin obstacle-feed --bin planner-daemon --bin robot-sim
#   scripts/footprint.sh [BINARY_DIR]        # default target/release; run from the repo root
set -euo pipefail
bin=${1:-target/release}
duration=${DURATION_S:-20}
daemons=(obstacle-feed planner-daemon robot-sim)
tmp=$(mktemp -d)
prefix="fp$$_"
namespace="fp$$"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -f /dev/shm/"$prefix"* # the domain's global_mgmt segment iceoryx2 0.10 leaves
  rm -rf "$tmp"
}
trap cleanup EXIT

echo "binary            built     stripped"
for d in "${daemons[@]}"; do
  cp "$bin/$d" "$tmp/$d"
  strip "$tmp/$d"
  awk -v d="$d" -v a="$(stat -c %s "$bin/$d")" -v b="$(stat -c %s "$tmp/$d")" \
    'BEGIN { printf "%-16s %5.1f MB  %5.1f MB\n", d, a / 1048576, b / 1048576 }'
done

for d in "${daemons[@]}"; do
  "$bin/$d" --namespace "$namespace" --iox-prefix "$prefix" >"$tmp/$d.log" 2>&1 &
  pids+=($!)
done
sleep "$duration"
ticks=$(getconf CLK_TCK)
echo "daemon           peak RSS   CPU over ${duration} s"
for i in "${!daemons[@]}"; do
  pid=${pids[$i]}
  hwm_kb=$(awk '/^VmHWM/ {print $2}' "/proc/$pid/status")
  cpu_ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat")
  awk -v d="${daemons[$i]}" -v kb="$hwm_kb" -v t="$cpu_ticks" -v hz="$ticks" -v s="$duration" \
    'BEGIN { printf "%-16s %5.1f MB   %5.2f s (%4.1f %% of one core)\n", d, kb / 1024, t / hz, 100 * t / hz / s }'
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"

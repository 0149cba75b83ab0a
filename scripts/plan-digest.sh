#!/usr/bin/env bash
# Prints one line per planning case: the case, then a digest of everything `plan --json`
# reports except the wall-clock times (elapsed_ms and the convergence curve's time column).
# Evaluation budgets make every case reproducible bit for bit, so two builds that plan the
# same way print the same lines:
#
#   scripts/plan-digest.sh target/release/plan > now.txt && diff docs/bench/plan-digest.txt now.txt
#
# Usage: scripts/plan-digest.sh [PLAN_BINARY] (default target/release/plan). Run from the
# repository root.
set -euo pipefail
plan=${1:-target/release/plan}
for scenario in scenarios/paper-static.toml scenarios/paper-dynamic.toml; do
  for variant in paper refined; do
    for algorithm in hybrid hho avoa woa gwo sca; do
      for seed in 0 1 2; do
        out=$("$plan" --scenario "$scenario" --variant "$variant" --algorithm "$algorithm" \
          --seed "$seed" --max-evals 3000 --json)
        digest=$(printf '%s' "$out" | python3 -c '
import json, sys, hashlib
d = json.load(sys.stdin)
d.pop("elapsed_ms", None)
d["convergence"] = [row[1:] for row in d.get("convergence", [])]
print(hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16])')
        echo "$(basename "$scenario" .toml) $variant $algorithm seed=$seed $digest"
      done
    done
  done
done

#!/bin/bash
# A large sample of the dynamic study on seeds that no tuning used: trials 1000 to 1000+N-1
# of scenarios/SCENARIO.toml, the refined planner, 10 000 evaluations per replan (so the
# figures do not depend on the machine), for each setting named: cautious (the default
# profile), lean (--profile lean), lean-closing (--profile lean --closing-s 0.3,
# docs/dynamic-tuning/). Keeps each
# run's trials.csv and run.json under docs/large-sample/SCENARIO/NAME/, writes
# docs/large-sample/SCENARIO/NAME/summary.txt (summary.py) and, when the directory holds two
# settings or more, docs/large-sample/SCENARIO/comparison.txt (compare.py, against cautious
# when it is there). About 1 s of 2 cores a paper-dynamic trial.
#
#   docs/large-sample/run.sh SCENARIO N [NAME ...]      (default: the first three)
#   docs/large-sample/run.sh paper-dynamic 1000
#   docs/large-sample/run.sh dyn-fast 500 cautious lean-closing
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 2 ]; then
  echo "usage: docs/large-sample/run.sh SCENARIO N [cautious|lean|lean-closing ...]" >&2
  exit 2
fi
scenario=$1
n=$2
shift 2
names=("$@")
[ ${#names[@]} -gt 0 ] || names=(cautious lean lean-closing)
out=docs/large-sample/$scenario
cargo build --release --bin montecarlo
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for p in "${names[@]}"; do
  case $p in
    cautious) flags=(--profile cautious) ;;
    lean) flags=(--profile lean) ;;
    lean-closing) flags=(--profile lean --closing-s 0.3) ;;
    *) echo "run.sh: unknown setting '$p' (cautious, lean or lean-closing)" >&2
      exit 2 ;;
  esac
  ./target/release/montecarlo --scenario "scenarios/$scenario.toml" --algorithms refined \
    --first-trial 1000 --trials "$n" "${flags[@]}" --out "$tmp/$p" >/dev/null
  mkdir -p "$out/$p"
  cp "$tmp/$p/trials.csv" "$tmp/$p/run.json" "$out/$p/"
  python3 docs/large-sample/summary.py "$out/$p/trials.csv" refined | tee "$out/$p/summary.txt"
done
present=()
for p in cautious lean lean-closing; do
  [ -f "$out/$p/trials.csv" ] && present+=("$p")
done
if [ ${#present[@]} -gt 1 ]; then
  python3 docs/large-sample/compare.py "$out" "${present[@]}" | tee "$out/comparison.txt"
fi

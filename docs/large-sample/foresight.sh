#!/bin/bash
# The foresight yardstick (study/src/hindsight.rs, docs/hindsight/) for the trials of a large
# run that did not reach the goal or had a contact: was a contact-free trip (0.3 m clearance)
# possible at all? Writes docs/large-sample/SCENARIO/NAME/foresight.csv, one row per such
# trial (an empty length_m: no trip within twice the straight distance). About a minute a
# trial (two at once), up to two for a trial with no trip.
#
#   docs/large-sample/foresight.sh SCENARIO [NAME]      (default NAME: cautious)
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ $# -lt 1 ]; then
  echo "usage: docs/large-sample/foresight.sh SCENARIO [NAME]" >&2
  exit 2
fi
scenario=$1
dir=docs/large-sample/$scenario/${2:-cautious}
cargo build --release -p study --example hindsight
trials=$(python3 - "$dir/trials.csv" <<'PY'
import csv, sys
rows = csv.DictReader(open(sys.argv[1]))
print(" ".join(r["trial"] for r in rows
               if r["mode"] == "dynamic" and (r["reached"] != "true" or int(r["collisions"]) > 0)))
PY
)
if [ -z "$trials" ]; then
  echo "$dir: every trial reached its goal without contact"
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck disable=SC2086
printf '%s\n' $trials | xargs -P 2 -I{} sh -c \
  './target/release/examples/hindsight scenarios/'"$scenario"'.toml --first-trial {} --trials 1 --jobs 1 > '"$tmp"'/{}.csv'
{
  for k in $trials; do head -1 "$tmp/$k.csv"; break; done
  for k in $trials; do tail -n +2 "$tmp/$k.csv"; done
} > "$dir/foresight.csv"
python3 - "$dir/foresight.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
trip = [r for r in rows if r["length_m"]]
print(f"{len(rows)} trials looked at; a contact-free trip (0.3 m) exists in {len(trip)}; "
      "none within twice the straight distance in: "
      + (" ".join(r["trial"] for r in rows if not r["length_m"]) or "-"))
PY

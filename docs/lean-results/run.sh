#!/bin/bash
# Regenerates docs/lean-results/: the refined planner's dynamic closed loop with the lean
# profile (`montecarlo --profile lean`: the safety layer keeps out of a moving obstacle's
# region now only, the time-aware cost weighs 0.3, motion margins leave half of a gap open,
# the detour check) on the reported paper-dynamic trials 0-49 and on the project's own dynamic
# scenarios, 50 trials each, 10 000 evaluations per replan. The default profile's figures are
# docs/results and docs/dynamic-results; docs/dynamic-tuning/README.md compares the two.
# `./run.sh NAME` runs one.
cd "$(dirname "$0")/../.."
OUT=docs/lean-results FLAGS="--profile lean" exec docs/dynamic-results/run.sh \
  "${1:-paper-dynamic dyn-crowded dyn-fast dyn-goal-among dyn-corridor dyn-obst24}"

#!/usr/bin/env bash
# The experiments of Section V, as reported in docs/results.md. Long: about an hour on two cores.
# Not part of the test suite. Usage: scripts/bench.sh [build folder] [output folder]
# SEEDS, TIME_LIMIT (anytime, per run), NAIVE_SEEDS, NAIVE_TIME_LIMIT, GRID_SEEDS and
# GRID_TIME_LIMIT override the Table I settings.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-bench-results}
tenon="$build/tenon"
seeds=${SEEDS:-3}
time_limit=${TIME_LIMIT:-90}
naive_seeds=${NAIVE_SEEDS:-1}
naive_time_limit=${NAIVE_TIME_LIMIT:-60}

# Fig. 5 and the chair statistics: 20 anytime runs, then the naive baseline.
"$tenon" bench examples/chair.yaml --planners anytime --seeds 20 --time-limit 20 --out "$out/chair"
"$tenon" bench examples/chair.yaml --planners naive --seeds 1 --time-limit 300 --out "$out/chair-naive" \
  --no-regrasp-plots

# Table I: the generated instances (examples/ holds them; `tenon generate` rewrites them).
"$tenon" bench examples/stairs-4.yaml examples/stairs-9.yaml examples/stairs-16.yaml \
  examples/stairs-25.yaml examples/grid-2x2.yaml examples/grid-3x3.yaml \
  --planners anytime naive --seeds "$seeds" --naive-seeds "$naive_seeds" --time-limit "$time_limit" \
  --naive-time-limit "$naive_time_limit" --out "$out/table1"

# The grids again with a longer limit: five robots per operation make their all-regrasps plans
# slow (tens of seconds per cell operation), so 90 s is not enough for Grid-3x3.
"$tenon" bench examples/grid-2x2.yaml examples/grid-3x3.yaml --planners anytime \
  --seeds "${GRID_SEEDS:-2}" --time-limit "${GRID_TIME_LIMIT:-300}" --out "$out/grid-long"

# How tight each instance is (share of colliding robot pairs within operations).
for instance in stairs-4 stairs-9 stairs-16 stairs-25; do
  "$tenon" generate stairs "${instance#stairs-}" --report --out "$out/$instance.yaml"
done
for n in 2 3; do
  "$tenon" generate grid "$n" --report --out "$out/grid-${n}x${n}.yaml"
done

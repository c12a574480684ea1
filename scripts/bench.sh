#!/usr/bin/env bash
# The experiments of Section V, as reported in docs/results.md. Long: about 40 minutes on two
# cores. Not part of the test suite. Usage: scripts/bench.sh [build folder] [output folder]
# SEEDS, TIME_LIMIT (anytime, per run), NAIVE_SEEDS and NAIVE_TIME_LIMIT override the Table I
# settings. Table I runs as two processes at once, one per core (each planner run is
# single-threaded): the staircases and Grid-2x2, and beside them Grid-3x3 and then the chair. Set
# JOBS=1 to run them one after the other.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-bench-results}
tenon="$build/tenon"
seeds=${SEEDS:-10}
time_limit=${TIME_LIMIT:-120}
naive_seeds=${NAIVE_SEEDS:-1}
naive_time_limit=${NAIVE_TIME_LIMIT:-60}
jobs=${JOBS:-2}
mkdir -p "$out"

table_one() {  # output folder, then problem files
  local folder=$1
  shift
  "$tenon" bench "$@" --planners anytime naive --seeds "$seeds" --naive-seeds "$naive_seeds" \
    --time-limit "$time_limit" --naive-time-limit "$naive_time_limit" --out "$out/$folder"
}

chair() {
  # Fig. 5 and the chair statistics: 20 anytime runs, then the naive baseline.
  "$tenon" bench examples/chair.yaml --planners anytime --seeds 20 --time-limit 20 --out "$out/chair"
  "$tenon" bench examples/chair.yaml --planners naive --seeds 1 --time-limit 120 \
    --out "$out/chair-naive" --no-regrasp-plots
}

# Table I: the generated instances (examples/ holds them; `tenon generate` rewrites them).
first_half() {
  table_one table1-a examples/stairs-4.yaml examples/stairs-9.yaml examples/stairs-16.yaml \
    examples/stairs-25.yaml examples/grid-2x2.yaml
}
second_half() {
  table_one table1-b examples/grid-3x3.yaml
  chair
}

if [ "$jobs" -ge 2 ]; then
  first_half > "$out/first-half.log" 2>&1 &
  first_pid=$!
  second_half > "$out/second-half.log" 2>&1 &
  second_pid=$!
  status=0
  wait "$first_pid" || status=$?
  wait "$second_pid" || status=$?
  cat "$out/first-half.log" "$out/second-half.log"
  [ "$status" -eq 0 ] || exit "$status"
else
  first_half
  second_half
fi

# How tight each instance is (share of colliding robot pairs within operations).
for instance in stairs-4 stairs-9 stairs-16 stairs-25; do
  "$tenon" generate stairs "${instance#stairs-}" --report --out "$out/$instance.yaml"
done
for n in 2 3; do
  "$tenon" generate grid "$n" --report --out "$out/grid-${n}x${n}.yaml"
done

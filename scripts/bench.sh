#!/usr/bin/env bash
# The experiments of Section V, as reported in docs/results.md. Long: about 30 minutes on two
# cores. Not part of the test suite. Usage: scripts/bench.sh [build folder] [output folder]
# SEEDS, TIME_LIMIT (anytime, per run), GRID2_TIME_LIMIT (anytime on Grid-2x2), NAIVE_SEEDS and
# NAIVE_TIME_LIMIT override the Table I settings. Table I runs as two processes at once, one per
# core (each planner run is single-threaded): the staircases, and beside them Grid-3x3 and then the
# chair; then Grid-2x2, seeds split over the two. Set JOBS=1 to run them one after the other.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-bench-results}
tenon="$build/tenon"
seeds=${SEEDS:-10}
time_limit=${TIME_LIMIT:-120}
# Grid-2x2's last transfer can take over 200 s, so its runs get longer.
grid2_time_limit=${GRID2_TIME_LIMIT:-300}
naive_seeds=${NAIVE_SEEDS:-1}
naive_time_limit=${NAIVE_TIME_LIMIT:-60}
jobs=${JOBS:-2}
mkdir -p "$out"

table_one() {  # output folder, anytime time limit, then problem files
  local folder=$1 limit=$2
  shift 2
  "$tenon" bench "$@" --planners anytime naive --seeds "$seeds" --naive-seeds "$naive_seeds" \
    --time-limit "$limit" --naive-time-limit "$naive_time_limit" --out "$out/$folder"
}

chair() {
  # Fig. 5 and the chair statistics: 20 anytime runs, then the naive baseline.
  "$tenon" bench examples/chair.yaml --planners anytime --seeds 20 --time-limit 20 --out "$out/chair"
  "$tenon" bench examples/chair.yaml --planners naive --seeds 1 --time-limit 120 \
    --out "$out/chair-naive" --no-regrasp-plots
}

# Table I: the generated instances (examples/ holds them; `tenon generate` rewrites them).
first_half() {
  table_one table1-a "$time_limit" examples/stairs-4.yaml examples/stairs-9.yaml \
    examples/stairs-16.yaml examples/stairs-25.yaml
}
# Grid-2x2 afterwards, its anytime seeds split over the two cores; every run is independent (the
# domains are deterministic, and each run has a fresh CSP), so the split changes only wall time.
grid2() {  # output folder, first seed, seeds, naive seeds
  "$tenon" bench examples/grid-2x2.yaml --planners anytime naive --first-seed "$2" --seeds "$3" \
    --naive-seeds "$4" --time-limit "$grid2_time_limit" --naive-time-limit "$naive_time_limit" \
    --out "$out/$1"
}
first_grid2() { grid2 table1-grid-2x2-a 1 $(( (seeds + 1) / 2 )) "$naive_seeds"; }
second_grid2() { grid2 table1-grid-2x2-b $(( (seeds + 1) / 2 + 1 )) $(( seeds / 2 )) 0; }
second_half() {
  table_one table1-b "$time_limit" examples/grid-3x3.yaml
  chair
}

in_parallel() {  # two functions, one per core
  if [ "$jobs" -lt 2 ]; then
    "$1"
    "$2"
    return
  fi
  "$1" > "$out/$1.log" 2>&1 &
  local first_pid=$!
  "$2" > "$out/$2.log" 2>&1 &
  local second_pid=$!
  local status=0
  wait "$first_pid" || status=$?
  wait "$second_pid" || status=$?
  cat "$out/$1.log" "$out/$2.log"
  return "$status"
}
in_parallel first_half second_half
in_parallel first_grid2 second_grid2

# How tight each instance is (share of colliding robot pairs within operations).
for instance in stairs-4 stairs-9 stairs-16 stairs-25; do
  "$tenon" generate stairs "${instance#stairs-}" --report --out "$out/$instance.yaml"
done
for n in 2 3; do
  "$tenon" generate grid "$n" --report --out "$out/grid-${n}x${n}.yaml"
done

#!/usr/bin/env bash
# Runs the exact planner on problem files, each in its own process, and prints one line per
# instance: the regrasps of the best plan, whether it is proven optimal, the proven lower bound,
# the time to the first plan, the planning time, the wall time with the domains, the CPU time
# (user + system, all threads) and the peak resident memory. On a shared machine the CPU time is
# the steadier figure. A long benchmark: not part of the test suite.
# Usage: scripts/bench-exact.sh TENON OUTPUT_FOLDER TIME_LIMIT_S PROBLEM.yaml...
set -euo pipefail
if [ $# -lt 4 ]; then
  echo "usage: scripts/bench-exact.sh TENON OUTPUT_FOLDER TIME_LIMIT_S PROBLEM.yaml..." >&2
  exit 2
fi
tenon=$1 out=$2 limit=$3
shift 3
command -v jq >/dev/null || { echo "bench-exact: needs jq (apt-get install jq)" >&2; exit 1; }
mkdir -p "$out"
printf '%-14s %9s %8s %12s %12s %10s %10s %8s %8s\n' instance regrasps optimal lower_bound \
  first_plan_s planning_s wall_s cpu_s peak_MiB
for problem in "$@"; do
  name=$(basename "$problem" .yaml)
  status=0
  /usr/bin/time -f '%e %M %U %S' -o "$out/$name.time" "$tenon" plan "$problem" --planner exact \
    --time-limit "$limit" --quiet --out "$out/$name.json" 2> "$out/$name.err" || status=$?
  read -r wall peak_kib user_s system_s < <(tail -n 1 "$out/$name.time")
  cpu=$(awk -v u="$user_s" -v s="$system_s" 'BEGIN { printf "%.1f", u + s }')
  if [ "$status" -ne 0 ] || [ ! -f "$out/$name.json" ]; then
    printf '%-14s exit %s (see %s)\n' "$name" "$status" "$out/$name.err"
    continue
  fi
  jq -r --arg name "$name" --arg wall "$wall" --arg cpu "$cpu" --arg peak "$((peak_kib / 1024))" \
    '[$name, .regrasps, .optimal, (.lower_bound // "-"), (.trace[0].t | . * 100 | round / 100),
      (.seconds | . * 100 | round / 100), $wall, $cpu, $peak] | @tsv' "$out/$name.json" |
    awk -F'\t' '{printf "%-14s %9s %8s %12s %12s %10s %10s %8s %8s\n", $1, $2, $3, $4, $5, $6, $7, $8, $9}'
done

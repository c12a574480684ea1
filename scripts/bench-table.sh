#!/usr/bin/env bash
# One table, one run: per instance, the exact, anytime and naive planners and, where toulbar2 can
# take the instance, tenon export plus toulbar2, each in its own process, one after the other, so
# that every peak resident memory is its own and every figure comes from the same build and
# machine. Columns: the best plan's regrasps, whether it is proven optimal, the proven lower
# bound, the time to the first plan and to the best one (planning only), the planning time, the
# wall time with the domains, the collision queries asked against every pair of configurations of
# two robots of one operation, the peak resident memory, and whether `tenon validate` accepts the
# plan. A long benchmark (half an hour with the defaults): not part of the test suite.
# Usage: scripts/bench-table.sh TENON [OUTPUT_FOLDER [EXACT_LIMIT_S [OTHER_LIMIT_S [INSTANCE...]]]]
# The instances are those below, all of them unless some are named.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/toulbar2-verdict.sh
source scripts/toulbar2-verdict.sh
if [ $# -lt 1 ]; then
  echo "usage: scripts/bench-table.sh TENON [OUTPUT_FOLDER [EXACT_LIMIT_S [OTHER_LIMIT_S [INSTANCE...]]]]" >&2
  exit 2
fi
for tool in jq toulbar2 /usr/bin/time; do
  command -v "$tool" > /dev/null || { echo "bench-table: needs $tool (scripts/install-deps.sh installs it)" >&2; exit 1; }
done
tenon=$(realpath "$1")
out=${2:-bench-table}
exact_limit=${3:-600}
other_limit=${4:-60}
shift $(($# < 4 ? $# : 4))
mkdir -p "$out"
[ -f "$out/stairs-50.yaml" ] || "$tenon" generate stairs 50 --out "$out/stairs-50.yaml"
[ -f "$out/grid-4x4.yaml" ] || "$tenon" generate grid 4 --out "$out/grid-4x4.yaml"

coarse="--base-distance-step 0.12 --base-yaw-step-deg 60"
# name, problem, toulbar2 (yes: it can take the instance), resolution flags
instances=(
  "small_pair tests/data/small_pair.yaml yes"
  "small_chain tests/data/small_chain.yaml yes"
  "small_tight tests/data/small_tight.yaml yes"
  "chair-coarse examples/chair.yaml yes $coarse"
  "stairs-4-coarse examples/stairs-4.yaml yes $coarse --grasp-step 0.06"
  "grid-2x2-coarse examples/grid-2x2.yaml yes $coarse --grasp-step 0.06"
  "chair examples/chair.yaml no"
  "stairs-4 examples/stairs-4.yaml no"
  "stairs-9 examples/stairs-9.yaml no"
  "stairs-16 examples/stairs-16.yaml no"
  "stairs-25 examples/stairs-25.yaml no"
  "grid-2x2 examples/grid-2x2.yaml no"
  "grid-3x3 examples/grid-3x3.yaml no"
  "stairs-50 $out/stairs-50.yaml no"
  "grid-4x4 $out/grid-4x4.yaml no"
)

wanted() {  # name: whether the instance was asked for
  [ ${#selected[@]} -eq 0 ] && return 0
  local s
  for s in "${selected[@]}"; do [ "$s" = "$1" ] && return 0; done
  return 1
}
selected=("$@")

echo "| instance | planner | regrasps | proven | lower bound | first plan (s) | best at (s) | planning (s) | wall (s) | collision queries | all pairs | peak (MiB) | valid |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for entry in "${instances[@]}"; do
  read -r -a words <<< "$entry"
  name=${words[0]} problem=${words[1]} toulbar=${words[2]} flags=("${words[@]:3}")
  wanted "$name" || continue
  for planner in exact anytime naive; do
    limit=$other_limit
    [ "$planner" = exact ] && limit=$exact_limit
    run="$out/$name-$planner"
    status=0
    /usr/bin/time -f '%e %M' -o "$run.time" "$tenon" bench "$problem" "${flags[@]}" \
      --planners "$planner" --time-limit "$limit" --no-plots --out "$run" > "$run.log" 2>&1 || status=$?
    read -r wall peak_kib < <(tail -n 1 "$run.time")
    if [ "$status" -ne 0 ] || [ ! -f "$run/runs.json" ]; then
      echo "| $name | $planner | exit $status (see $run.log) |||||||||||"
      continue
    fi
    jq -r --arg name "$name" --arg wall "$wall" --arg peak "$((peak_kib / 1024))" '.[0] |
      def s: if . < 0 then "-" else (. * 100 | round / 100 | tostring) end;
      "| \($name) | \(.planner) | \(if .plan_found then .final_regrasps else "none" end) | " +
      "\(if .optimal then "yes" else "no" end) | \(.lower_bound) | \(.all_regrasps_s | s) | " +
      "\(if (.improvements | length) > 0 then (.improvements[-1].seconds | s) else "-" end) | " +
      "\(.planner_s | s) | \($wall) | \(.collision_queries) | \(.all_pairs) | \($peak) | " +
      "\(if .plan_valid then "yes" else "no" end) |"' "$run/runs.json"
  done
  [ "$toulbar" = yes ] || continue
  network="$out/$name.wcsp"
  rm -f "$out/$name.sol"
  /usr/bin/time -f '%e %M' -o "$out/$name.export.time" "$tenon" export "$problem" "${flags[@]}" \
    --out "$network" > "$out/$name.export.log" 2>&1
  # toulbar2 exits 0 whatever happens, so its verdict is read from what it prints.
  /usr/bin/time -f '%e %M' -o "$out/$name.toulbar2.time" timeout "$exact_limit" toulbar2 \
    "$network" -w="$out/$name.sol" > "$out/$name.toulbar2.log" 2>&1 || true
  read -r export_s export_kib < <(tail -n 1 "$out/$name.export.time")
  read -r solve_s solve_kib < <(tail -n 1 "$out/$name.toulbar2.time")
  toulbar2_verdict "$tenon" "$problem" "$network" "$name" "$out" "${flags[@]}"
  wall=$(awk -v a="$export_s" -v b="$solve_s" 'BEGIN {printf "%.2f", a + b}')
  peak=$(( (export_kib > solve_kib ? export_kib : solve_kib) / 1024 ))
  echo "| $name | export + toulbar2 | ${optimum:-none} | $([ -n "$optimum" ] && echo yes || echo no) | ${optimum:--} | - | - | $solve_s | $wall | - | - | $peak | $valid |"
done

#!/usr/bin/env bash
# Runs a fixed set of plans that stop on a target (not on time, so they are deterministic for a
# seed) with two tenon binaries, and compares them: domain reports, exit codes, and every plan
# field except the timings. Used to show that a refactor keeps behaviour.
# Usage: scripts/compare-plans.sh OLD_TENON NEW_TENON [OUTPUT FOLDER]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 2 ]; then
  echo "usage: scripts/compare-plans.sh OLD_TENON NEW_TENON [OUTPUT FOLDER]" >&2
  exit 2
fi
old=$(realpath "$1")
new=$(realpath "$2")
out=${3:-compare-plans}
command -v jq >/dev/null || { echo "compare-plans: needs jq (apt-get install jq)" >&2; exit 1; }

plans=(
  "chair-s1 examples/chair.yaml --seed 1 --target-regrasps 1"
  "chair-s2 examples/chair.yaml --seed 2 --target-regrasps 1"
  "chair-s3 examples/chair.yaml --seed 3 --target-regrasps 1"
  "chair-decomposed examples/chair.yaml --seed 1 --local-search decomposed --target-regrasps 1"
  "chair-naive-lac examples/chair.yaml --seed 1 --planner naive --label-arc-consistency"
  "stairs-4 examples/stairs-4.yaml --seed 1 --target-regrasps 0"
  "stairs-9 examples/stairs-9.yaml --seed 1 --target-regrasps 0"
  "stairs-16 examples/stairs-16.yaml --seed 2 --target-regrasps 0"
  "grid-2x2-first examples/grid-2x2.yaml --seed 1 --target-regrasps 100"
  "grid-2x2-s5-t1 examples/grid-2x2.yaml --seed 5 --target-regrasps 1"
  "grid-3x3-first examples/grid-3x3.yaml --seed 1 --target-regrasps 100"
)
domain_examples=(chair stairs-4 stairs-9 stairs-16 grid-2x2 grid-3x3)

run_all() {  # binary, folder
  local tenon=$1 folder=$2
  mkdir -p "$folder"
  : > "$folder/exits.txt"
  for example in "${domain_examples[@]}"; do
    "$tenon" domains "examples/$example.yaml" > "$folder/domains-$example.txt" 2>&1 || true
  done
  for entry in "${plans[@]}"; do
    read -r -a words <<< "$entry"
    local name=${words[0]} status=0
    "$tenon" plan "${words[@]:1}" --quiet --time-limit 600 --out "$folder/$name.json" \
      2> "$folder/$name.err" || status=$?
    echo "$name exit $status" >> "$folder/exits.txt"
  done
}

# Timings and the recorded options (which may gain entries) are not behaviour; nor are outcome
# fields a newer format adds (regrasp_cost, lower_bound), which the validator checks.
comparable() {
  jq 'del(.seconds, .planner.options, .regrasp_cost, .lower_bound) | .trace |= map(del(.t))' "$1"
}

run_all "$old" "$out/old"
run_all "$new" "$out/new"
differences=0
cmp -s "$out/old/exits.txt" "$out/new/exits.txt" || { echo "exit codes differ"; differences=1; }
for example in "${domain_examples[@]}"; do
  # The domain report's timing line is not behaviour either.
  if ! diff <(grep -v ' s)' "$out/old/domains-$example.txt") \
            <(grep -v ' s)' "$out/new/domains-$example.txt") > /dev/null; then
    echo "domains of $example differ"; differences=1
  fi
done
for entry in "${plans[@]}"; do
  name=${entry%% *}
  [ -f "$out/old/$name.json" ] || continue
  if ! diff <(comparable "$out/old/$name.json") <(comparable "$out/new/$name.json") > /dev/null; then
    echo "plan $name differs"; differences=1
  else
    echo "plan $name identical"
  fi
done
exit "$differences"

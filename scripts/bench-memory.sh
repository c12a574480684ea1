#!/usr/bin/env bash
# Peak resident memory and time of `tenon plan` per instance, each run in its own process so that
# the peak is its own (GNU time, /usr/bin/time -v). With two binaries the runs alternate, old then
# new, so that both see the same load, and the table gives their ratio; the plans must be the same.
# The runs stop on a target, so they are deterministic for the seed. Takes a few minutes (Stairs-50
# builds 3.5 million configurations). Not part of the test suite.
# Usage: scripts/bench-memory.sh TENON [OTHER_TENON] [OUTPUT FOLDER]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ]; then
  echo "usage: scripts/bench-memory.sh TENON [OTHER_TENON] [OUTPUT FOLDER]" >&2
  exit 2
fi
[ -x /usr/bin/time ] || { echo "bench-memory: needs GNU time (apt-get install time)" >&2; exit 1; }
binaries=("$(realpath "$1")")
[ $# -ge 2 ] && binaries+=("$(realpath "$2")")
out=${3:-bench-memory}
mkdir -p "$out"
[ -f "$out/stairs-50.yaml" ] || "${binaries[-1]}" generate stairs 50 --out "$out/stairs-50.yaml"

runs=(
  "chair examples/chair.yaml --seed 1 --target-regrasps 1"
  "stairs-4 examples/stairs-4.yaml --seed 1 --target-regrasps 0"
  "stairs-9 examples/stairs-9.yaml --seed 1 --target-regrasps 0"
  "stairs-16 examples/stairs-16.yaml --seed 2 --target-regrasps 0"
  "stairs-25 examples/stairs-25.yaml --seed 1 --target-regrasps 0"
  "grid-2x2 examples/grid-2x2.yaml --seed 5 --target-regrasps 1"
  "grid-3x3 examples/grid-3x3.yaml --seed 1 --target-regrasps 100"
  "stairs-50 $out/stairs-50.yaml --seed 1 --target-regrasps 0"
)

# One run: peak RSS (MiB), wall and CPU seconds, and the regrasps of the plan.
measure() {  # binary, label, words...
  local tenon=$1 label=$2
  shift 2
  /usr/bin/time -v "$tenon" plan "$@" --quiet --time-limit 600 --out "$out/$label.json" \
    2> "$out/$label.time" > /dev/null || true
  awk -F': ' '/Maximum resident/ {rss=$2/1024} /User time/ {cpu+=$2} /System time/ {cpu+=$2}
              /Elapsed/ {n=split($2,t,":"); wall=(n==3 ? t[1]*3600+t[2]*60+t[3] : t[1]*60+t[2])}
              END {printf "%.0f %.2f %.2f", rss, wall, cpu}' "$out/$label.time"
}

if [ ${#binaries[@]} -eq 1 ]; then
  echo "| instance | peak RSS (MiB) | wall (s) | CPU (s) |"
  echo "|---|---|---|---|"
else
  echo "| instance | peak RSS old (MiB) | peak RSS new (MiB) | wall old (s) | wall new (s) | CPU old (s) | CPU new (s) | CPU new/old | same plan |"
  echo "|---|---|---|---|---|---|---|---|---|"
fi
for entry in "${runs[@]}"; do
  read -r -a words <<< "$entry"
  name=${words[0]}
  read -r rss_a wall_a cpu_a <<< "$(measure "${binaries[0]}" "$name-a" "${words[@]:1}")"
  if [ ${#binaries[@]} -eq 1 ]; then
    echo "| $name | $rss_a | $wall_a | $cpu_a |"
    continue
  fi
  read -r rss_b wall_b cpu_b <<< "$(measure "${binaries[1]}" "$name-b" "${words[@]:1}")"
  same=no
  if command -v jq > /dev/null && [ -s "$out/$name-a.json" ] && [ -s "$out/$name-b.json" ]; then
    strip='del(.seconds, .planner.options) | .trace |= map(del(.t))'
    cmp -s <(jq "$strip" "$out/$name-a.json") <(jq "$strip" "$out/$name-b.json") && same=yes
  fi
  ratio=$(awk -v a="$cpu_a" -v b="$cpu_b" 'BEGIN {printf "%.2f", (a > 0 ? b / a : 0)}')
  echo "| $name | $rss_a | $rss_b | $wall_a | $wall_b | $cpu_a | $cpu_b | $ratio | $same |"
done

#!/usr/bin/env bash
# tenon export plus toulbar2 on the instances toulbar2 can take (the small test problems and
# coarse versions of the chair, Stairs-4 and Grid-2x2): the size of the exported network, the time
# to export it and to solve it, toulbar2's optimum, and whether the imported plan validates. Each
# toulbar2 run stops after 10 minutes. Not part of the test suite.
# Usage: scripts/bench-export.sh TENON [OUTPUT FOLDER]
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=scripts/toulbar2-verdict.sh
source scripts/toulbar2-verdict.sh
if [ $# -lt 1 ]; then
  echo "usage: scripts/bench-export.sh TENON [OUTPUT FOLDER]" >&2
  exit 2
fi
command -v toulbar2 > /dev/null || { echo "bench-export: needs toulbar2 (apt-get install toulbar2)" >&2; exit 1; }
tenon=$(realpath "$1")
out=${2:-bench-export}
mkdir -p "$out"

coarse="--base-distance-step 0.12 --base-yaw-step-deg 60"
runs=(
  "small_pair tests/data/small_pair.yaml"
  "small_chain tests/data/small_chain.yaml"
  "small_tight tests/data/small_tight.yaml"
  "chair-coarse examples/chair.yaml $coarse"
  "stairs-4-coarse examples/stairs-4.yaml $coarse --grasp-step 0.06"
  "grid-2x2-coarse examples/grid-2x2.yaml $coarse --grasp-step 0.06"
)

seconds() {  # command...: runs it, prints its wall time in seconds
  local start end
  start=$(date +%s.%N)
  "$@"
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN {printf "%.2f", b - a}'
}

solve() {  # network, solution, log: toulbar2 for 10 minutes at most (it exits 0 whatever happens)
  timeout 600 toulbar2 "$1" -w="$2" > "$3" 2>&1 || true
}

echo "| instance | resolution flags | variables | tuples | wcsp (MB) | export (s) | toulbar2 (s) | optimum | plan valid |"
echo "|---|---|---|---|---|---|---|---|---|"
for entry in "${runs[@]}"; do
  read -r -a words <<< "$entry"
  name=${words[0]} problem=${words[1]} flags=("${words[@]:2}")
  network="$out/$name.wcsp"
  export_s=$(seconds "$tenon" export "$problem" "${flags[@]}" --out "$network" 2> "$out/$name.export.log")
  variables=$(sed -n 's/^tenon: \([0-9]*\) variables.*/\1/p' "$out/$name.export.log")
  tuples=$(sed -n 's/.* \([0-9]*\) tuples written.*/\1/p' "$out/$name.export.log")
  size=$(awk -v b="$(stat -c %s "$network")" 'BEGIN {printf "%.1f", b / 1e6}')
  rm -f "$out/$name.sol"
  solve_s=$(seconds solve "$network" "$out/$name.sol" "$out/$name.toulbar2.log")
  toulbar2_verdict "$tenon" "$problem" "$network" "$name" "$out" "${flags[@]}"
  echo "| $name | ${flags[*]:-none} | $variables | $tuples | $size | $export_s | $solve_s | ${optimum:-none} | $valid |"
done

#!/usr/bin/env bash
# Fresh machine to first plan: installs the dependencies, builds tenon, plans the chair example of
# the paper (Fig. 4) and validates the plan.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/tenon plan examples/chair.yaml --time-limit 60 --out out/chair-plan.json
./build/tenon validate examples/chair.yaml out/chair-plan.json

#!/usr/bin/env bash
# Fresh machine to first result: installs the dependencies, builds tenon, and runs it on the chair
# example of the paper (Fig. 4): the grasping-configuration domains of every operation.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/tenon domains examples/chair.yaml

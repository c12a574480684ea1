#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite with ctest.
# --quick: only the tests labelled quick (ctest -L quick), a few minutes; see tests/CMakeLists.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
labels=()
case "${1:-}" in
  --quick) labels=(-L quick) ;;
  "") ;;
  *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
esac
bash scripts/install-deps.sh
bash scripts/build.sh
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 1200 "${labels[@]}"

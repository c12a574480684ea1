#!/usr/bin/env bash
# Formats every C++ file of the project as .clang-format says (the `format` test checks this).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files '*.cpp' '*.h' | grep -v '/node_modules/' | xargs clang-format -i --style=file

#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite, in three steps:
#   1. the Release build (./build) and every ctest test of it;
#   2. the same sources built with AddressSanitizer and UndefinedBehaviorSanitizer (float-cast-
#      overflow added) into ./build-asan, running the tests labelled quick there
#      (scripts/test-sanitized.sh; the slow ones have run in step 1);
#   3. the libFuzzer targets (problem loader, plan reader) for FUZZ_RUNS inputs each, 20000 unless
#      set (scripts/fuzz.sh, ./build-fuzz).
# Stops at the first step that fails. Options, for working on tenon rather than for CI:
#   --quick          step 1 with the quick tests only (ctest -L quick), a few minutes
#   --no-sanitizers  leave out step 2
#   --no-fuzz        leave out step 3
set -euo pipefail
cd "$(dirname "$0")/.."
labels=()
sanitizers=1
fuzz=1
for option in "$@"; do
  case "$option" in
    --quick) labels=(-L quick) sanitizers=0 fuzz=0 ;;
    --no-sanitizers) sanitizers=0 ;;
    --no-fuzz) fuzz=0 ;;
    *) echo "usage: scripts/test.sh [--quick] [--no-sanitizers] [--no-fuzz]" >&2; exit 2 ;;
  esac
done

step_start=$SECONDS
report=()
finished() { report+=("$1: $((SECONDS - step_start)) s"); step_start=$SECONDS; }

bash scripts/install-deps.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure --parallel "$(nproc)" --timeout 1200 "${labels[@]}")
finished "build and test suite"

if [ "$sanitizers" -eq 1 ]; then
  bash scripts/test-sanitized.sh
  finished "sanitized build and quick tests"
fi
if [ "$fuzz" -eq 1 ]; then
  bash scripts/fuzz.sh "${FUZZ_RUNS:-20000}"
  finished "fuzzers"
fi
printf 'test: passed; %s\n' "$(IFS=';'; echo "${report[*]}" | sed 's/;/; /g')"

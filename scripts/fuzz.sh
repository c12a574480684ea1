#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz into ./build-fuzz (clang, AddressSanitizer,
# UndefinedBehaviorSanitizer) and runs each for RUNS inputs (default 20000): the problem loader
# and the plan reader. Fails when any input crashes, trips a sanitizer, leaks, takes longer than
# the timeout, or grows past the memory limit; the input is kept under build-fuzz/artifacts/.
# The seeds are the examples, the test problems and tests/fuzz/corpus/; inputs the fuzzer finds
# interesting accumulate in build-fuzz/corpus/, so later runs start from there.
#   scripts/fuzz.sh [RUNS]      e.g. scripts/fuzz.sh 1000000 for a longer run (docs/reliability.md)
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-20000}"
case "$runs" in '' | *[!0-9]*) echo "fuzz: RUNS must be a whole number, got '$runs'" >&2; exit 2 ;; esac

if [ ! -f build-fuzz/CMakeCache.txt ]; then
  generator=()
  command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
  launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # Assertions stay on (no NDEBUG): a failed assertion is a finding too.
  cmake -S . -B build-fuzz "${generator[@]}" "${launcher[@]}" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_CXX_COMPILER=clang++ -DTENON_BUILD_FUZZERS=ON \
    -DTENON_BUILD_TESTS=OFF -DTENON_BUILD_BENCHMARKS=OFF -DTENON_BUILD_PYTHON=OFF
fi
cmake --build build-fuzz --parallel "$(nproc)" --target fuzz_problem fuzz_plan

# Read-only seeds, gathered afresh each run; new finds go to build-fuzz/corpus/<target>.
rm -rf build-fuzz/seeds
mkdir -p build-fuzz/seeds/problem build-fuzz/seeds/plan build-fuzz/artifacts \
  build-fuzz/corpus/problem build-fuzz/corpus/plan
for file in examples/*.yaml tests/data/*.yaml tests/data/bad/*.yaml tests/fuzz/corpus/problem/*; do
  [ -f "$file" ] && cp "$file" "build-fuzz/seeds/problem/$(echo "$file" | tr / _)"
done
for file in tests/fuzz/corpus/plan/*; do
  [ -f "$file" ] && cp "$file" "build-fuzz/seeds/plan/$(basename "$file")"
done

# Per input: 25 s at most (a problem with the finest default discretization loads in well under
# a second here), 2 GB in all and 512 MB in one allocation (caught at once, with the allocation's
# stack and the input kept, where the 2 GB limit is checked only once a second), 64 kB (the
# largest example is 17 kB).
# Allocation stacks of 8 frames: every distinct stack is kept for the whole run, and with the
# default 30 the memory they take alone grows past the limit in a long run.
export ASAN_OPTIONS="detect_leaks=1:malloc_context_size=8"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
failed=()
for target in problem plan; do
  log="build-fuzz/fuzz_$target.log"
  status=0
  build-fuzz/fuzz_$target -runs="$runs" -timeout=25 -rss_limit_mb=2048 -malloc_limit_mb=512 \
    -max_len=65536 \
    -dict="tests/fuzz/$target.dict" -artifact_prefix="build-fuzz/artifacts/$target-" \
    -print_final_stats=1 "build-fuzz/corpus/$target" "build-fuzz/seeds/$target" \
    >"$log" 2>&1 || status=$?
  executed=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ "$status" -eq 0 ]; then
    echo "fuzz: $target: ${executed:-?} executions, no finding"
  else
    echo "fuzz: $target: FAILED (exit $status) after ${executed:-?} executions; see $log" >&2
    grep -E '^(==[0-9]+==ERROR|SUMMARY|artifact_prefix|Test unit written|fuzz_)' "$log" >&2 || tail -20 "$log" >&2
    failed+=("$target")
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: findings in: ${failed[*]}" >&2; exit 1; }

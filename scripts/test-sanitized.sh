#!/usr/bin/env bash
# Builds tenon with AddressSanitizer and UndefinedBehaviorSanitizer into ./build-asan, with
# float-cast-overflow added (-fsanitize=undefined leaves it out) and every report fatal, and runs
# the test suite there. The suite under sanitizers is several times slower than the normal build,
# so only the tests labelled "quick" run when the suite has that label (the rest run in the normal
# build); without the label, every test runs. Arguments replace that choice and go to ctest,
# e.g. `scripts/test-sanitized.sh -R geometry` or `scripts/test-sanitized.sh -L slow`.
set -euo pipefail
cd "$(dirname "$0")/.."

sanitizers="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all"
# GCC 12 under AddressSanitizer reports std::function's own storage as maybe uninitialized in
# every file that copies one, a false alarm that buried the build log's real warnings.
flags="$sanitizers -fno-omit-frame-pointer -Wno-maybe-uninitialized"
if [ ! -f build-asan/CMakeCache.txt ]; then
  generator=()
  command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
  launcher=()
  command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  # No Python module: an instrumented module cannot be loaded into an uninstrumented python3.
  cmake -S . -B build-asan "${generator[@]}" "${launcher[@]}" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=g++ \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
    -DTENON_BUILD_BENCHMARKS=OFF -DTENON_BUILD_PYTHON=OFF
fi
cmake --build build-asan --parallel "$(nproc)"

# A report aborts the test program with its stack; leaks are reported when a program exits.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

cd build-asan
selection=("$@")
if [ ${#selection[@]} -eq 0 ]; then
  if ctest -N -L '^quick$' | grep -q 'Total Tests: [1-9]'; then
    selection=(-L '^quick$')
    echo "test-sanitized: running the tests labelled quick"
  else
    echo "test-sanitized: no test is labelled quick; running every test"
  fi
fi
ctest --output-on-failure --parallel "$(nproc)" --timeout 3000 "${selection[@]}"

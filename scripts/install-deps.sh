#!/usr/bin/env bash
# Installs every Debian package tenon needs to build, test and plot, and the browser tests' npm
# packages from their lock file. Run as root on Debian 12. clang and libclang-rt-14-dev (libFuzzer
# and clang's sanitizer runtimes) are for scripts/fuzz.sh; GCC's sanitizer runtimes, for
# scripts/test-sanitized.sh, come with build-essential. pybind11-dev and python3-dev build the Python
# module, whose tests use python3-pytest and python3-numpy and whose example plots with
# python3-matplotlib; dpkg-dev's dpkg-shlibdeps finds the Debian package's dependencies. python3
# (Debian's /usr/bin/python3) also runs scripts/make-chair-meshes.py and its test. toulbar2 is the
# solver the tests cross-check `tenon export` against; time (/usr/bin/time -v) measures peak
# memory in scripts/bench-memory.sh. Idempotent: packages already present are left alone.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libfcl-dev libccd-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libassimp-dev libqhull-dev libssl-dev libgtest-dev libgmock-dev libbenchmark-dev libompl-dev
  liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev
  gnuplot-nox python3
  toulbar2 time
  libjs-three chromium
  clang libclang-rt-14-dev clang-format
  pybind11-dev python3-dev python3-pytest python3-numpy python3-matplotlib
  dpkg-dev
)
# The browser tests run on node and npm. A node that is already installed (another build of
# nodejs that bundles npm, say) is kept: Debian's npm package would conflict with it.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: these packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"

# The browser tests' npm packages, exactly as locked. Skipped (and so needs no network) when
# node_modules was installed from this very lock file.
browser_tests=tests/browser
stamp="$browser_tests/node_modules/.installed-from-lock"
if ! cmp -s "$browser_tests/package-lock.json" "$stamp"; then
  (cd "$browser_tests" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$browser_tests/package-lock.json" "$stamp"
fi
echo "install-deps: npm packages of $browser_tests present"

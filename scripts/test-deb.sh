#!/usr/bin/env bash
# Makes the Debian package of a build (cpack -G DEB), unpacks it into a scratch root with
# dpkg-deb -x (no root rights, no container), and runs the unpacked files: tenon --version, the
# chair plan and its validation, and the Python module.
# Usage: scripts/test-deb.sh BUILD_FOLDER SCRATCH_FOLDER
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: scripts/test-deb.sh BUILD_FOLDER SCRATCH_FOLDER" >&2
  exit 2
fi
build=$(realpath "$1")
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
scratch=$(realpath "$scratch")

(cd "$build" && cpack -G DEB -B "$scratch/out" > "$scratch/cpack.log") \
  || { cat "$scratch/cpack.log" >&2; exit 1; }
deb=$(ls "$scratch"/out/tenon_*.deb)
echo "test-deb: made $(basename "$deb")"
depends=$(dpkg-deb -f "$deb" Depends)
echo "test-deb: Depends: $depends"
for library in libfcl libassimp libqhull libyaml-cpp libssl libstdc++; do
  grep -q "$library" <<< "$depends" || { echo "test-deb: Depends lacks $library" >&2; exit 1; }
done

root="$scratch/root"
dpkg-deb -x "$deb" "$root"
tenon="$root/usr/bin/tenon"
"$tenon" --version
examples="$root/usr/share/tenon/examples"
"$tenon" plan "$examples/chair.yaml" --seed 1 --target-regrasps 1 --quiet --out "$scratch/chair.json"
"$tenon" validate "$examples/chair.yaml" "$scratch/chair.json"

python_dir="$root/usr/lib/python3/dist-packages"
if ls "$python_dir"/tenon*.so > /dev/null 2>&1; then
  PYTHONPATH="$python_dir" /usr/bin/python3 -c "
import sys, tenon
assert tenon.__file__.startswith('$python_dir'), tenon.__file__
plan = tenon.Plan.read('$scratch/chair.json')
problem = tenon.load_problem('$examples/chair.yaml')
assert plan.regrasps == 1 and tenon.validate(problem, plan) == []
print('test-deb: the unpacked Python module reads and validates the plan')
"
fi
echo "test-deb: the unpacked package plans and validates the chair"

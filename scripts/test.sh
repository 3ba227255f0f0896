#!/usr/bin/env bash
# Installs what is missing, builds, and runs every suite: the C++ tests
# (ctest), the Blender tests under Debian's Blender 3.4 (`blender -b`) and
# under the newest bpy module from PyPI, the Python module's tests, and a
# bounded fuzzing run under ASan + UBSan. Non-zero exit on any failure.
set -uo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh || exit 1
scripts/build.sh || exit 1

status=0
echo "== C++ tests (ctest)"
(cd build && /usr/bin/ctest --output-on-failure -j "$(nproc)") || status=1

echo "== Blender tests (blender -b, pytest)"
blender -b --factory-startup --python-exit-code 1 -P tests/blender/run.py -- -q \
  >build/blender-tests.log 2>&1 || status=1
grep -v -E '^(Blender quit|Read prefs|Color management)' build/blender-tests.log || true

echo "== Blender tests (bpy module from PyPI, pytest)"
python3 tests/blender/run_bpy.py -q >build/blender-bpy-tests.log 2>&1 || status=1
cat build/blender-bpy-tests.log

echo "== Python module tests (pytest, /usr/bin/python3)"
tests/python/run.sh build || status=1

echo "== Fuzzing (libFuzzer, ASan + UBSan, bounded)"
tests/fuzz/run.sh 25 || status=1

if [ $status -eq 0 ]; then echo "== all tests passed"; else echo "== TESTS FAILED"; fi
exit $status

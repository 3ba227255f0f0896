#!/usr/bin/env bash
# Installs what is missing, builds, runs the C++ tests (ctest) and the
# Blender tests (pytest inside `blender -b`). Non-zero exit on any failure.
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

if [ $status -eq 0 ]; then echo "== all tests passed"; else echo "== TESTS FAILED"; fi
exit $status

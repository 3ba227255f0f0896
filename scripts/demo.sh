#!/usr/bin/env bash
# The demo: install what is missing, build, then unwrap blend-fixtures/demo.blend
# with the add-on inside Blender. Writes out/demo_unwrapped.blend and
# out/demo_uv.png and prints what it did; non-zero exit on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out}

scripts/setup.sh
scripts/build.sh

mkdir -p "$OUT"
# --factory-startup: the user's own preferences and add-ons stay out of it.
blender -b --factory-startup blend-fixtures/demo.blend --python-exit-code 1 \
  -P scripts/demo_blender.py -- "$OUT" 2>&1 | grep -v -E '^(Blender quit|Read prefs|Color management)$'
exit "${PIPESTATUS[0]}"

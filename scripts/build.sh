#!/usr/bin/env bash
# Configures and builds everything into build/ with Debian's CMake 3.25
# (/usr/bin/cmake; the pip cmake 4.x that may be first on PATH is not used).
set -euo pipefail
cd "$(dirname "$0")/.."
CMAKE=/usr/bin/cmake
BUILD_TYPE=${CUV_BUILD_TYPE:-Release}
BUILD_DIR=${CUV_BUILD_DIR:-build}   # another directory for a second, independent build
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  "$CMAKE" -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" \
    -DPython_EXECUTABLE=/usr/bin/python3 >/dev/null
fi
"$CMAKE" --build "$BUILD_DIR" -j "$(nproc)" -- --no-print-directory

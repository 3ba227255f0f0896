#!/usr/bin/env bash
# Runs the Python tests of the cuv_native module with Debian's python3 and
# pytest. Usage: tests/python/run.sh [BUILD_DIR] [pytest args...]
# (BUILD_DIR defaults to build; its python/ folder holds the module).
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${1:-build}
shift || true
export CUV_NATIVE_DIR="$PWD/$BUILD_DIR/python"
exec /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python "$@"

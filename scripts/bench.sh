#!/usr/bin/env bash
# Side-by-side benchmark against Blender's own unwrap (not part of the tests):
#   scripts/bench.sh [tests/bench/run.py options]
# e.g. scripts/bench.sh --sizes 10k,100k --meshes lion,bunny00 --repeat 3
# Needs the build (scripts/build.sh: build/bin/cuv and the add-on's
# cuv_native) and Blender. matplotlib (for the plot only) is installed for
# the python3 first on PATH (pyenv), never for /usr/bin/python3.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! python3 -c "import matplotlib" 2>/dev/null; then
  python3 -m pip install --quiet matplotlib || echo "bench: matplotlib not installed; no plot"
fi
exec /usr/bin/python3 tests/bench/run.py "$@"

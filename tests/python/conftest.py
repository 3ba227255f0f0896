"""Finds the cuv_native module of a build tree: $CUV_NATIVE_DIR, else
build-robust/python, else build/python (relative to the repository)."""

import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _module_dir():
    wanted = os.environ.get("CUV_NATIVE_DIR")
    candidates = [wanted] if wanted else [os.path.join(ROOT, d, "python") for d in ("build-robust", "build")]
    for d in candidates:
        if d and os.path.isdir(d) and any(f.startswith("cuv_native") for f in os.listdir(d)):
            return d
    raise RuntimeError("no cuv_native module in %s (set CUV_NATIVE_DIR)" % candidates)


sys.path.insert(0, _module_dir())

# SPDX-License-Identifier: GPL-2.0-or-later
"""Run the add-on's pytest suite inside Blender.

    blender -b --factory-startup --python-exit-code 1 -P tests/blender/run.py -- [pytest args]

Puts the checkout's ``addon/`` first on ``sys.path`` (so ``constrained_uv``
is this working tree's, with the ``cuv_native`` the build copied into it),
runs pytest on this folder and exits Blender with pytest's exit code.
"""

from __future__ import annotations

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def main() -> int:
    argv = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else []
    sys.path.insert(0, os.path.join(ROOT, "addon"))
    import pytest

    # Run this folder unless paths were given; no cache folder in the checkout.
    paths = [] if any(os.path.exists(arg.split("::")[0]) for arg in argv) else [HERE]
    return int(pytest.main(["-p", "no:cacheprovider", "--rootdir", HERE, *paths, *argv]))


if __name__ == "__main__":
    sys.exit(main())

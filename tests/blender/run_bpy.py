# SPDX-License-Identifier: GPL-2.0-or-later
"""Run the add-on's pytest suite with the ``bpy`` module (Blender as a Python module).

    python3 tests/blender/run_bpy.py [pytest args]

The same suite as ``run.py`` (which runs inside the ``blender`` program),
here against the newest ``bpy`` that pip installs (``scripts/setup.sh``
installs it for the python3 first on PATH). ``bpy`` is imported first, as a
Blender process would have it, then the checkout's ``addon/`` goes first on
``sys.path`` with the ``cuv_native`` the build copied into the add-on.
Exits with pytest's exit code.
"""

from __future__ import annotations

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def main(argv: list[str]) -> int:
    try:
        import bpy
    except ImportError as error:
        print(
            f"run_bpy: the bpy module is missing ({error}); run scripts/setup.sh", file=sys.stderr
        )
        return 2
    print(f"run_bpy: bpy {bpy.app.version_string}, Python {sys.version.split()[0]}")
    sys.path.insert(0, os.path.join(ROOT, "addon"))
    import pytest

    paths = [] if any(os.path.exists(arg.split("::")[0]) for arg in argv) else [HERE]
    return int(pytest.main(["-p", "no:cacheprovider", "--rootdir", HERE, *paths, *argv]))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

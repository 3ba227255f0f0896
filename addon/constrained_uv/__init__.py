# SPDX-License-Identifier: GPL-2.0-or-later
"""Constrained UV: UV unwrapping that keeps artist-tagged lines, circles,
angles, shapes and pins, with the paper's two-step ARAP-like method.

The solver is the native module ``cuv_native`` (built from this project's
C++ library); it is imported on first use, never at registration, so the
add-on registers even when the binary is missing (the operator then
explains why it is disabled).

Ships as a legacy add-on (``bl_info``, Blender 3.4+) and as a Blender 4.2+
extension (``blender_manifest.toml`` beside this file).
"""

from __future__ import annotations

bl_info = {
    "name": "Constrained UV",
    "author": "Constrained UV contributors",
    "version": (0, 2, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport (Edit Mode) > UV > Constrained Unwrap; Edge menu > Constrained UV; "
    "Sidebar > Constrained UV; UV Editor > UV > Unwrap",
    "description": "Unwrap with constraints: seams cut islands, sharp edges become straight lines "
    "and circles, face groups keep their shape, pins stay",
    "category": "UV",
}

# Reload guard for "Reload Scripts": Python submodules only (a compiled
# module cannot be reloaded; native.py keeps whatever it loaded).
_SUBMODULES = (
    "mesh_data",
    "cut",
    "tags",
    "messages",
    "layout",
    "native",
    "solve",
    "properties",
    "taglist",
    "operators",
    "ui",
)
if "bpy" in locals():
    import importlib

    for _name in _SUBMODULES:
        importlib.reload(globals()[_name])
    del _name

import bpy  # noqa: E402, F401  (the reload guard above looks for it)

from . import (  # noqa: E402, F401
    cut,
    layout,
    mesh_data,
    messages,
    native,
    operators,
    properties,
    solve,
    taglist,
    tags,
    ui,
)

# Registered in this order, unregistered in reverse.
_modules = (properties, operators, ui)


def register() -> None:
    for module in _modules:
        module.register()


def unregister() -> None:
    for module in reversed(_modules):
        module.unregister()

# SPDX-License-Identifier: GPL-2.0-or-later
"""Constrained UV: UV unwrapping with the paper's two-step ARAP-like method.

The solver is the native module ``cuv_native`` (built from this project's
C++ library); it is imported on first use, never at registration, so the
add-on registers even when the binary is missing (the operator then
explains why it is disabled).
"""

from __future__ import annotations

bl_info = {
    "name": "Constrained UV",
    "author": "Constrained UV contributors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "3D Viewport (Edit Mode) > UV > Constrained Unwrap; UV Editor > UV > Unwrap",
    "description": "Unwrap selected faces with a two-step ARAP-like solver; seams cut islands",
    "category": "UV",
}

# Reload guard for "Reload Scripts": Python submodules only (a compiled
# module cannot be reloaded; native.py keeps whatever it loaded).
if "bpy" in locals():
    import importlib

    for _module in (mesh_data, layout, native, solve, operators, ui):  # noqa: F821
        importlib.reload(_module)
    del _module

import bpy  # noqa: E402, F401  (the reload guard above looks for it)

from . import layout, mesh_data, native, operators, solve, ui  # noqa: E402, F401

# Registered in this order, unregistered in reverse.
_modules = (operators, ui)


def register() -> None:
    for module in _modules:
        module.register()


def unregister() -> None:
    for module in reversed(_modules):
        module.unregister()

# SPDX-License-Identifier: GPL-2.0-or-later
"""Menu entries, placed right above Blender's own Unwrap.

- 3D Viewport, Edit Mode: UV (``VIEW3D_MT_uv_map``, also the U key menu).
- UV Editor: UV > Unwrap (``IMAGE_MT_uvs_unwrap``, the submenu of
  ``IMAGE_MT_uvs`` that holds Unwrap; also the U key menu there).
"""

from __future__ import annotations

import bpy

from .operators import UV_OT_constrained_unwrap

MENUS = ("VIEW3D_MT_uv_map", "IMAGE_MT_uvs_unwrap")


def menu_func(self, context: bpy.types.Context) -> None:
    self.layout.operator(UV_OT_constrained_unwrap.bl_idname)


def register() -> None:
    for name in MENUS:
        getattr(bpy.types, name).prepend(menu_func)


def unregister() -> None:
    for name in reversed(MENUS):
        getattr(bpy.types, name).remove(menu_func)

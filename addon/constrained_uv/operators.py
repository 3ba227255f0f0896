# SPDX-License-Identifier: GPL-2.0-or-later
"""Operators. Thin: options and reports here, the work in ``solve.py``."""

from __future__ import annotations

import bpy
from bpy.props import BoolProperty, FloatProperty, IntProperty

from . import native, solve


class UV_OT_constrained_unwrap(bpy.types.Operator):
    """Unwrap the selected faces with the Constrained UV solver; seams cut islands"""

    bl_idname = "uv.constrained_unwrap"
    bl_label = "Constrained Unwrap"
    # Redo re-runs execute from the restored state, so options can be tweaked
    # in the redo panel; every run re-reads the mesh.
    bl_options = {"REGISTER", "UNDO"}

    max_iterations: IntProperty(
        name="Max Iterations",
        description="Re-weighting iterations against flipped triangles (0: solve once)",
        default=40,
        min=0,
        soft_max=100,
    )
    pack_islands: BoolProperty(
        name="Pack Islands",
        description="Pack the islands into the UV square with Blender's island packer",
        default=True,
    )
    margin: FloatProperty(
        name="Margin",
        description="Space between islands, as a fraction of the UV square",
        default=0.001,
        min=0.0,
        max=1.0,
        soft_max=0.1,
        precision=3,
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if context.mode != "EDIT_MESH":
            cls.poll_message_set("Works on meshes in Edit Mode")
            return False
        if not native.available():
            cls.poll_message_set(native.load_error() or "cuv_native is not available")
            return False
        return True

    def draw(self, context: bpy.types.Context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "max_iterations")
        layout.prop(self, "pack_islands")
        layout.prop(self, "margin")

    def execute(self, context: bpy.types.Context) -> set[str]:
        settings = solve.Settings(
            max_iterations=self.max_iterations,
            pack_islands=self.pack_islands,
            margin=self.margin,
        )
        outcome = solve.unwrap_edit_mode(context, settings)
        if not outcome.ok:
            self.report({"ERROR"}, outcome.error)
            return {"CANCELLED"}
        for note in outcome.notes:
            self.report({"WARNING"}, note)
        self.report({"WARNING"} if outcome.flipped else {"INFO"}, outcome.summary())
        return {"FINISHED"}


classes = (UV_OT_constrained_unwrap,)

register, unregister = bpy.utils.register_classes_factory(classes)

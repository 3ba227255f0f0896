# SPDX-License-Identifier: GPL-2.0-or-later
"""Menu entries and the sidebar panel.

- 3D Viewport, Edit Mode: UV (``VIEW3D_MT_uv_map``, also the U key menu):
  Constrained Unwrap, right above Blender's own Unwrap.
- UV Editor: UV > Unwrap (``IMAGE_MT_uvs_unwrap``, the submenu of
  ``IMAGE_MT_uvs`` that holds Unwrap; also the U key menu there).
- 3D Viewport, Edit Mode: Edge menu > Constrained UV (Mark Line / Circle /
  Keep Shape, Clear Constraint, Add Angle Constraint), beside Mark Seam and
  Mark Sharp; Face menu > Mark / Clear Keep Shape Region.
- Sidebar (N) > Constrained UV: the unwrap, the mark operators and the list
  of tagged chains, regions and angles, where a chain's type can be changed.
"""

from __future__ import annotations

import bpy

from . import operators, properties

MENUS = ("VIEW3D_MT_uv_map", "IMAGE_MT_uvs_unwrap")
EDGE_MENU = "VIEW3D_MT_edit_mesh_edges"
FACE_MENU = "VIEW3D_MT_edit_mesh_faces"


def menu_func(self, context: bpy.types.Context) -> None:
    self.layout.operator(operators.UV_OT_constrained_unwrap.bl_idname)


class VIEW3D_MT_cuv_edges(bpy.types.Menu):
    """Constrained UV tags on edges"""

    bl_idname = "VIEW3D_MT_cuv_edges"
    bl_label = "Constrained UV"

    def draw(self, context: bpy.types.Context) -> None:
        layout = self.layout
        layout.operator(operators.MESH_OT_cuv_mark_line.bl_idname)
        layout.operator(operators.MESH_OT_cuv_mark_line.bl_idname, text="Mark Line U").axis = "U"
        layout.operator(operators.MESH_OT_cuv_mark_line.bl_idname, text="Mark Line V").axis = "V"
        layout.operator(operators.MESH_OT_cuv_mark_circle.bl_idname)
        layout.operator(operators.MESH_OT_cuv_mark_shape.bl_idname)
        layout.operator(operators.MESH_OT_cuv_clear_constraint.bl_idname)
        layout.separator()
        for kind, label, _ in properties.ANGLE_KINDS:
            layout.operator(
                operators.MESH_OT_cuv_add_angle.bl_idname, text=f"Add Angle: {label}"
            ).kind = kind


def edge_menu_func(self, context: bpy.types.Context) -> None:
    self.layout.separator()
    self.layout.menu(VIEW3D_MT_cuv_edges.bl_idname)


def face_menu_func(self, context: bpy.types.Context) -> None:
    layout = self.layout
    layout.separator()
    layout.operator(operators.MESH_OT_cuv_mark_region.bl_idname)
    layout.operator(operators.MESH_OT_cuv_clear_region.bl_idname)


KIND_ICONS = {"CHAIN": "EDGESEL", "REGION": "FACESEL", "ANGLE": "DRIVER_ROTATIONAL_DIFFERENCE"}


class CUV_UL_tags(bpy.types.UIList):
    """Tagged chains, regions and angles"""

    bl_idname = "CUV_UL_tags"

    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.label(text=item.label, icon=KIND_ICONS.get(item.kind, "DOT"))
        row.label(text=item.type)
        row.operator(
            operators.MESH_OT_cuv_select_tag.bl_idname, text="", icon="RESTRICT_SELECT_OFF"
        ).item = index


class VIEW3D_PT_constrained_uv(bpy.types.Panel):
    """Constrained UV: tags and unwrap"""

    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "Constrained UV"
    bl_label = "Constrained UV"
    bl_context = "mesh_edit"

    def draw(self, context: bpy.types.Context) -> None:
        layout = self.layout
        layout.operator(operators.UV_OT_constrained_unwrap.bl_idname, icon="UV")

        column = layout.column(align=True)
        column.label(text="Mark Selected Edges")
        row = column.row(align=True)
        row.operator(operators.MESH_OT_cuv_mark_line.bl_idname, text="Line")
        row.operator(operators.MESH_OT_cuv_mark_circle.bl_idname, text="Circle")
        row.operator(operators.MESH_OT_cuv_mark_shape.bl_idname, text="Keep Shape")
        row = column.row(align=True)
        row.operator(operators.MESH_OT_cuv_clear_constraint.bl_idname, text="Clear")
        row.operator(operators.MESH_OT_cuv_mark_region.bl_idname, text="Region (Faces)")
        row = column.row(align=True)
        for kind, label, _ in properties.ANGLE_KINDS:
            row.operator(operators.MESH_OT_cuv_add_angle.bl_idname, text=label).kind = kind

        wm = context.window_manager
        header = layout.row()
        header.label(text=f"Tags ({len(wm.cuv_tags)})")
        header.operator(operators.MESH_OT_cuv_refresh_tags.bl_idname, text="", icon="FILE_REFRESH")
        layout.template_list(
            CUV_UL_tags.bl_idname, "", wm, "cuv_tags", wm, "cuv_tags_index", rows=4
        )
        if not (0 <= wm.cuv_tags_index < len(wm.cuv_tags)):
            return
        item = wm.cuv_tags[wm.cuv_tags_index]
        box = layout.box()
        box.label(text=item.label)
        if item.kind == "CHAIN":
            grid = box.grid_flow(columns=3, align=True)
            for type_id, label, _ in operators.CHAIN_TYPES:
                op = grid.operator(operators.MESH_OT_cuv_set_chain_type.bl_idname, text=label)
                op.item = wm.cuv_tags_index
                op.type = type_id
        elif item.kind == "ANGLE":
            op = box.operator(operators.MESH_OT_cuv_remove_angle.bl_idname, icon="X")
            op.object_name = item.object_name
            op.index = item.index


classes = (VIEW3D_MT_cuv_edges, CUV_UL_tags, VIEW3D_PT_constrained_uv)

_register_classes, _unregister_classes = bpy.utils.register_classes_factory(classes)


def register() -> None:
    _register_classes()
    for name in MENUS:
        getattr(bpy.types, name).prepend(menu_func)
    getattr(bpy.types, EDGE_MENU).append(edge_menu_func)
    getattr(bpy.types, FACE_MENU).append(face_menu_func)


def unregister() -> None:
    getattr(bpy.types, FACE_MENU).remove(face_menu_func)
    getattr(bpy.types, EDGE_MENU).remove(edge_menu_func)
    for name in reversed(MENUS):
        getattr(bpy.types, name).remove(menu_func)
    _unregister_classes()

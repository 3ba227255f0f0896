# SPDX-License-Identifier: GPL-2.0-or-later
"""The draw code of the panel, menus, list and redo panel, run against a
recording layout (``blender -b`` draws no UI, so typos there would only show
in front of an artist)."""

from __future__ import annotations

import bpy
import pytest
from helpers import edit_faces, open_fixture, select_edges

pytestmark = pytest.mark.usefixtures("solver")


class Recorder:
    """Stands in for bpy.types.UILayout: records operators and labels."""

    def __init__(self, log):
        self.log = log
        self.use_property_split = self.use_property_decorate = self.active = False

    def _child(self, *args, **kwargs):
        return Recorder(self.log)

    row = column = box = grid_flow = split = _child

    def operator(self, idname, text="", icon="NONE", **kwargs):
        assert idname.split(".")[1] in dir(getattr(bpy.ops, idname.split(".")[0])), idname
        self.log.append(("operator", idname, text))
        return Props()

    def label(self, text="", icon="NONE", **kwargs):
        self.log.append(("label", text))

    def prop(self, data, name, **kwargs):
        assert name in data.bl_rna.properties, name
        self.log.append(("prop", name))

    def prop_search(self, data, name, search_data, search_name, **kwargs):
        assert name in data.bl_rna.properties and hasattr(search_data, search_name)
        self.log.append(("prop", name))

    def menu(self, idname, **kwargs):
        assert hasattr(bpy.types, idname), idname
        self.log.append(("menu", idname))

    def separator(self, **kwargs):
        pass

    def template_list(self, list_type, list_id, data, prop, active_data, active_prop, **kwargs):
        assert hasattr(data, prop) and hasattr(active_data, active_prop)
        self.log.append(("list", list_type))


class Props:
    def __setattr__(self, name, value):
        object.__setattr__(self, name, value)


class Drawn:
    def __init__(self, cls, **attributes):
        self.layout = Recorder([])
        self.__dict__.update(attributes)
        self.cls = cls


def test_panel_menus_list_and_redo_panel_draw():
    from constrained_uv import operators, ui

    ob = open_fixture("sharp_open.blend")
    select_edges(ob, [(51, 52), (113, 130)])
    bpy.ops.mesh.cuv_add_angle(kind="PARALLEL")
    edit_faces(ob)
    assert bpy.ops.mesh.cuv_refresh_tags() == {"FINISHED"}
    wm = bpy.context.window_manager
    assert len(wm.cuv_tags) == 3

    for index in range(len(wm.cuv_tags)):  # the box under the list, for each kind of row
        wm.cuv_tags_index = index
        panel = Drawn(ui.VIEW3D_PT_constrained_uv)
        ui.VIEW3D_PT_constrained_uv.draw(panel, bpy.context)
        ops = [entry[1] for entry in panel.layout.log if entry[0] == "operator"]
        assert "uv.constrained_unwrap" in ops and "mesh.cuv_mark_line" in ops
        kind = wm.cuv_tags[index].kind
        assert ("mesh.cuv_set_chain_type" in ops) == (kind == "CHAIN")
        assert ("mesh.cuv_remove_angle" in ops) == (kind == "ANGLE")

    menu = Drawn(ui.VIEW3D_MT_cuv_edges)
    ui.VIEW3D_MT_cuv_edges.draw(menu, bpy.context)
    texts = [entry[2] or entry[1] for entry in menu.layout.log if entry[0] == "operator"]
    assert "Mark Line U" in texts and "Add Angle: Perpendicular" in texts
    for func in (ui.menu_func, ui.edge_menu_func, ui.face_menu_func):
        func(Drawn(None), bpy.context)

    row = Recorder([])
    ui.CUV_UL_tags.draw_item(None, bpy.context, row, wm, wm.cuv_tags[0], 0, wm, "cuv_tags_index", 0)
    assert ("label", "sharp chain through vertices 51..67") in row.log

    # The redo panel: every option shown, the UV map searched in the mesh's layers.
    props = bpy.ops.uv.constrained_unwrap.get_rna_type().properties
    redo = Drawn(operators.UV_OT_constrained_unwrap)
    for prop in props:
        if prop.identifier != "rna_type":
            setattr(redo, prop.identifier, prop.default)
    redo.bl_rna = bpy.ops.uv.constrained_unwrap.get_rna_type()
    operators.UV_OT_constrained_unwrap.draw(redo, bpy.context)
    shown = {entry[1] for entry in redo.layout.log if entry[0] == "prop"}
    assert shown == {p.identifier for p in props if p.identifier != "rna_type"}

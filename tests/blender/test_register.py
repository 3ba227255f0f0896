# SPDX-License-Identifier: GPL-2.0-or-later
"""Registration leaves nothing behind, and a missing solver is explained."""

from __future__ import annotations

import os

import addon_utils
import bpy
import numpy as np
import pytest
from helpers import edit_faces, mesh_arrays, object_mode, open_fixture, uv_layer_bytes

MENUS = ("VIEW3D_MT_uv_map", "IMAGE_MT_uvs_unwrap")
OPERATORS = (
    "uv.constrained_unwrap",
    "mesh.cuv_mark_line",
    "mesh.cuv_mark_circle",
    "mesh.cuv_mark_shape",
    "mesh.cuv_clear_constraint",
    "mesh.cuv_mark_region",
    "mesh.cuv_clear_region",
    "mesh.cuv_add_angle",
    "mesh.cuv_remove_angle",
    "mesh.cuv_refresh_tags",
    "mesh.cuv_select_tag",
    "mesh.cuv_set_chain_type",
)
TYPES = ("VIEW3D_PT_constrained_uv", "CUV_UL_tags", "VIEW3D_MT_cuv_edges")


def property_groups_registered() -> list[bool]:
    from constrained_uv import properties

    return [cls.is_registered for cls in properties.classes]


def operator_exists(idname: str) -> bool:
    module, name = idname.split(".")
    return name in dir(getattr(bpy.ops, module))


def everything_registered() -> bool:
    return (
        all(operator_exists(op) for op in OPERATORS)
        and all(hasattr(bpy.types, t) for t in TYPES)
        and hasattr(bpy.types.Mesh, "cuv_angles")
        and hasattr(bpy.types.WindowManager, "cuv_tags")
        and all(property_groups_registered())
    )


def nothing_registered() -> bool:
    return (
        not any(operator_exists(op) for op in OPERATORS)
        and not any(hasattr(bpy.types, t) for t in TYPES)
        and not hasattr(bpy.types.Mesh, "cuv_angles")
        and not hasattr(bpy.types.WindowManager, "cuv_tags")
        and not any(property_groups_registered())
    )


def edge_menu_entries() -> int:
    from constrained_uv import ui

    count = 0
    for menu, func in (
        ("VIEW3D_MT_edit_mesh_edges", ui.edge_menu_func),
        ("VIEW3D_MT_edit_mesh_faces", ui.face_menu_func),
    ):
        count += func in getattr(getattr(bpy.types, menu).draw, "_draw_funcs", [])
    return count


def menu_has_entry(menu_name: str) -> bool:
    from constrained_uv import ui

    draw_funcs = getattr(getattr(bpy.types, menu_name).draw, "_draw_funcs", [])
    return ui.menu_func in draw_funcs


def is_registered() -> bool:
    return hasattr(bpy.types, "UV_OT_constrained_unwrap") and "constrained_unwrap" in dir(
        bpy.ops.uv
    )


def test_registered_with_menu_entries():
    assert is_registered()
    op = bpy.types.UV_OT_constrained_unwrap
    assert op.bl_idname == "uv.constrained_unwrap"
    assert op.bl_label == "Constrained Unwrap"
    assert op.bl_options == {"REGISTER", "UNDO"}
    props = bpy.ops.uv.constrained_unwrap.get_rna_type().properties
    assert props["max_iterations"].hard_min == 0
    assert props["max_iterations"].soft_max == 100
    for prop in props:
        if prop.identifier != "rna_type":
            assert prop.name and prop.description, prop.identifier
    for menu in MENUS:
        assert menu_has_entry(menu), menu
    assert everything_registered() and edge_menu_entries() == 2
    labels = {
        "mesh.cuv_mark_line": "Mark Line",
        "mesh.cuv_mark_circle": "Mark Circle",
        "mesh.cuv_mark_shape": "Mark Keep Shape",
        "mesh.cuv_clear_constraint": "Clear Constraint",
        "mesh.cuv_mark_region": "Mark Keep Shape Region",
        "mesh.cuv_add_angle": "Add Angle Constraint",
    }
    for idname, label in labels.items():
        module, name = idname.split(".")
        rna = getattr(getattr(bpy.ops, module), name).get_rna_type()
        assert rna.name == label and rna.description, idname
        for prop in rna.properties:
            if prop.identifier != "rna_type":
                assert prop.name and prop.description, (idname, prop.identifier)


def test_register_unregister_twice(addon):
    for _ in range(2):
        addon.unregister()
        assert not is_registered() and nothing_registered()
        assert not any(menu_has_entry(menu) for menu in MENUS)
        assert edge_menu_entries() == 0
        addon.register()
        assert is_registered() and everything_registered()
        assert all(menu_has_entry(menu) for menu in MENUS)
        assert edge_menu_entries() == 2
        assert (
            sum(
                1
                for f in bpy.types.VIEW3D_MT_uv_map.draw._draw_funcs
                if f.__module__.startswith("constrained_uv")
            )
            == 1
        )


def test_disable_enable_twice():
    for _ in range(2):
        addon_utils.disable("constrained_uv", default_set=True)
        assert not is_registered() and nothing_registered()
        addon_utils.enable("constrained_uv", default_set=True)
        assert is_registered() and everything_registered()


def test_poll_requires_edit_mode():
    open_fixture("grid.blend")
    object_mode()
    assert not bpy.ops.uv.constrained_unwrap.poll()
    with pytest.raises(RuntimeError, match="Edit Mode"):
        bpy.ops.uv.constrained_unwrap()


def test_missing_native_module_disables_operator_and_keeps_mesh():
    from constrained_uv import native, solve

    ob = open_fixture("grid.blend")
    before = uv_layer_bytes(ob.data)
    message = "cuv_native failed to load: (simulated by the test)"
    native.reset(None, message)
    try:
        edit_faces(ob)
        assert not bpy.ops.uv.constrained_unwrap.poll()
        with pytest.raises(RuntimeError, match=r"simulated by the test"):
            bpy.ops.uv.constrained_unwrap()
        object_mode()
        outcome = solve.unwrap_meshes([ob], solve.Settings())
        assert not outcome.ok and "simulated by the test" in outcome.error
    finally:
        native.reset()
    object_mode()
    assert uv_layer_bytes(ob.data) == before
    assert np.isfinite(mesh_arrays(ob.data).positions).all()


CHECKOUT_CODE = """
import sys
sys.path.insert(0, "addon")
import constrained_uv
constrained_uv.register()
import bpy
bpy.ops.wm.open_mainfile(filepath="blend-fixtures/sharp_open.blend", load_ui=False)
ob = bpy.data.objects["Sheet"]
bpy.context.view_layer.objects.active = ob
ob.select_set(True)
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
result = bpy.ops.uv.constrained_unwrap()
assert result == {"FINISHED"}, result
bpy.ops.object.mode_set(mode="OBJECT")
print("CHECKOUT-OK", constrained_uv.__file__, ob.data.uv_layers.active.name)
"""


def test_checkout_import_register_and_unwrap_with_defaults():
    """From a checkout: sys.path.insert(0, "addon"); import; register(); unwrap."""
    from helpers import ROOT, code_command, run

    done = run(code_command(CHECKOUT_CODE), cwd=ROOT)
    assert done.returncode == 0, done.stdout + done.stderr
    line = next(x for x in done.stdout.splitlines() if x.startswith("CHECKOUT-OK"))
    assert os.path.join(ROOT, "addon", "constrained_uv") in line and line.endswith("UVMap")

# SPDX-License-Identifier: GPL-2.0-or-later
"""Registration leaves nothing behind, and a missing solver is explained."""

from __future__ import annotations

import addon_utils
import bpy
import numpy as np
import pytest
from helpers import edit_faces, mesh_arrays, object_mode, open_fixture, uv_layer_bytes

MENUS = ("VIEW3D_MT_uv_map", "IMAGE_MT_uvs_unwrap")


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


def test_register_unregister_twice(addon):
    for _ in range(2):
        addon.unregister()
        assert not is_registered()
        assert not any(menu_has_entry(menu) for menu in MENUS)
        addon.register()
        assert is_registered()
        assert all(menu_has_entry(menu) for menu in MENUS)
        assert sum(
            1 for f in bpy.types.VIEW3D_MT_uv_map.draw._draw_funcs if f.__module__.startswith(
                "constrained_uv"
            )
        ) == 1


def test_disable_enable_twice():
    for _ in range(2):
        addon_utils.disable("constrained_uv", default_set=True)
        assert not is_registered()
        addon_utils.enable("constrained_uv", default_set=True)
        assert is_registered()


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

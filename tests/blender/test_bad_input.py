# SPDX-License-Identifier: GPL-2.0-or-later
"""Inputs the solver refuses: CANCELLED, an ERROR report, the mesh untouched."""

from __future__ import annotations

import bpy
import pytest
from helpers import RecordingOperator, edit_faces, object_mode, open_fixture, uv_layer_bytes

pytestmark = pytest.mark.usefixtures("solver")


def layer_state(mesh):
    active = mesh.uv_layers.active
    return uv_layer_bytes(mesh), [layer.name for layer in mesh.uv_layers], active and active.name


def test_closed_cube_is_refused_and_untouched():
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = open_fixture("closed_cube.blend")
    before = layer_state(ob.data)
    assert len(before[1]) == 2

    edit_faces(ob)
    with pytest.raises(RuntimeError, match="no boundary"):
        bpy.ops.uv.constrained_unwrap()
    assert bpy.context.mode == "EDIT_MESH"
    object_mode()
    assert layer_state(ob.data) == before

    edit_faces(ob)
    op = RecordingOperator()
    assert UV_OT_constrained_unwrap.execute(op, bpy.context) == {"CANCELLED"}
    assert [kind for kind, _ in op.reports] == [{"ERROR"}]
    assert "no boundary" in op.reports[0][1] and "Cube" in op.reports[0][1]
    object_mode()
    assert layer_state(ob.data) == before


def test_empty_selection_is_reported():
    ob = open_fixture("grid.blend")
    before = layer_state(ob.data)
    edit_faces(ob, lambda mesh: [False] * len(mesh.polygons))
    with pytest.raises(RuntimeError, match="No faces selected"):
        bpy.ops.uv.constrained_unwrap()
    object_mode()
    assert layer_state(ob.data) == before

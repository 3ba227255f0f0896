# SPDX-License-Identifier: GPL-2.0-or-later
"""uv.constrained_unwrap on the fixtures, judged from the UV layer it wrote."""

from __future__ import annotations

import ctypes

import bmesh
import bpy
import numpy as np
import pytest
from helpers import (
    RecordingOperator,
    append_object,
    edit_faces,
    island_boxes,
    isometric_distortion,
    length_ratios,
    loop_uvs,
    mesh_arrays,
    object_mode,
    open_fixture,
    polygon_sides,
    shared_edges,
    triangle_uvs,
    uv_layer_bytes,
    uv_islands,
    uv_overlap_fraction,
    symmetric_dirichlet,
    uv_signed_areas,
)

pytestmark = pytest.mark.usefixtures("solver")


def unwrap(**options) -> set[str]:
    result = bpy.ops.uv.constrained_unwrap(**options)
    object_mode()
    return result


def assert_valid_layout(mesh, polygons=None):
    """Finite, inside the unit square, every triangle counter-clockwise."""
    arrays = mesh_arrays(mesh)
    uv = loop_uvs(mesh)
    tris = triangle_uvs(arrays, uv, polygons)
    assert np.isfinite(tris).all()
    assert tris.min() >= 0.0 and tris.max() <= 1.0, (tris.min(), tris.max())
    areas = uv_signed_areas(arrays, uv, polygons)
    assert (areas > 0).all(), f"{int((areas <= 0).sum())} of {len(areas)} triangles flipped"
    return arrays, uv


def test_grid_almost_developable_keeps_lengths():
    ob = open_fixture("grid.blend")
    edit_faces(ob)
    assert unwrap() == {"FINISHED"}
    arrays, uv = assert_valid_layout(ob.data)
    ratios = length_ratios(arrays, uv)
    relative = ratios / np.median(ratios) - 1.0
    # z = 0.15 x^2 + 0.05 y^2 over [-1, 1]^2 is nearly developable.
    assert np.abs(relative).max() < 0.03, np.abs(relative).max()
    assert uv_overlap_fraction(triangle_uvs(arrays, uv)) == 0.0


# Half a float32 ulp below 1: the rounding of one stored UV coordinate.
HALF_ULP = 2.0**-25


def check_cylinder(ob, storage_ulps):
    """The developed cylinder is an exact isometry up to one uniform scale.

    :arg storage_ulps: the allowed length error, in half-ulps of a stored
       coordinate (the layout is exact in float64; only float32 storage and
       Blender's packer round).
    """
    arrays, uv = assert_valid_layout(ob.data)
    sides = polygon_sides(arrays)
    uv_len = np.linalg.norm(uv[sides.loop_a] - uv[sides.loop_b], axis=1)
    xyz_len = np.linalg.norm(
        arrays.positions[sides.vertex_a] - arrays.positions[sides.vertex_b], axis=1
    )
    scale = (uv_len @ xyz_len) / (xyz_len @ xyz_len)
    tolerance = storage_ulps * HALF_ULP
    assert np.abs(uv_len - scale * xyz_len).max() < tolerance

    edges = shared_edges(arrays, uv)
    assert edges.seam.sum() == 8 and len(edges.seam) > 8
    # Non-seam edges: both polygons put each end at the same UV.
    assert edges.gaps[~edges.seam].max() < tolerance
    # The seam is cut: its two sides lie one circumference apart (the
    # developed cylinder is a rectangle as wide as the ring is long).
    z = arrays.positions[:, 2]
    ring = (z[sides.vertex_a] == z.min()) & (z[sides.vertex_b] == z.min())
    circumference = xyz_len[ring].sum()
    assert np.abs(edges.gaps[edges.seam] - scale * circumference).max() < tolerance
    assert uv_overlap_fraction(triangle_uvs(arrays, uv)) == 0.0


def test_cylinder_seam_is_cut_and_lengths_exact():
    ob = open_fixture("cylinder_seam.blend")
    assert len(ob.data.uv_layers) == 0
    edit_faces(ob)
    assert unwrap(pack_islands=False) == {"FINISHED"}
    assert [layer.name for layer in ob.data.uv_layers] == ["UVMap"]
    # A length has two ends of two coordinates each: 4 half-ulps (+ slack).
    check_cylinder(ob, storage_ulps=6)


def test_cylinder_packed_keeps_one_scale():
    ob = open_fixture("cylinder_seam.blend")
    edit_faces(ob)
    assert unwrap(pack_islands=True) == {"FINISHED"}
    # Blender's packer rotates and scales in float32: a few more roundings.
    check_cylinder(ob, storage_ulps=24)


def packed_boxes(ob, islands=None):
    """Each island's box after the packer, as a fraction of the boxes' summed sides."""
    arrays = mesh_arrays(ob.data)
    uv = loop_uvs(ob.data)
    islands = uv_islands(arrays, uv) if islands is None else islands
    boxes = island_boxes(arrays, uv, islands)
    return boxes / boxes.sum(), islands


def test_islands_packed_as_blenders_rotating_packer_packs_them():
    """Before 3.5 the add-on turns the islands as the packer's rotate would and
    packs without rotating: each island gets the box Blender's packer gives it."""
    from constrained_uv import mesh_data

    if not mesh_data.PACKER_TURNS_BY_BOX_FIT:
        pytest.skip("Blender 3.5 and later pack with their own rotation search")
    ob = open_fixture("demo.blend")
    edit_faces(ob)
    assert unwrap(pack_islands=False) == {"FINISHED"}  # rows, islands as solved
    edit_faces(ob)
    assert mesh_data.pack_islands(bpy.context, 0.001, rotate=True)
    object_mode()
    theirs, islands = packed_boxes(ob)
    assert islands.max() + 1 == 100
    edit_faces(ob)
    assert unwrap(pack_islands=True) == {"FINISHED"}
    ours, _ = packed_boxes(ob, islands)
    assert np.abs(ours - theirs).max() < 1e-4 * theirs.max(), np.abs(ours - theirs).max()
    assert (ours[:, 1] >= ours[:, 0] * (1 - 1e-6)).all()  # upright, as the packer leaves them


def test_sphere_cut_pole_to_pole_has_no_flips():
    ob = open_fixture("sphere_seams.blend")
    edit_faces(ob)
    assert unwrap() == {"FINISHED"}
    assert_valid_layout(ob.data)


def test_minimize_distortion_stretches_less_without_flips():
    ob = open_fixture("sphere_seams.blend")
    edit_faces(ob)
    assert unwrap() == {"FINISHED"}
    arrays, uv = assert_valid_layout(ob.data)
    plain = symmetric_dirichlet(arrays, uv), isometric_distortion(arrays, uv)
    edit_faces(ob)
    assert unwrap(minimize_distortion=True) == {"FINISHED"}
    arrays, uv = assert_valid_layout(ob.data)
    refined = symmetric_dirichlet(arrays, uv), isometric_distortion(arrays, uv)
    assert refined[0] < plain[0] - 0.1 * (plain[0] - 4), (refined, plain)
    assert refined[1] < plain[1], (refined, plain)


def test_ngons_every_corner_written():
    ob = open_fixture("ngons.blend")
    edit_faces(ob)
    assert unwrap() == {"FINISHED"}
    arrays, uv = assert_valid_layout(ob.data)
    assert (uv >= 0.0).all()  # no corner kept the fixture's (-1, -1)
    assert uv_overlap_fraction(triangle_uvs(arrays, uv)) == 0.0


def test_only_selected_faces_are_unwrapped():
    ob = open_fixture("grid.blend")

    def left_half(mesh):
        centers = np.empty(3 * len(mesh.polygons))
        mesh.polygons.foreach_get("center", centers)
        return centers.reshape(-1, 3)[:, 0] < 0.0

    selected = np.flatnonzero(left_half(ob.data))
    assert 0 < len(selected) < len(ob.data.polygons)
    arrays = mesh_arrays(ob.data)
    before = loop_uvs(ob.data).astype(np.float32)
    edit_faces(ob, left_half)
    assert unwrap() == {"FINISHED"}

    after = loop_uvs(ob.data).astype(np.float32)
    in_selected = np.zeros(len(after), dtype=bool)
    sides = polygon_sides(arrays, selected)
    in_selected[sides.loop_a] = True
    assert after[~in_selected].tobytes() == before[~in_selected].tobytes()
    assert not np.array_equal(after[in_selected], before[in_selected])
    assert_valid_layout(ob.data, selected)
    ratios = length_ratios(arrays, loop_uvs(ob.data), selected)
    assert np.abs(ratios / np.median(ratios) - 1.0).max() < 0.05


def test_hidden_faces_are_not_unwrapped():
    """All visible faces (the batch's Object Mode unwrap): hidden ones keep their UVs."""
    from constrained_uv import solve

    ob = open_fixture("grid.blend")
    object_mode()
    centers = np.empty(3 * len(ob.data.polygons))
    ob.data.polygons.foreach_get("center", centers)
    hidden = centers.reshape(-1, 3)[:, 0] >= 0.0
    assert 0 < hidden.sum() < len(hidden)
    ob.data.polygons.foreach_set("hide", hidden)
    arrays = mesh_arrays(ob.data)
    before = loop_uvs(ob.data).astype(np.float32)
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False))
    assert outcome.ok, outcome.error

    after = loop_uvs(ob.data).astype(np.float32)
    in_hidden = np.zeros(len(after), dtype=bool)
    in_hidden[polygon_sides(arrays, np.flatnonzero(hidden)).loop_a] = True
    assert after[in_hidden].tobytes() == before[in_hidden].tobytes()
    assert not np.array_equal(after[~in_hidden], before[~in_hidden])
    assert_valid_layout(ob.data, np.flatnonzero(~hidden))


def test_every_object_in_edit_mode_is_unwrapped_into_one_square():
    grid = open_fixture("grid.blend")
    cylinder = append_object("cylinder_seam.blend", "Cylinder")
    edit_faces([grid, cylinder])
    assert len(bpy.context.objects_in_mode) == 2
    assert unwrap() == {"FINISHED"}
    triangles = []
    for ob in (grid, cylinder):
        arrays, uv = assert_valid_layout(ob.data)
        triangles.append(triangle_uvs(arrays, uv))
    # Packed together: no island covers another.
    assert uv_overlap_fraction(np.concatenate(triangles)) == 0.0
    assert {ob.name for ob in bpy.context.view_layer.objects if ob.select_get()} == {
        "Grid",
        "Cylinder",
    }


def test_undo_restores_the_uvs():
    ob = open_fixture("cylinder_seam.blend")
    edit_faces(ob)
    before = uv_layer_bytes(ob.data)
    bpy.ops.ed.undo_push(message="before unwrap")
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    bpy.ops.ed.undo_push(message="after unwrap")
    bpy.ops.ed.undo()
    object_mode()
    assert uv_layer_bytes(ob.data) == before


def test_undoing_an_unwrap_is_an_edit_mode_step(capfd):
    """The unwrap adds no data-block (its mesh copies are ``Object.to_mesh``'s,
    outside ``bpy.data``): with a ``Mesh.copy()`` every unwrap also pushed a
    whole-file ("Global Undo") step, a write of the whole file to memory."""
    ob = open_fixture("cylinder_seam.blend")
    edit_faces(ob)
    bpy.ops.ed.undo_push(message="before")
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    first = uv_layer_bytes_in_edit_mode(ob)
    bpy.ops.ed.undo_push(message="first unwrap")
    assert bpy.ops.uv.constrained_unwrap(uv_map="Second") == {"FINISHED"}
    assert set(uv_layer_bytes_in_edit_mode(ob)) == set(first) | {"Second"}
    bpy.ops.ed.undo_push(message="second unwrap")
    capfd.readouterr()
    bpy.context.window_manager.print_undo_steps()
    ctypes.CDLL(None).fflush(None)  # Blender prints the steps with C's stdio
    steps = [line for line in capfd.readouterr().out.splitlines() if "type=" in line]
    after_before = steps[next(i for i, line in enumerate(steps) if "'before'" in line):]
    assert [line.split("type=")[1].split(",")[0] for line in after_before] == ["'Edit Mesh'"] * 3, steps
    bpy.ops.ed.undo()
    assert bpy.context.mode == "EDIT_MESH"
    assert uv_layer_bytes_in_edit_mode(ob) == first


def uv_layer_bytes_in_edit_mode(ob) -> dict[str, bytes]:
    """``uv_layer_bytes`` of the edit mesh (through a temporary copy)."""
    ob.update_from_editmode()
    try:
        return uv_layer_bytes(ob.to_mesh(preserve_all_data_layers=True))
    finally:
        ob.to_mesh_clear()


def test_operators_inside_the_unwrap_run_as_bpy_ops_runs_them():
    """The unwrap packs (and, while a script holds the edit BMesh, switches
    mode) through ``_bpy.ops.call``, without the view-layer updates of
    ``bpy.ops`` (mesh_data.call_operator): its arguments must fit this
    Blender, or the unwrap falls back to bpy.ops."""
    from constrained_uv import mesh_data

    ob = open_fixture("cylinder_seam.blend")
    edit_faces(ob)
    switch = mesh_data.call_operator_directly
    assert switch("object.mode_set", {"mode": "OBJECT", "toggle": False}) == {"FINISHED"}
    assert bpy.context.mode == "OBJECT"
    assert switch("object.mode_set", {"mode": "EDIT", "toggle": False}) == {"FINISHED"}
    assert bpy.context.mode == "EDIT_MESH"
    object_mode()


class FlippingSolver:
    """The real module, except that one triangle comes back mirrored.

    The flip is not listed in ``flipped_faces``: the add-on must find it in
    the UVs it stores.
    """

    def __init__(self, real, triangle):
        self.real, self.triangle = real, triangle
        self.InputError, self.SolverError = real.InputError, real.SolverError

    def __getattr__(self, name):  # the rest (cut_corners, ...) as the real module's
        return getattr(self.real, name)

    def unwrap(self, *args, **kwargs):
        result = self.real.unwrap(*args, **kwargs)
        uv = np.array(result["uv"])
        p, a, b = uv[self.triangle]
        normal = np.array([a[1] - b[1], b[0] - a[0]]) / np.linalg.norm(b - a)
        uv[self.triangle, 0] = p - 2.0 * np.dot(p - a, normal) * normal
        result["uv"] = uv
        result["flipped_faces"] = np.zeros(0, dtype=np.int32)
        return result


def test_flipped_faces_are_counted_selected_and_warned(solver):
    from constrained_uv import native
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = open_fixture("sphere_seams.blend")
    arrays = mesh_arrays(ob.data)
    triangle = int(np.flatnonzero(arrays.polygon_total[arrays.triangle_polygon] == 3)[0])
    polygon = int(arrays.triangle_polygon[triangle])
    edit_faces(ob)
    native.reset(FlippingSolver(solver, triangle))
    try:
        op = RecordingOperator()
        assert UV_OT_constrained_unwrap.execute(op, bpy.context) == {"FINISHED"}
    finally:
        native.reset()
    assert op.reports == [({"WARNING"}, "Unwrapped 512 faces in 1 islands, 1 flipped")]
    object_mode()
    areas = uv_signed_areas(arrays, loop_uvs(ob.data))
    assert np.flatnonzero(areas <= 0).tolist() == [triangle]
    selected = np.empty(len(ob.data.polygons), dtype=bool)
    ob.data.polygons.foreach_get("select", selected)
    assert np.flatnonzero(selected).tolist() == [polygon]
    # ... and stored for inspection, in a face attribute.
    stored = np.empty(len(ob.data.polygons), dtype=bool)
    ob.data.attributes["cuv_flipped"].data.foreach_get("value", stored)
    assert np.flatnonzero(stored).tolist() == [polygon]

    # A clean unwrap clears the attribute again.
    edit_faces(ob)
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    object_mode()
    ob.data.attributes["cuv_flipped"].data.foreach_get("value", stored)
    assert not stored.any()


class UnmetSolver:
    """The real module, except that it reports the first constraint as missed."""

    def __init__(self, real):
        self.real = real
        self.InputError, self.SolverError = real.InputError, real.SolverError

    def __getattr__(self, name):  # the rest (cut_corners, ...) as the real module's
        return getattr(self.real, name)

    def unwrap(self, *args, **kwargs):
        result = self.real.unwrap(*args, **kwargs)
        result["constraints"][0] = {"type": "line", "residual": 0.0042, "satisfied": False}
        return result


def test_unmet_constraints_are_named_in_the_report(solver):
    from constrained_uv import native
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = open_fixture("sharp_open.blend")
    edit_faces(ob)
    native.reset(UnmetSolver(solver))
    try:
        op = RecordingOperator()
        assert UV_OT_constrained_unwrap.execute(op, bpy.context) == {"FINISHED"}
    finally:
        native.reset()
    assert op.reports == [
        (
            {"WARNING"},
            "Sheet: sharp chain through vertices 51..67 (line) not met (residual 0.0042)",
        ),
        ({"WARNING"}, "Unwrapped 192 faces in 1 islands, 0 flipped; 1 of 2 constraints met"),
    ]


def test_constraints_met_are_counted_in_the_info_report():
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = open_fixture("sharp_hole.blend")
    edit_faces(ob)
    op = RecordingOperator()
    assert UV_OT_constrained_unwrap.execute(op, bpy.context) == {"FINISHED"}
    assert op.reports == [
        ({"INFO"}, "Unwrapped 192 faces in 1 islands, 0 flipped; 2 of 2 constraints met")
    ]


def test_named_uv_map_is_created_and_others_untouched():
    ob = open_fixture("grid.blend")
    before = uv_layer_bytes(ob.data)
    edit_faces(ob)
    assert unwrap(uv_map="Constrained") == {"FINISHED"}
    after = uv_layer_bytes(ob.data)
    assert after["UVMap"] == before["UVMap"]
    assert set(after) == {"UVMap", "Constrained"}
    assert ob.data.uv_layers.active.name == "UVMap"
    assert np.isfinite(loop_uvs(ob.data, "Constrained")).all()


@pytest.mark.parametrize("script_holds_bmesh", [False, True])
def test_edit_mode_state_comes_back_with_the_uvs(script_holds_bmesh):
    """What was edited but not yet left, the select mode, the active face and
    the hidden faces stay, whether the unwrap loads its written copy into
    Edit Mode or (a script holding the edit BMesh) leaves it and comes back."""
    ob = open_fixture("cylinder_seam.blend")
    edit_faces(ob)
    bm = bmesh.from_edit_mesh(ob.data)
    bm.verts.ensure_lookup_table()
    bm.faces.ensure_lookup_table()
    moved = bm.verts[0].co.copy()
    moved.z += 0.25
    bm.verts[0].co = moved
    bm.faces[-1].hide_set(True)
    bm.faces.active = bm.faces[2]
    bmesh.update_edit_mesh(ob.data)
    if not script_holds_bmesh:
        del bm
    edges_mode = (False, True, False)
    bpy.context.scene.tool_settings.mesh_select_mode = edges_mode
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}

    bm = bmesh.from_edit_mesh(ob.data)
    bm.verts.ensure_lookup_table()
    bm.faces.ensure_lookup_table()
    assert bpy.context.mode == "EDIT_MESH"
    assert tuple(bpy.context.scene.tool_settings.mesh_select_mode) == edges_mode
    assert bm.select_mode == {"EDGE"}
    assert (bm.verts[0].co - moved).length == 0.0
    assert bm.faces[-1].hide
    assert bm.faces.active is not None and bm.faces.active.index == 2
    del bm
    object_mode()
    assert ob.data.vertices[0].co.z == pytest.approx(moved.z)
    assert_valid_layout(ob.data, np.arange(len(ob.data.polygons) - 1))


@pytest.mark.parametrize("script_holds_bmesh", [False, True])
@pytest.mark.parametrize("editing_key", [0, 1])
def test_shape_keys_and_the_edited_key_are_kept(editing_key, script_holds_bmesh):
    ob = open_fixture("cylinder_seam.blend")
    object_mode()
    ob.shape_key_add(name="Basis")
    raised = ob.shape_key_add(name="Raised")
    lift = np.zeros((len(ob.data.vertices), 3), dtype=np.float32)
    lift[:, 2] = 1.0
    raised.data.foreach_set("co", (mesh_arrays(ob.data).positions + lift).ravel())
    ob.active_shape_key_index = editing_key
    edit_faces(ob)
    bm = bmesh.from_edit_mesh(ob.data)
    bm.verts.ensure_lookup_table()
    bm.verts[0].co.x += 0.5  # an edit of the key being edited, not yet left
    bmesh.update_edit_mesh(ob.data)
    shown = np.array([v.co for v in bm.verts])
    if not script_holds_bmesh:
        del bm
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    # Edit Mode still shows the key being edited.
    bm = bmesh.from_edit_mesh(ob.data)
    np.testing.assert_array_equal(np.array([v.co for v in bm.verts]), shown)
    del bm
    object_mode()

    keys = ob.data.shape_keys.key_blocks
    assert [k.name for k in keys] == ["Basis", "Raised"]
    assert ob.active_shape_key_index == editing_key
    basis = np.array([k.co for k in keys["Basis"].data])
    top = np.array([k.co for k in keys["Raised"].data])
    np.testing.assert_allclose(top[1:, 2] - basis[1:, 2], 1.0, atol=1e-6)
    # Editing the basis moves the keys relative to it too; editing "Raised" only it.
    assert top[0, 0] - basis[0, 0] == pytest.approx(0.0 if editing_key == 0 else 0.5, abs=1e-6)
    assert_valid_layout(ob.data)


def test_the_unwrap_leaves_edit_mode_only_for_a_held_edit_bmesh_or_a_large_mesh(monkeypatch):
    """Loading the written copy clears the edit BMesh, which on 3.4 crashed
    Blender later when a script held its Python object; and above
    ``MAX_FACES_KEPT_IN_EDIT_MODE`` faces the BMesh kept through the solve
    costs more memory than the switch costs time (mesh_data.edit_mesh_copies)."""
    from constrained_uv import mesh_data

    calls = []
    real = mesh_data.call_operator
    monkeypatch.setattr(mesh_data, "call_operator", lambda idname, **kw: calls.append(idname) or real(idname, **kw))
    ob = open_fixture("cylinder_seam.blend")
    edit_faces(ob)
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    assert "object.mode_set" not in calls

    held = bmesh.from_edit_mesh(ob.data)
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    assert calls.count("object.mode_set") == 2
    with pytest.raises(ReferenceError):  # retired by the mode switch, as Blender does
        held.verts
    del held
    assert bpy.context.mode == "EDIT_MESH"

    # Large meshes leave Edit Mode too: the edit BMesh would stay through the solve.
    monkeypatch.setattr(mesh_data, "MAX_FACES_KEPT_IN_EDIT_MODE", len(ob.data.polygons) - 1)
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    assert calls.count("object.mode_set") == 4
    object_mode()
    assert_valid_layout(ob.data)


def test_mesh_copies_of_an_object_out_of_edit_mode_are_its_own_mesh():
    """A modal unwrap writes through ``edit_mesh_copies`` after its solve, when
    the object may have left Edit Mode: then it writes the mesh itself."""
    from constrained_uv import mesh_data

    ob = open_fixture("grid.blend")
    object_mode()
    with mesh_data.edit_mesh_copies(bpy.context, [ob]) as meshes:
        assert meshes == {ob: ob.data}
    assert bpy.context.mode == "OBJECT"


def test_a_mesh_full_of_uv_maps_gets_a_clear_error_and_keeps_its_uvs():
    ob = open_fixture("grid.blend")
    while len(ob.data.uv_layers) < 8:
        ob.data.uv_layers.new(name=f"Map{len(ob.data.uv_layers)}")
    before = uv_layer_bytes(ob.data)
    edit_faces(ob)
    with pytest.raises(RuntimeError, match=r"cannot add the UV map 'Constrained': the mesh has 8"):
        bpy.ops.uv.constrained_unwrap(uv_map="Constrained")
    assert bpy.context.mode == "EDIT_MESH"
    object_mode()
    assert uv_layer_bytes(ob.data) == before

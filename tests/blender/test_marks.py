# SPDX-License-Identifier: GPL-2.0-or-later
"""The mark operators, angle constraints, Align to U/V and the sidebar's tag
list, judged from the attributes they store and the UVs the unwrap writes."""

from __future__ import annotations

import os
import tempfile

import bpy
import numpy as np
import pytest
from helpers import (
    RecordingOperator,
    circle_residual,
    direction_degrees,
    edge_attribute,
    edit_faces,
    line_residual,
    loop_uvs,
    mesh_arrays,
    object_mode,
    open_fixture,
    path_pairs,
    plane_projection,
    select_edges,
    similarity_residual,
    uv_layer_bytes,
    uv_signed_areas,
    vertex_uvs,
)
from test_constraints import FREE, SHEET_COLUMN, SHEET_ROW, TOLERANCE, region_ratios

pytestmark = pytest.mark.usefixtures("solver")

UNTAGGED_ROW = [10 * 17 + i for i in range(2, 10)]  # sharp_open.blend, row j = 10
WASHER_OUTER = list(range(192, 224))  # sharp_hole.blend, ring 6 (outer boundary)
WASHER_RING = list(range(96, 128))


def unwrap(ob, **options):
    edit_faces(ob)
    result = bpy.ops.uv.constrained_unwrap(**options)
    object_mode()
    assert result == {"FINISHED"}
    arrays = mesh_arrays(ob.data)
    uv = loop_uvs(ob.data)
    assert (uv_signed_areas(arrays, uv) > 0).all()
    return arrays, uv


def edge_indices(mesh, pairs):
    wanted = {tuple(sorted(p)) for p in pairs}
    return [e.index for e in mesh.edges if tuple(sorted(e.vertices)) in wanted]


def mark(ob, pairs, operator, **options):
    select_edges(ob, pairs)
    assert operator(**options) == {"FINISHED"}
    object_mode()
    values = edge_attribute(ob.data, "cuv_constraint")
    return values[edge_indices(ob.data, pairs)]


def test_mark_line_straightens_an_untagged_chain():
    ob = open_fixture("sharp_open.blend")
    arrays, uv = unwrap(ob)
    assert line_residual(vertex_uvs(arrays, uv, UNTAGGED_ROW)) > FREE
    assert (mark(ob, path_pairs(UNTAGGED_ROW), bpy.ops.mesh.cuv_mark_line) == 1).all()
    arrays, uv = unwrap(ob)
    assert line_residual(vertex_uvs(arrays, uv, UNTAGGED_ROW)) < TOLERANCE
    assert line_residual(vertex_uvs(arrays, uv, SHEET_ROW)) < TOLERANCE  # sharp still a line


def test_mark_line_u_and_v_fix_the_directions():
    ob = open_fixture("sharp_open.blend")
    assert (mark(ob, path_pairs(SHEET_COLUMN), bpy.ops.mesh.cuv_mark_line, axis="U") == 2).all()
    assert (mark(ob, path_pairs(SHEET_ROW), bpy.ops.mesh.cuv_mark_line, axis="V") == 3).all()
    arrays, uv = unwrap(ob)  # packs without rotating
    column, row = vertex_uvs(arrays, uv, SHEET_COLUMN), vertex_uvs(arrays, uv, SHEET_ROW)
    assert line_residual(column) < TOLERANCE and line_residual(row) < TOLERANCE
    assert abs(np.sin(np.radians(direction_degrees(column)))) < TOLERANCE
    assert abs(np.cos(np.radians(direction_degrees(row)))) < TOLERANCE


def test_align_lines_to_axes():
    ob = open_fixture("sharp_open.blend")
    arrays, uv = unwrap(ob)
    tilt = [
        np.sin(np.radians(2 * direction_degrees(vertex_uvs(arrays, uv, c))))
        for c in (SHEET_ROW, SHEET_COLUMN)
    ]
    assert max(abs(t) for t in tilt) > 1e-3  # not aligned by chance
    arrays, uv = unwrap(ob, align_to_axes=True)
    for chain in (SHEET_ROW, SHEET_COLUMN):
        points = vertex_uvs(arrays, uv, chain)
        assert line_residual(points) < TOLERANCE
        # along U or along V: the doubled angle is a multiple of 180 degrees
        assert abs(np.sin(np.radians(2 * direction_degrees(points)))) < 2 * TOLERANCE


def test_mark_circle_rounds_the_outer_boundary():
    ob = open_fixture("sharp_hole.blend")
    arrays, uv = unwrap(ob)
    assert circle_residual(vertex_uvs(arrays, uv, WASHER_OUTER)) > FREE
    pairs = path_pairs(WASHER_OUTER + WASHER_OUTER[:1])
    assert (mark(ob, pairs, bpy.ops.mesh.cuv_mark_circle) == 4).all()
    arrays, uv = unwrap(ob)
    assert circle_residual(vertex_uvs(arrays, uv, WASHER_OUTER)) < TOLERANCE


def test_mark_keep_shape_keeps_the_chains_shape():
    ob = open_fixture("sharp_open.blend")

    def shape_residual(arrays, uv):
        points = vertex_uvs(arrays, uv, UNTAGGED_ROW)
        reference = plane_projection(arrays.positions[UNTAGGED_ROW])
        return min(similarity_residual(r, points) for r in (reference, reference * (1, -1)))

    arrays, uv = unwrap(ob)
    assert shape_residual(arrays, uv) > FREE
    assert (mark(ob, path_pairs(UNTAGGED_ROW), bpy.ops.mesh.cuv_mark_shape) == 5).all()
    arrays, uv = unwrap(ob)
    assert shape_residual(arrays, uv) < TOLERANCE


def test_clear_constraint_frees_a_sharp_chain_and_reset_restores_the_default():
    ob = open_fixture("sharp_open.blend")
    assert (mark(ob, path_pairs(SHEET_ROW), bpy.ops.mesh.cuv_clear_constraint) == 6).all()
    arrays, uv = unwrap(ob)
    assert line_residual(vertex_uvs(arrays, uv, SHEET_ROW)) > FREE
    assert line_residual(vertex_uvs(arrays, uv, SHEET_COLUMN)) < TOLERANCE
    assert (
        mark(ob, path_pairs(SHEET_ROW), bpy.ops.mesh.cuv_clear_constraint, reset=True) == 0
    ).all()
    arrays, uv = unwrap(ob)
    assert line_residual(vertex_uvs(arrays, uv, SHEET_ROW)) < TOLERANCE


def test_mark_and_clear_keep_shape_region():
    ob = open_fixture("face_map.blend")
    centers = np.empty(3 * len(ob.data.polygons))
    ob.data.polygons.foreach_get("center", centers)
    centers = centers.reshape(-1, 3)
    patch = np.flatnonzero((centers[:, 1] > 0.3) & (np.abs(centers[:, 0]) < 0.5))
    roof = np.flatnonzero((centers[:, 1] < -0.2) & (np.abs(centers[:, 0]) < 0.8))

    def select(polygons):
        return lambda mesh: np.isin(np.arange(len(mesh.polygons)), polygons)

    edit_faces(ob, select(roof))
    assert bpy.ops.mesh.cuv_mark_region() == {"FINISHED"}
    object_mode()
    regions = edge_attribute(ob.data, "cuv_region")
    assert (regions[roof] == 1).all() and (np.delete(regions, roof) == 0).all()
    arrays, uv = unwrap(ob, face_groups=False)
    assert region_ratios(arrays, uv, roof) < TOLERANCE

    # Clear on the roof overrides its face group: the roof is free again.
    edit_faces(ob, select(roof))
    assert bpy.ops.mesh.cuv_clear_region() == {"FINISHED"}
    arrays, uv = unwrap(ob)
    assert region_ratios(arrays, uv, roof) > FREE
    del patch


def add_angle(ob, kind, degrees=45.0):
    select_edges(ob, [SHEET_ROW[4:6], SHEET_COLUMN[2:4]])
    assert bpy.ops.mesh.cuv_add_angle(kind=kind, degrees=degrees) == {"FINISHED"}
    object_mode()


def line_angle(arrays, uv):
    """Angle between the two sheet lines in UV, 0..90 degrees (lines have no direction)."""
    d1 = np.diff(vertex_uvs(arrays, uv, SHEET_ROW)[[0, -1]], axis=0)[0]
    d2 = np.diff(vertex_uvs(arrays, uv, SHEET_COLUMN)[[0, -1]], axis=0)[0]
    cos = abs(d1 @ d2) / np.linalg.norm(d1) / np.linalg.norm(d2)
    return float(np.degrees(np.arccos(min(cos, 1.0))))


def test_angle_between_chains_is_stored_with_the_mesh_and_enforced():
    ob = open_fixture("sharp_open.blend")
    arrays, uv = unwrap(ob)
    assert abs(line_angle(arrays, uv) - 75.0) > 1.0
    add_angle(ob, "ANGLE", 75.0)
    stored = ob.data.cuv_angles
    assert len(stored) == 1 and stored[0].kind == "ANGLE" and stored[0].degrees == 75.0
    assert {tuple(stored[0].edge_a), tuple(stored[0].edge_b)} == {
        tuple(SHEET_ROW[:2]),
        tuple(SHEET_COLUMN[:2]),
    }
    arrays, uv = unwrap(ob)
    assert abs(line_angle(arrays, uv) - 75.0) < 1e-4

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "angle.blend")
        bpy.ops.wm.save_as_mainfile(filepath=path, copy=True)
        ob = open_fixture_path(path)
        assert len(ob.data.cuv_angles) == 1
        arrays, uv = unwrap(ob, pack_islands=False)
        assert abs(line_angle(arrays, uv) - 75.0) < 1e-4
        arrays, uv = unwrap(ob, use_angles=False)
        assert abs(line_angle(arrays, uv) - 75.0) > 1.0


def open_fixture_path(path):
    bpy.ops.wm.open_mainfile(filepath=path, load_ui=False)
    return bpy.data.objects["Sheet"]


def test_perpendicular_angle():
    ob = open_fixture("sharp_open.blend")
    add_angle(ob, "PERPENDICULAR")
    arrays, uv = unwrap(ob)
    assert abs(line_angle(arrays, uv) - 90.0) < 1e-4


def test_parallel_between_two_chains_of_a_t_runs_one_on_from_the_other():
    """A sharp row and a sharp stem up from its middle: three chains at the
    branch. Parallel between the stem and the right arm, whose first edges
    may both leave the branch vertex at 90 degrees in the first solve: 0
    and 180 are as near, and 0 folds the quarter between them."""
    ob = open_fixture("sharp_open.blend")
    side = 17  # sharp_open.blend: a sheet of 17 x 13 vertices
    row = [5 * side + i for i in range(3, 14)]
    stem = [j * side + 8 for j in range(5, 11)]
    right = row[5:]
    for e in ob.data.edges:
        a, b = e.vertices
        e.use_edge_sharp = any({a, b} <= set(c) and abs(a - b) in (1, side) for c in (row, stem))
    select_edges(ob, [stem[2:4], right[2:4]])
    assert bpy.ops.mesh.cuv_add_angle(kind="PARALLEL") == {"FINISHED"}
    object_mode()
    arrays, uv = unwrap(ob)  # no face flipped
    d1 = np.diff(vertex_uvs(arrays, uv, stem)[[0, -1]], axis=0)[0]
    d2 = np.diff(vertex_uvs(arrays, uv, right)[[0, -1]], axis=0)[0]
    assert abs(d1 @ d2 / np.linalg.norm(d1) / np.linalg.norm(d2) + 1) < 1e-9  # away from the branch: opposite
    for chain in (row[:6], right, stem):
        assert line_residual(vertex_uvs(arrays, uv, chain)) < TOLERANCE


def test_conflicting_angles_are_named_selected_and_leave_the_uvs():
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = open_fixture("sharp_open.blend")
    add_angle(ob, "PERPENDICULAR")
    add_angle(ob, "ANGLE", 60.0)
    before = uv_layer_bytes(ob.data)
    edit_faces(ob)
    op = RecordingOperator()
    assert UV_OT_constrained_unwrap.execute(op, bpy.context) == {"CANCELLED"}
    errors = [text for kind, text in op.reports if kind == {"ERROR"}]
    assert len(errors) == 1, op.reports
    assert "angle constraint 0 (perpendicular" in errors[0]
    assert "angle constraint 1 (angle, 60 degrees" in errors[0]
    assert errors[0].startswith("Sheet: ")
    object_mode()
    assert uv_layer_bytes(ob.data) == before
    selected = np.empty(len(ob.data.edges), dtype=bool)
    ob.data.edges.foreach_get("select", selected)
    assert set(np.flatnonzero(selected)) == set(
        edge_indices(ob.data, [SHEET_ROW[:2], SHEET_COLUMN[:2]])
    )


def test_marked_line_on_a_closed_loop_is_refused_with_its_edges_selected():
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = open_fixture("sharp_hole.blend")
    pairs = path_pairs(WASHER_RING + WASHER_RING[:1])
    mark(ob, pairs, bpy.ops.mesh.cuv_mark_line)
    before = uv_layer_bytes(ob.data)
    edit_faces(ob)
    op = RecordingOperator()
    assert UV_OT_constrained_unwrap.execute(op, bpy.context) == {"CANCELLED"}
    assert op.reports[-1] == (
        {"ERROR"},
        "Washer: marked line loop of 32 edges through vertex 96 (line) is a closed loop: "
        "a straight line needs two ends",
    )
    object_mode()
    assert uv_layer_bytes(ob.data) == before
    selected = np.empty(len(ob.data.edges), dtype=bool)
    ob.data.edges.foreach_get("select", selected)
    assert set(np.flatnonzero(selected)) == set(edge_indices(ob.data, pairs))


def test_sidebar_lists_tags_and_changes_a_chain_type():
    ob = open_fixture("sharp_open.blend")
    add_angle(ob, "PERPENDICULAR")
    edit_faces(ob)
    assert bpy.ops.mesh.cuv_refresh_tags() == {"FINISHED"}
    items = bpy.context.window_manager.cuv_tags
    rows = [(i.kind, i.label, i.type, i.count) for i in items]
    assert rows == [
        ("CHAIN", "sharp chain through vertices 51..67", "Line (sharp)", 16),
        ("CHAIN", "sharp chain through vertices 113..215", "Line (sharp)", 6),
        (
            "ANGLE",
            "angle constraint 0: edges "
            + " and ".join(
                str(e)
                for e in edge_indices(ob.data, [SHEET_ROW[:2]])
                + edge_indices(ob.data, [SHEET_COLUMN[:2]])
            ),
            "Perpendicular 90°",
            2,
        ),
    ]
    assert bpy.ops.mesh.cuv_select_tag(item=1) == {"FINISHED"}
    assert bpy.ops.mesh.cuv_set_chain_type(item=1, type="LINE_U") == {"FINISHED"}
    assert [i.type for i in bpy.context.window_manager.cuv_tags][:2] == ["Line (sharp)", "Line U"]
    object_mode()
    values = edge_attribute(ob.data, "cuv_constraint")
    column_edges = edge_indices(ob.data, path_pairs(SHEET_COLUMN))
    assert (values[column_edges] == 2).all()
    selected = np.empty(len(ob.data.edges), dtype=bool)
    ob.data.edges.foreach_get("select", selected)
    assert set(np.flatnonzero(selected)) == set(column_edges)
    edit_faces(ob)
    assert bpy.ops.mesh.cuv_remove_angle(object_name="Sheet", index=0) == {"FINISHED"}
    assert len(ob.data.cuv_angles) == 0


def test_undo_restores_the_marks():
    ob = open_fixture("sharp_open.blend")
    select_edges(ob, path_pairs(UNTAGGED_ROW))
    bpy.ops.ed.undo_push(message="before mark")
    assert bpy.ops.mesh.cuv_mark_line() == {"FINISHED"}
    bpy.ops.ed.undo_push(message="after mark")
    bpy.ops.ed.undo()
    object_mode()
    attribute = ob.data.attributes.get("cuv_constraint")
    assert attribute is None or not edge_attribute(ob.data, "cuv_constraint").any()

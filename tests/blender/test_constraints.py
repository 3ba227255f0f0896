# SPDX-License-Identifier: GPL-2.0-or-later
"""The default tag mapping, judged from the UV layer: every constraint is
re-measured on the stored (float32) UVs, never taken from the solver's report.

Each test also unwraps with the tag switched off, to show the constraint is
what makes the difference (the free unwrap misses it by far more).
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest
from helpers import (
    append_object,
    circle_residual,
    edit_faces,
    loop_uvs,
    mesh_arrays,
    object_mode,
    open_fixture,
    plane_projection,
    similarity_residual,
    triangle_uvs,
    uv_overlap_fraction,
    uv_signed_areas,
    vertex_uvs,
    line_residual,
)

pytestmark = pytest.mark.usefixtures("solver")

TOLERANCE = 1e-6  # float32 storage of UVs in 0..1
FREE = 1e-4  # what an unconstrained unwrap misses by, at least

SHEET_ROW = [3 * 17 + i for i in range(17)]  # sharp_open.blend: row j = 3
SHEET_COLUMN = [j * 17 + 11 for j in range(6, 13)]  # column i = 11 from j = 6
WASHER_HOLE = list(range(32))  # sharp_hole.blend: ring 0, the hole
WASHER_RING = list(range(96, 128))  # ring 3


def unwrap_all(ob, **options):
    edit_faces(ob)
    result = bpy.ops.uv.constrained_unwrap(**options)
    object_mode()
    assert result == {"FINISHED"}
    arrays = mesh_arrays(ob.data)
    uv = loop_uvs(ob.data)
    areas = uv_signed_areas(arrays, uv)
    assert (areas > 0).all(), f"{int((areas <= 0).sum())} flipped"
    return arrays, uv


def test_sharp_open_chains_become_straight_lines():
    ob = open_fixture("sharp_open.blend")
    arrays, uv = unwrap_all(ob)
    for chain in (SHEET_ROW, SHEET_COLUMN):
        assert line_residual(vertex_uvs(arrays, uv, chain)) < TOLERANCE
    arrays, uv = unwrap_all(ob, sharp_edges="IGNORE")
    assert line_residual(vertex_uvs(arrays, uv, SHEET_ROW)) > FREE


def test_sharp_loops_become_circles_hole_and_interior():
    ob = open_fixture("sharp_hole.blend")
    arrays, uv = unwrap_all(ob)
    for loop in (WASHER_HOLE, WASHER_RING):
        assert circle_residual(vertex_uvs(arrays, uv, loop)) < TOLERANCE
    arrays, uv = unwrap_all(ob, sharp_edges="IGNORE")
    assert circle_residual(vertex_uvs(arrays, uv, WASHER_HOLE)) > FREE


def shape_residual(arrays, uv, chain):
    """How far the chain's UVs are from a similar copy of its 3D shape (projected
    on its best-fit plane; either orientation of that plane)."""
    points = vertex_uvs(arrays, uv, chain)
    reference = plane_projection(arrays.positions[list(chain)])
    return min(similarity_residual(r, points) for r in (reference, reference * (1, -1)))


def test_sharp_as_keep_shape_keeps_the_loops_shape():
    ob = open_fixture("sharp_hole.blend")
    arrays, uv = unwrap_all(ob, sharp_edges="SHAPE")
    for loop in (WASHER_HOLE, WASHER_RING):
        assert shape_residual(arrays, uv, loop) < TOLERANCE


def region_ratios(arrays, uv, polygons):
    """How far the polygons are from a scaled copy of their 3D shape: the largest
    miss of a triangle side's UV length from one common scale times its 3D
    length, relative to the region's size in UV."""
    keep = np.isin(arrays.triangle_polygon, polygons)
    loops = arrays.triangle_loops[keep]
    vertex = arrays.loop_vertex[loops]
    ratios = []
    for k in range(3):
        a, b = k, (k + 1) % 3
        uv_len = np.linalg.norm(uv[loops[:, a]] - uv[loops[:, b]], axis=1)
        xyz = np.linalg.norm(
            arrays.positions[vertex[:, a]] - arrays.positions[vertex[:, b]], axis=1
        )
        ratios.append((uv_len, xyz))
    uv_len = np.concatenate([r[0] for r in ratios])
    xyz = np.concatenate([r[1] for r in ratios])
    scale = (uv_len @ xyz) / (xyz @ xyz)
    points = uv[loops.reshape(-1)]
    size = np.ptp(points, axis=0).max()
    return float(np.abs(uv_len - scale * xyz).max() / size)


def face_group_polygons(ob, name):
    from constrained_uv import mesh_data

    groups = {g.label.split("'")[1]: g.polygons for g in mesh_data.read_face_groups(ob)}
    return groups[name]


def test_face_group_becomes_a_region_that_keeps_its_shape():
    ob = open_fixture("face_map.blend")
    roof = face_group_polygons(ob, "Roof")
    assert 0 < len(roof) < len(ob.data.polygons)
    arrays, uv = unwrap_all(ob)
    assert region_ratios(arrays, uv, roof) < TOLERANCE
    arrays, uv = unwrap_all(ob, face_groups=False)
    assert region_ratios(arrays, uv, roof) > FREE


def test_ngons_and_quads_circle_and_ngon_region():
    ob = open_fixture("ngon_tags.blend")
    center = face_group_polygons(ob, "Center")
    assert ob.data.polygons[int(center[0])].loop_total == 12
    arrays, uv = unwrap_all(ob)
    assert circle_residual(vertex_uvs(arrays, uv, range(12, 24))) < TOLERANCE
    assert region_ratios(arrays, uv, center) < TOLERANCE
    # The 12-gon itself is a regular polygon in UV: its corners on a circle too.
    assert circle_residual(vertex_uvs(arrays, uv, range(12))) < TOLERANCE
    assert uv_overlap_fraction(triangle_uvs(arrays, uv)) == 0.0


def snapshot_and_cut(ob):
    """The add-on's read of ``ob`` (every face) and its cut along the seams."""
    from constrained_uv import cut, mesh_data, native

    snapshot = mesh_data.read_mesh(ob, only_selected=False)
    cutting = cut.cut_along_seams(
        snapshot.tri_vertices,
        len(snapshot.positions),
        snapshot.edge_vertices[snapshot.edge_seam],
        native.load().cut_corners,
        native.load().split_chains,
    )
    return snapshot, cutting


def test_sharp_loops_cut_open_by_a_seam_become_lines():
    from constrained_uv import tags

    ob = open_fixture("cylinder_rings.blend")
    snapshot, cutting = snapshot_and_cut(ob)
    built = tags.build(snapshot, cutting, tags.TagOptions())
    assert [c["type"] for c in built.constraints] == ["line"] * 3
    assert all("cut open by a seam" in o.label for o in built.origins)

    arrays, uv = unwrap_all(ob)
    for first in (0, 128, 256):
        loops = np.flatnonzero(np.isin(arrays.loop_vertex, range(first, first + 32)))
        assert line_residual(uv[loops]) < TOLERANCE


def test_chains_split_at_branches_and_at_class_changes():
    from constrained_uv import cut

    # a T (0-1-2-3 with 1-4), a square loop 5-6-7-8, and a path 9-10-11
    # whose second edge is of another class
    pairs = [(0, 1), (1, 2), (2, 3), (1, 4), (5, 6), (6, 7), (7, 8), (8, 5), (9, 10), (10, 11)]
    kinds = [1, 1, 1, 1, 1, 1, 1, 1, 1, 2]
    chains = cut.split_chains(np.array(pairs), np.array(kinds))
    got = sorted((tuple(c.nodes), tuple(c.edges), c.closed, c.kind) for c in chains)
    assert got == sorted(
        [
            ((0, 1), (0,), False, 1),
            ((1, 2, 3), (1, 2), False, 1),
            ((1, 4), (3,), False, 1),
            ((5, 6, 7, 8), (4, 5, 6, 7), True, 1),
            ((9, 10), (8,), False, 1),
            ((10, 11), (9,), False, 2),
        ]
    )


def test_the_native_walk_splits_chains_as_the_one_in_python():
    # random multigraphs (loops of one edge, repeated edges, branches, class
    # changes), split in groups: cuv_native.split_chains, which the add-on
    # walks with, against cut.split_chains
    from constrained_uv import cut, native

    walk = native.load().split_chains
    rng = np.random.default_rng(7)
    for trial in range(60):
        n, k = int(rng.integers(2, 30)), int(rng.integers(1, 80))
        pairs, kinds = rng.integers(0, n, size=(k, 2)), rng.integers(0, 3, size=k)
        bounds = np.unique(np.r_[0, rng.integers(0, k + 1, size=3), k])
        as_python = cut.split_chain_groups(pairs, bounds, kinds)
        as_native = cut.split_chain_groups(pairs, bounds, kinds, walk)
        assert [[(c.nodes, c.edges, c.closed, c.kind) for c in g] for g in as_native] == [
            [(c.nodes, c.edges, c.closed, c.kind) for c in g] for g in as_python
        ], trial


def test_chain_sides_of_many_chains_are_each_chains_own():
    from constrained_uv import cut, tags

    snapshot, cutting = snapshot_and_cut(open_fixture("cylinder_rings.blend"))
    chains = [snapshot.edge_vertices[c.edges] for c in tags.blender_chains(snapshot, tags.TagOptions())]
    assert len(chains) >= 3
    together = cut.chain_sides_of(cutting, chains)
    for vertex_pairs, sides in zip(chains, together):
        # each chain alone: its copy edges, split into sides
        pairs, owners = cutting.copy_edges_of(cut.edge_keys(vertex_pairs, cutting.n_vertices))
        alone = cut.split_chains(pairs)
        assert [s.nodes for s in sides] == [s.nodes for s in alone]
        assert [s.edges for s in sides] == [[int(owners[e]) for e in s.edges] for s in alone]
        assert [s.closed for s in sides] == [s.closed for s in alone]


def pinned_loops(mesh):
    from constrained_uv import mesh_data

    pins = mesh_data.read_loop_pins(mesh, mesh.uv_layers.active)
    return np.flatnonzero(pins)


def test_pins_stay_where_they_are():
    ob = open_fixture("pins.blend")
    loops = pinned_loops(ob.data)
    assert len(loops) == 1 + 1 + 2  # two corners, one vertex on the top side
    before = loop_uvs(ob.data)
    arrays, uv = unwrap_all(ob)  # packing must leave the pinned island alone
    assert np.abs(uv[loops] - before[loops]).max() < TOLERANCE
    assert np.abs(uv - before).max() > 1e-3  # the rest did move


def test_moved_pins_are_reproduced_and_ignored_without_use_pins():
    from constrained_uv import mesh_data

    ob = open_fixture("pins.blend")
    loops = pinned_loops(ob.data)
    layer = ob.data.uv_layers.active
    moved = loop_uvs(ob.data)
    moved[np.flatnonzero(mesh_arrays(ob.data).loop_vertex == 115)] += (0.05, 0.03)
    layer.data.foreach_set("uv", moved.astype(np.float32).reshape(-1))
    arrays, uv = unwrap_all(ob)
    assert np.abs(uv[loops] - moved[loops]).max() < TOLERANCE
    assert len(mesh_data.read_loop_pins(ob.data, ob.data.uv_layers.active).nonzero()[0]) == 4

    arrays, uv = unwrap_all(ob, use_pins=False)
    assert np.abs(uv[loops] - moved[loops]).max() > 1e-3


def test_pins_spread_apart_scale_the_whole_island():
    """Two pins or more fix the island's scale as well as its turn, as in
    Blender's own unwrap: pinned UVs spread twice as far about their centre
    give the same island twice the size, not one stretched between them."""
    ob = open_fixture("pins.blend")
    loops = pinned_loops(ob.data)
    _, first = unwrap_all(ob)
    centre = first[loops].mean(axis=0)
    spread = first.copy()
    spread[loops] = centre + 2 * (first[loops] - centre)
    ob.data.uv_layers.active.data.foreach_set("uv", spread.astype(np.float32).reshape(-1))
    arrays, uv = unwrap_all(ob)
    assert np.abs(uv[loops] - spread[loops]).max() < 2 * TOLERANCE
    assert np.abs(uv - (centre + 2 * (first - centre))).max() < 4 * TOLERANCE


def test_pinned_uvs_at_both_ends_of_a_sharp_line_and_one_more_hold():
    """The two pinned corners of pins.blend end its bottom side; marked
    sharp, that side is a line, whose direction the two pins fix. The turn
    taken from a fit to all three pins missed it a little, and the operator
    refused the mesh: "sharp chain through vertices 0..10 (line) cannot all
    hold in the plane (their edges miss by 0.000190 of the island's size)"."""
    ob = open_fixture("pins.blend")
    loops = pinned_loops(ob.data)
    co = np.array([v.co[:] for v in ob.data.vertices])
    bottom = np.flatnonzero(np.abs(co[:, 1] - co[:, 1].min()) < 1e-6)
    bottom = bottom[np.argsort(co[bottom, 0])]
    for e in ob.data.edges:
        e.use_edge_sharp = bool(np.isin(e.vertices[:], bottom).all())
    before = loop_uvs(ob.data)
    arrays, uv = unwrap_all(ob)
    assert np.abs(uv[loops] - before[loops]).max() < TOLERANCE
    assert line_residual(vertex_uvs(arrays, uv, bottom)) < TOLERANCE


def test_several_objects_each_keep_their_constraints():
    ob = open_fixture("two_objects.blend", "Sheet")
    washer = bpy.data.objects["Washer"]
    edit_faces([ob, washer])
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    object_mode()
    triangles = []
    for mesh_ob, chains, measure in (
        (ob, (SHEET_ROW, SHEET_COLUMN), line_residual),
        (washer, (WASHER_HOLE, WASHER_RING), circle_residual),
    ):
        arrays = mesh_arrays(mesh_ob.data)
        uv = loop_uvs(mesh_ob.data)
        assert (uv_signed_areas(arrays, uv) > 0).all()
        for chain in chains:
            assert measure(vertex_uvs(arrays, uv, chain)) < TOLERANCE
        triangles.append(triangle_uvs(arrays, uv))
    assert uv_overlap_fraction(np.concatenate(triangles)) == 0.0


def test_appended_objects_with_and_without_tags():
    grid = open_fixture("grid.blend")
    sheet = append_object("sharp_open.blend", "Sheet")
    edit_faces([grid, sheet])
    assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
    object_mode()
    arrays = mesh_arrays(sheet.data)
    assert line_residual(vertex_uvs(arrays, loop_uvs(sheet.data), SHEET_ROW)) < TOLERANCE

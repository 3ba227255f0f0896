# SPDX-License-Identifier: GPL-2.0-or-later
"""Sharp chains that no single line or circle can follow, judged from the UVs.

Selecting the edges sharper than 30 degrees and marking them sharp (with
Smart UV Project's seams, or those edges as seams too) made such chains on
23 of 35 CGAL meshes, and the unwrap was refused. The meshes here are built
triangle by triangle, so that which triangle holds a corner is known.
"""

from __future__ import annotations

import math
import os
import sys

import bmesh
import bpy
import numpy as np
import pytest
from helpers import (
    circle_residual,
    edit_faces,
    line_residual,
    loop_uvs,
    mesh_arrays,
    object_mode,
    uv_signed_areas,
    vertex_uvs,
)
from test_constraints import TOLERANCE, snapshot_and_cut, unwrap_all
from test_marks import mark

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))
from cgal_tarball import read_off_from_tarball  # noqa: E402  (the module tests' reader)

pytestmark = pytest.mark.usefixtures("solver")

N = 10  # grid: (N + 1)^2 vertices, vertex (s, r) is r (N + 1) + s


def vid(s: int, r: int) -> int:
    return r * (N + 1) + s


def triangle_object(name, positions, triangles, sharp_pairs) -> bpy.types.Object:
    """A mesh of exactly these triangles, ``sharp_pairs`` (vertex pairs) marked sharp."""
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob)
    bm = bmesh.new()
    verts = [bm.verts.new(p) for p in positions]
    for t in triangles:
        bm.faces.new([verts[i] for i in t])
    for a, b in sharp_pairs:
        bm.edges.get((verts[a], verts[b])).smooth = False
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    mesh.uv_layers.new(name="UVMap")
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def bumpy_grid():
    """(N + 1)^2 vertices on a gentle bump; each quad split from (s, r) to (s + 1, r + 1)."""
    positions = [
        (s / N, r / N, 0.2 * math.sin(2.5 * s / N) * math.cos(2.0 * r / N))
        for r in range(N + 1)
        for s in range(N + 1)
    ]
    triangles = []
    for r in range(N):
        for s in range(N):
            a, b, c, d = vid(s, r), vid(s + 1, r), vid(s + 1, r + 1), vid(s, r + 1)
            triangles += [(a, b, c), (a, c, d)]
    return positions, triangles


def pairs(path):
    return list(zip(path, path[1:]))


def test_a_sharp_chain_that_turns_inside_one_triangle_becomes_two_lines():
    # along row 2, then up column 6: inside the turn at (6, 2) lies the one
    # triangle (5, 2), (6, 2), (6, 3), whose angle no rotation changes
    along = [vid(s, 2) for s in range(2, 7)]
    up = [vid(6, r) for r in range(2, 7)]
    positions, triangles = bumpy_grid()
    ob = triangle_object("L", positions, triangles, pairs(along) + pairs(up))
    from constrained_uv import tags

    built = tags.build(*snapshot_and_cut(ob), tags.TagOptions())
    assert [(c["type"], o.label.endswith(f"part {k} of 2")) for k, (c, o) in
            enumerate(zip(built.constraints, built.origins), 1)] == [("line", True), ("line", True)]

    arrays, uv = unwrap_all(ob)
    for leg in (along, up):
        assert line_residual(vertex_uvs(arrays, uv, leg)) < TOLERANCE
    # where the legs meet, the triangle keeps its corner
    corner = vertex_uvs(arrays, uv, [vid(5, 2), vid(6, 2), vid(6, 3)])
    first, second = corner[0] - corner[1], corner[2] - corner[1]
    cosine = first @ second / np.linalg.norm(first) / np.linalg.norm(second)
    p = np.array([positions[i] for i in (vid(5, 2), vid(6, 2), vid(6, 3))])
    cosine_3d = (p[0] - p[1]) @ (p[2] - p[1]) / np.linalg.norm(p[0] - p[1]) / np.linalg.norm(p[2] - p[1])
    assert abs(cosine - cosine_3d) < 1e-5


def polar_band(rings: int = 5, sectors: int = 24):
    """An annulus on a low dome: ring k of ``sectors`` vertices, ring 0 the hole."""
    positions = []
    for k in range(rings + 1):
        radius = 0.5 + 0.25 * k
        for j in range(sectors):
            t = 2 * math.pi * (j + 0.5 * (k % 2)) / sectors
            positions.append((radius * math.cos(t), radius * math.sin(t), 0.15 * math.cos(radius)))
    triangles = []
    for k in range(rings):
        for j in range(sectors):
            a, b = k * sectors + j, k * sectors + (j + 1) % sectors
            c, d = (k + 1) * sectors + (j + 1) % sectors, (k + 1) * sectors + j
            triangles += [(a, b, c), (a, c, d)]
    return positions, triangles


def test_two_sharp_chains_between_the_same_two_vertices_become_one_circle():
    # ring 2 is sharp, and two sharp spokes of two edges leave it outwards
    # at sectors 0 and 12: the ring is two chains between the same two
    # vertices, which as two lines would lie on each other
    sectors = 24
    ring = [2 * sectors + j for j in range(sectors)]
    spokes = [(ring[0], 3 * sectors), (3 * sectors, 4 * sectors),
              (ring[12], 3 * sectors + 12), (3 * sectors + 12, 4 * sectors + 12)]
    positions, triangles = polar_band(sectors=sectors)
    ob = triangle_object("Band", positions, triangles, pairs(ring + ring[:1]) + spokes)
    from constrained_uv import tags

    built = tags.build(*snapshot_and_cut(ob), tags.TagOptions())
    assert sorted(c["type"] for c in built.constraints) == ["circle", "line", "line"]

    arrays, uv = unwrap_all(ob)
    assert circle_residual(vertex_uvs(arrays, uv, ring)) < TOLERANCE


def test_a_sharp_loop_of_three_edges_is_left_free():
    # any three points lie on a circle: as a circle's rows it would only fix
    # its triangle's shape (and did, where a single triangle held it outside)
    positions, triangles = bumpy_grid()
    loop = [vid(3, 3), vid(4, 3), vid(4, 4)]
    ob = triangle_object("Triangle", positions, triangles, pairs(loop + loop[:1]))
    from constrained_uv import tags

    assert tags.build(*snapshot_and_cut(ob), tags.TagOptions()).constraints == []
    unwrap_all(ob)


def test_a_sharp_loop_no_circle_can_follow_is_left_free_with_a_note():
    # the border of quad (4, 4): inside, the corners (5, 4) and (4, 5) are
    # single triangles whose angles no circle through the four takes (on
    # the bump they do not add up to 180 degrees)
    from constrained_uv import solve

    loop = [vid(4, 4), vid(5, 4), vid(5, 5), vid(4, 5)]
    positions, triangles = bumpy_grid()
    ob = triangle_object("Quad", positions, triangles, pairs(loop + loop[:1]))
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False))
    assert outcome.ok, outcome.error
    assert [note.split(": the angle")[0] for note in outcome.notes] == [
        f"Quad: left sharp loop of 4 edges through vertex {min(loop)} (circle) free: "
        f"sharp loop of 4 edges through vertex {min(loop)} (circle)"
    ]
    assert (uv_signed_areas(mesh_arrays(ob.data), loop_uvs(ob.data)) > 0).all()

    # marked as a circle by the artist, it stays an error, naming the loop
    mark(ob, pairs(loop + loop[:1]), bpy.ops.mesh.cuv_mark_circle)
    object_mode()
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False))
    assert not outcome.ok
    marked = f"marked circle loop of 4 edges through vertex {min(loop)} (circle)"
    assert outcome.error.startswith(f"Quad: {marked}")


def test_a_sharp_chain_of_one_edge_is_left_free():
    # one edge is straight in any map, aligned to U or V or not; marked, it
    # is a line still
    positions, triangles = bumpy_grid()
    edges = [(vid(4, 4), vid(5, 4)), (vid(2, 7), vid(2, 8))]
    ob = triangle_object("Edge", positions, triangles, edges)
    from constrained_uv import tags

    assert tags.build(*snapshot_and_cut(ob), tags.TagOptions()).constraints == []
    assert tags.build(*snapshot_and_cut(ob), tags.TagOptions(align_to_axes=True)).constraints == []
    mark(ob, edges[:1], bpy.ops.mesh.cuv_mark_line)
    marked = tags.build(*snapshot_and_cut(ob), tags.TagOptions())
    assert [c["type"] for c in marked.constraints] == ["line"]


def star(s: int, r: int) -> list[list[int]]:
    """Six arms of two edges from (s, r): along its row, column and diagonal."""
    return [[vid(s + k * ds, r + k * dr) for k in range(3)]
            for ds, dr in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, -1))]


def test_sharp_vertices_whose_every_edge_is_sharp_give_way_in_one_rerun(monkeypatch):
    # at (3, 3) and at (7, 6) every edge is sharp: six lines end at each,
    # every rotation there is fixed, and the bump's angles there do not sum
    # to 360 degrees. One solve names both vertices; one line of each is left
    # free, and the second solve holds the other ten.
    from constrained_uv import native, solve

    arms = star(3, 3) + star(7, 6)
    positions, triangles = bumpy_grid()
    ob = triangle_object("Stars", positions, triangles, [pair for arm in arms for pair in pairs(arm)])
    cuv = native.load()
    solves = []
    real_unwrap = cuv.unwrap
    monkeypatch.setattr(cuv, "unwrap", lambda *a, **k: solves.append(1) or real_unwrap(*a, **k))
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False))
    assert outcome.ok, outcome.error
    assert len(solves) == 2
    freed = [note for note in outcome.notes if "every edge at vertex" in note]
    assert len(freed) == 2, outcome.notes
    assert {f"vertex {vid(3, 3)} lies", f"vertex {vid(7, 6)} lies"} == {
        note.split("every edge at ")[1][: len(f"vertex {vid(3, 3)} lies")] for note in freed}
    arrays, uv = mesh_arrays(ob.data), loop_uvs(ob.data)
    assert (uv_signed_areas(arrays, uv) > 0).all()
    straight = [arm for arm in arms if line_residual(vertex_uvs(arrays, uv, arm)) < TOLERANCE]
    assert len(straight) >= 10


def cgal_object(member: str) -> bpy.types.Object:
    """A triangle mesh of Debian's libcgal-demo, as an object."""
    positions, triangles = read_off_from_tarball(member)
    return triangle_object(os.path.basename(member), positions.tolist(), triangles.tolist(), [])


def cgal_object_sharp_seams(member: str) -> bpy.types.Object:
    """``cgal_object``, its edges sharper than 30 degrees marked sharp and as seams."""
    ob = cgal_object(member)
    edit_faces(ob)
    bpy.ops.mesh.select_mode(type="EDGE")
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.mesh.edges_select_sharp(sharpness=math.radians(30))
    bpy.ops.mesh.mark_sharp()
    bpy.ops.mesh.mark_seam()
    object_mode()
    return ob


def watch_solves(monkeypatch) -> list:
    """(the triangles, the constraints, the result) of each solve that holds, from now on."""
    from constrained_uv import native

    cuv = native.load()
    solves = []
    real_unwrap = cuv.unwrap

    def watched(*args, **kwargs):
        result = real_unwrap(*args, **kwargs)
        solves.append((args[1], args[3], result))
        return result

    monkeypatch.setattr(cuv, "unwrap", watched)
    return solves


def unwrap_watched(monkeypatch, member: str, **settings):
    """``cgal_object_sharp_seams(member)`` unwrapped by the add-on, each of
    its solves watched (``watch_solves``), its stored UVs checked flip-free:
    (the outcome, the solves)."""
    from constrained_uv import solve

    ob = cgal_object_sharp_seams(member)
    solves = watch_solves(monkeypatch)
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False, **settings))
    assert outcome.ok, outcome.error
    assert (uv_signed_areas(mesh_arrays(ob.data), loop_uvs(ob.data)) > 0).all()
    return outcome, solves


def assert_lines_hold(triangles, constraints, result):
    """Every line straight in the solve's UVs, and one along an axis running
    along it the way its sense says."""
    copy_uv = np.zeros((int(np.max(triangles)) + 1, 2))
    copy_uv[np.asarray(triangles).reshape(-1)] = np.asarray(result["uv"]).reshape(-1, 2)
    for c in constraints:
        if c["type"] != "line":
            continue
        points = copy_uv[c["vertices"]]
        assert line_residual(points) < TOLERANCE
        if "axis" in c:
            chord = points[-1] - points[0]
            along = chord[0 if c["axis"] == "u" else 1] * c["sense"]
            assert along > (1 - 1e-9) * np.linalg.norm(chord), c


def test_sharp_chains_that_keep_faces_flipped_are_left_free():
    # CGAL's joint, its edges sharper than 30 degrees marked sharp and as
    # seams: with the lines they make, one island kept 34 triangles flipped
    from constrained_uv import solve

    ob = cgal_object_sharp_seams("data/meshes/joint.off")
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False))
    assert outcome.ok, outcome.error
    assert (uv_signed_areas(mesh_arrays(ob.data), loop_uvs(ob.data)) > 0).all()
    freed = [note for note in outcome.notes if "sharp chain(s) about the flipped triangles" in note]
    assert len(freed) == 1 and freed[0].endswith("without them 0"), outcome.notes
    # and every constraint left holds
    assert outcome.objects[0].constraints and all(c.satisfied for c in outcome.objects[0].constraints)


def test_only_the_sharp_chains_about_the_flipped_faces_are_left_free(monkeypatch):
    # CGAL's femur, its sharp edges as seams: one island of hundreds of
    # sharp chains kept 2 triangles flipped, and all its chains were left
    # free for them. Now those through the faces about them.
    outcome, solves = unwrap_watched(monkeypatch, "data/meshes/femur.off")
    flipping = [k for k, (_, _, result) in enumerate(solves) if len(result["flipped_faces"])]
    assert flipping, "no island kept flipped faces: the test no longer tries what it is for"
    triangles, constraints, result = solves[flipping[0]]
    island_of_copy = np.zeros(int(np.max(triangles)) + 1, dtype=np.int64)
    island_of_copy[np.asarray(triangles)] = np.asarray(result["island_of_face"])[:, None]
    flipped_islands = set(np.asarray(result["island_of_face"])[result["flipped_faces"]].tolist())
    in_them = [c for c in constraints if island_of_copy[c["vertices"][0]] in flipped_islands]
    freed = len(constraints) - len(solves[flipping[0] + 1][1])
    assert 0 < freed and 20 * freed < len(in_them), (freed, len(in_them))
    assert all(c.satisfied for c in outcome.objects[0].constraints)


def test_after_a_conflict_the_next_run_keeps_the_axes_the_lines_took(monkeypatch):
    # CGAL's u, its sharp edges as seams, lines along U / V: the axes come
    # from a first solve without them, and two of them conflict. The run
    # after leaves the culprit free and keeps the other lines' axes, for
    # which the solver found that the rest hold: no first solve again (each
    # run's own first solve may choose others, and costs a solve a run).
    from constrained_uv import native, solve

    ob = cgal_object_sharp_seams("data/meshes/u.off")
    cuv = native.load()
    solves = []  # (the constraints, whether the solve held)
    real_unwrap = cuv.unwrap

    def watched(*args, **kwargs):
        try:
            result = real_unwrap(*args, **kwargs)
        except cuv.InputError:
            solves.append((args[3], False))
            raise
        solves.append((args[3], True))
        return result

    monkeypatch.setattr(cuv, "unwrap", watched)
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False, align_to_axes=True))
    assert outcome.ok, outcome.error
    failed = [k for k, (constraints, held) in enumerate(solves) if not held and any("axis" in c for c in constraints)]
    assert failed, "no conflict with the axes: the test no longer tries what it is for"
    conflict, after = solves[failed[0]][0], solves[failed[0] + 1][0]
    axes = {tuple(c["vertices"]): c["axis"] for c in conflict if "axis" in c}
    assert all("axis" in c for c in after if c["type"] == "line")  # no first solve
    assert all(axes[tuple(c["vertices"])] == c["axis"] for c in after if c["type"] == "line")
    assert (uv_signed_areas(mesh_arrays(ob.data), loop_uvs(ob.data)) > 0).all()
    assert outcome.objects[0].constraints and all(c.satisfied for c in outcome.objects[0].constraints)


def test_lines_along_axes_run_the_way_they_ran_without_axes(monkeypatch):
    # CGAL's u, its sharp edges as seams, lines along U / V. The solver
    # took each line's turn onto its axis modulo 180 degrees, the nearest
    # along a path of faces: two islands then kept 2 triangles flipped, and
    # their 4 sharp chains were left free beside the 2 that conflict. Each
    # line now runs the way it ran in the first solve (its "sense").
    outcome, solves = unwrap_watched(monkeypatch, "data/meshes/u.off", align_to_axes=True)
    first_lines = [c for c in solves[0][1] if c["type"] == "line"]
    lines = [c for c in solves[-1][1] if c["type"] == "line"]
    assert len(lines) == len(first_lines) - 2, outcome.notes  # the two conflicts' culprits alone left free
    assert all("axis" in c for c in lines)
    assert_lines_hold(*solves[-1])


def test_lines_that_keep_faces_flipped_along_axes_are_taken_off_them(monkeypatch):
    # CGAL's anchor, its sharp edges as seams, lines along U / V: one
    # island's 2 lines, each on the axis nearest to it, kept 72 triangles
    # flipped (the axes were chosen line by line). Off the axes, straight,
    # they flip none; before, the island's sharp chains were left free.
    outcome, solves = unwrap_watched(monkeypatch, "data/meshes/anchor.off", align_to_axes=True)
    off = [note for note in outcome.notes if "off U / V" in note]
    assert len(off) == 1 and off[0].endswith("off them 0"), outcome.notes
    assert not [note for note in outcome.notes if "stayed flipped" in note and "off U / V" not in note]
    lines = [c for c in solves[-1][1] if c["type"] == "line"]
    assert len([c for c in lines if "axis" not in c]) == 2
    assert len(lines) == len([c for c in solves[0][1] if c["type"] == "line"])  # none left free
    assert_lines_hold(*solves[-1])


def test_a_line_alone_along_an_axis_in_its_island_only_turns_it():
    # The giving-way takes no line off U / V where it is its island's only
    # constraint with an axis and no pin is there: such an axis turns the
    # island's map and changes nothing of its shape (cheese: a solve whose
    # flipped faces came out as before, one island's last line taken off).
    from types import SimpleNamespace

    from constrained_uv import native, solve, tags

    p = SimpleNamespace(cut=SimpleNamespace(island_of_copy=np.repeat([0, 1, 2], 4)))
    cset = tags.ConstraintSet(constraints=[
        {"type": "line", "vertices": [0, 1], "axis": "u"},  # island 0's only axis
        {"type": "line", "vertices": [4, 5], "axis": "u"},  # island 1: two axes
        {"type": "line", "vertices": [6, 7], "axis": "v", "sense": 1},
        {"type": "line", "vertices": [8, 9], "axis": "v"},  # island 2: pinned
        {"type": "pin", "vertex": 10, "uv": [0.5, 0.5]},
        {"type": "line", "vertices": [2, 3]},  # island 0, no axis
    ])
    assert solve._turning_only(p, cset, range(6)) == {0}

    # The premise, from the solver's UVs: the same line with and without an
    # axis gives the same map up to a rigid motion (edge lengths and signed
    # areas the same), the line along U only with the axis.
    cuv = native.load()
    positions, triangles = bumpy_grid()
    vertices, faces = np.asarray(positions, dtype=np.float64), np.asarray(triangles, dtype=np.int32)
    line = [vid(s, 4) for s in range(1, 6)]
    maps = [np.asarray(cuv.unwrap(vertices, faces, np.zeros((0, 2), dtype=np.int32),
                                  [dict({"type": "line", "vertices": line}, **axis)])["uv"])
            for axis in ({}, {"axis": "u", "sense": 1})]
    edges = [np.linalg.norm(m - m[:, [1, 2, 0]], axis=2) for m in maps]
    areas = [np.cross(m[:, 1] - m[:, 0], m[:, 2] - m[:, 0]) for m in maps]
    assert np.abs(edges[0] - edges[1]).max() < 1e-9 * edges[0].max()
    assert np.abs(areas[0] - areas[1]).max() < 1e-9 * np.abs(areas[0]).max()
    at = np.zeros((len(vertices), 2))
    at[faces.ravel()] = maps[1].reshape(-1, 2)
    assert np.abs(at[line, 1] - at[line[0], 1]).max() < 1e-9 and at[line[-1], 0] > at[line[0], 0]


def test_a_sharp_seam_that_ends_in_the_surface_is_a_line_on_each_bank():
    # a slit up column 5 from the border to (5, 6), marked sharp and as a
    # seam: in the cut mesh one side runs up one bank and down the other,
    # turning back at the tip, where no line can pass
    slit = [vid(5, r) for r in range(0, 7)]
    positions, triangles = bumpy_grid()
    ob = triangle_object("Slit", positions, triangles, pairs(slit))
    for edge in ob.data.edges:
        edge.use_seam = edge.use_edge_sharp
    from constrained_uv import tags

    built = tags.build(*snapshot_and_cut(ob), tags.TagOptions())
    assert [(c["type"], len(c["vertices"])) for c in built.constraints] == [("line", 7), ("line", 7)]
    arrays, uv = unwrap_all(ob)
    # each bank from the UVs of the slit's corners in the faces on that side
    x_of_polygon = np.array([np.mean([positions[v][0] for v in p.vertices]) for p in ob.data.polygons])
    polygon_of_loop = np.repeat(np.arange(len(ob.data.polygons)), [len(p.vertices) for p in ob.data.polygons])
    for left in (True, False):
        side = (x_of_polygon[polygon_of_loop] < 0.5) == left
        bank = [uv[np.flatnonzero((arrays.loop_vertex == v) & side)[0]] for v in slit]
        assert line_residual(np.array(bank)) < TOLERANCE

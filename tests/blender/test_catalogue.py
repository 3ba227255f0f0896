# SPDX-License-Identifier: GPL-2.0-or-later
"""Every case of the bad-input catalogue (tests/bad_input/catalogue.json)
through the operator, on a Blender mesh built from the case's file, with the
constraint file mapped onto the add-on's tags (seams -> edge seams, line /
circle / shape -> the ``cuv_constraint`` edge marks, region -> the
``cuv_region`` face attribute, angle -> ``Mesh.cuv_angles``, pin -> a pinned
UV).

- An expected error: the operator reports an ERROR (a RuntimeError through
  bpy.ops), and the vertex positions, the loops and every UV layer are
  byte-identical to before.
- An expected unwrap: FINISHED, every UV finite, 0 flipped faces measured
  from the signed areas in the UV layer (and 0 degenerate ones, but for the
  one case where float32 UVs cannot hold a needle).

Cases whose input Blender cannot hold, or that the tags cannot express, are
in SKIPPED with the reason; cases where Blender's storage (float32
coordinates, edge-based seams) turns the input into a different one are in
BLENDER_EXPECT with the reason.
"""

from __future__ import annotations

import json
import os
import sys

import bpy
import numpy as np
import pytest
from helpers import edit_faces, loop_uvs, mesh_arrays, object_mode, uv_layer_bytes, uv_signed_areas

pytestmark = pytest.mark.usefixtures("solver")

HERE = os.path.dirname(os.path.abspath(__file__))
CATALOGUE = os.path.join(os.path.dirname(HERE), "bad_input")
sys.path.insert(0, CATALOGUE)
import catalogue_files  # noqa: E402  (tests/bad_input: shared with the other suite)

# Inputs Blender cannot represent, or constraint files the tags cannot express.
SKIPPED = {
    "BI-10a": "a face repeating a vertex: Blender's faces cannot (validate() removes them)",
    "BI-10b": "a face repeating a vertex (OBJ): Blender's faces cannot",
    "BI-10c": "a face index beyond the vertices: a Blender face refers to existing vertices only",
    "BI-10e": "an unreadable OBJ face reference: a file-parsing case, no mesh to build",
    "BI-10d": "a two-vertex face: Blender faces have at least 3 corners",
    "BI-S4": "a seam between vertices without an edge: Blender seams are flags on edges",
    "BC-m1": "a malformed constraint dict (unknown type): the tags cannot express it",
    "BC-m2": "a malformed constraint dict (unknown key): the tags cannot express it",
    "BC-m3": "a malformed constraint dict (vertices as a string): the tags cannot express it",
    "BC-m4": "a malformed constraint dict (a fractional vertex): the tags cannot express it",
    "BC-m5": "a malformed constraint dict (degrees as a string): the property is a float",
    "BC-m6": "a malformed constraint dict (axis 'w'): the mark is U, V or free",
    "BC-m6b": "a malformed constraint dict (a sense without an axis): the add-on sets senses only on axis lines",
    "BC-m6c": "a malformed constraint dict (sense 0): the add-on sets 1 or -1",
    "BC-m7": "a malformed constraint dict (a pin without uv): a pinned UV always has a place",
    "BC-m8": "a malformed constraint dict (a bare list): the tags cannot express it",
    "BC-03a": "a line through vertex 999 of 289: a mark is on an existing edge",
    "BC-03b": "a line of one vertex: marks are on edges, a chain has at least one edge",
    "BC-03c": "a line between vertices without an edge: marks are on edges",
    "BC-03f": "a chain repeating a vertex: marking its one edge twice is one mark",
    "BC-04a": "a pin on a vertex of no face: a loose vertex has no UV to pin",
    "BC-04b": "a region face beyond the faces: the attribute is on existing faces only",
    "BC-01e": "one vertex pinned to two places: its loops would have to disagree, which "
    "the add-on reads as two pinned corners, not one conflicting pin",
    "BC-f1": "a constraint file that is not JSON: a CLI case, no file in Blender",
    "BC-f2": "an unknown key in the constraint file: a CLI case, no file in Blender",
    "BC-f3": "a wrongly typed seam in the file: a CLI case, no file in Blender",
    "BC-f4": "a wrongly typed option in the file: a CLI case, options are properties",
    "BC-f5": "a constraint file that is a JSON array: a CLI case, no file in Blender",
}

# Blender holds the input differently; what the operator must do then, and why.
BLENDER_EXPECT = {
    "BI-01a": ("error", "an empty mesh: No faces selected"),
    "BI-01b": ("error", "loose vertices and edges only: No faces selected"),
    "BI-01c": ("error", "vertices without faces: No faces selected"),
    "BI-18a": ("unwrap", "an n-gon is a Blender face; Blender triangulates it"),
    "BI-18b": ("unwrap", "a self-intersecting quad is a Blender face; Blender triangulates it"),
    "BI-18c": ("unwrap", "a self-overlapping pentagon is a Blender face"),
    "BI-18d": ("unwrap", "a 1000-gon is a Blender face"),
    "BI-03c": (
        "error",
        "float32 coordinates: at 1e12 their spacing is 65536, so the unit grid's "
        "vertices merge into zero-area faces, which the solver refuses",
    ),
    "BI-04b": (
        "error",
        "float32 coordinates: the 1e-12 island lies at x = 3, where float32's spacing is "
        "2.4e-7, so its vertices merge into zero-area faces, which the solver refuses",
    ),
    "BI-05c": (
        "unwrap, 1 degenerate",
        "float32 UVs: the needle, 1e-9 of its length high, has no area left once stored "
        "(the UV spacing near 0.5 is 6e-8), or a rounding-sized one of either sign; the "
        "operator counts it as flipped and selects it",
    ),
    "BC-03d": (
        "unwrap",
        "the edges of an open chain marked Circle: the add-on leaves it free with a warning "
        '("not a closed loop: left free"); the file\'s closing pair is no edge to mark',
    ),
    "BC-03e": (
        "unwrap",
        "one edge marked Circle: not a closed loop, left free with a warning",
    ),
    "BC-04c": (
        "unwrap",
        "a marked chain crossed by a seam: the add-on splits it there, a line on each side",
    ),
    "BI-S5": (
        "unwrap",
        "a seam on a loose edge: in Blender it borders no face, and the add-on reads "
        "only the edges of the selected faces",
    ),
}


load_cases = catalogue_files.load_cases
read_mesh = catalogue_files.read_mesh


def case_document(case) -> dict:
    if "case" not in case:
        return {}
    with open(os.path.join(CATALOGUE, case["case"]), encoding="utf-8") as handle:
        return json.load(handle)


def new_scene_object(name, verts, faces, edges):
    object_mode()
    for other in list(bpy.data.objects):
        bpy.data.objects.remove(other)
    for other in list(bpy.data.meshes):
        bpy.data.meshes.remove(other)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(verts, edges, faces)
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    if verts:
        # from_pydata goes through float32 but keeps NaN and Inf; set them exactly.
        with np.errstate(over="ignore"):  # 1e200 becomes inf, as Blender stores it
            co = np.asarray(verts, dtype=np.float32)
        mesh.vertices.foreach_set("co", co.ravel())
    # Two UV layers with distinct contents, to see that neither changes on an error.
    for layer_name, scale in (("UVMap", 0.01), ("Other", -0.02)):
        layer = mesh.uv_layers.new(name=layer_name)
        if layer is not None and len(mesh.loops):
            values = (np.arange(2 * len(mesh.loops), dtype=np.float32) * scale) % 1.0
            layer.data.foreach_set("uv", values)
    if mesh.uv_layers:
        mesh.uv_layers.active = mesh.uv_layers["UVMap"]
    return ob


def edge_index(mesh):
    return {tuple(sorted(e.vertices)): e.index for e in mesh.edges}


def chain_edges(vertices, closed):
    pairs = list(zip(vertices, vertices[1:]))
    if closed:
        pairs.append((vertices[-1], vertices[0]))
    return [tuple(sorted(p)) for p in pairs]


def apply_document(ob, document) -> None:
    """Map the constraint file onto the tags (Object Mode)."""
    from constrained_uv import mesh_data, tags

    mesh = ob.data
    edges = edge_index(mesh)
    seams = np.zeros(len(mesh.edges), dtype=bool)
    for a, b in document.get("seams", []):
        key = tuple(sorted((a, b)))
        assert key in edges, f"seam {key} is not an edge (the case should be in SKIPPED)"
        seams[edges[key]] = True
    mesh.edges.foreach_set("use_seam", seams)

    marks = np.zeros(len(mesh.edges), dtype=np.int64)
    regions = np.zeros(len(mesh.polygons), dtype=np.int64)
    pins = []
    next_region = 1
    for c in document.get("constraints", []):
        kind = c["type"]
        if kind in ("line", "circle", "shape"):
            value = {
                "line": {
                    None: tags.EdgeTag.LINE,
                    "u": tags.EdgeTag.LINE_U,
                    "v": tags.EdgeTag.LINE_V,
                }[c.get("axis")],
                "circle": tags.EdgeTag.CIRCLE,
                "shape": tags.EdgeTag.SHAPE,
            }[kind]
            for key in chain_edges(c["vertices"], closed=False):
                if key in edges:
                    marks[edges[key]] = int(value)
            if kind == "circle":  # the closing edge, when there is one
                key = tuple(sorted((c["vertices"][-1], c["vertices"][0])))
                if key in edges and len(c["vertices"]) > 2:
                    marks[edges[key]] = int(value)
        elif kind == "region":
            regions[c["faces"]] = next_region
            next_region += 1
        elif kind == "angle":
            item = mesh.cuv_angles.add()
            item.edge_a = c["edges"][0]
            item.edge_b = c["edges"][1]
            item.kind = "ANGLE"
            item.degrees = c["degrees"]
        elif kind == "pin":
            pins.append((c["vertex"], c["uv"]))
        else:
            raise AssertionError(f"no tag for constraint type {kind} (SKIPPED?)")
    if marks.any():
        attribute = mesh.attributes.new(mesh_data.EDGE_CONSTRAINT_ATTRIBUTE, "INT", "EDGE")
        attribute.data.foreach_set("value", marks)
    if regions.any():
        attribute = mesh.attributes.new(mesh_data.FACE_REGION_ATTRIBUTE, "INT", "FACE")
        attribute.data.foreach_set("value", regions)
    if pins:
        layer = mesh.uv_layers.active
        loop_vertex = np.empty(len(mesh.loops), dtype=np.int64)
        mesh.loops.foreach_get("vertex_index", loop_vertex)
        uv = np.empty(2 * len(mesh.loops), dtype=np.float32)
        layer.data.foreach_get("uv", uv)
        uv = uv.reshape(-1, 2)
        pinned = np.zeros(len(mesh.loops), dtype=bool)
        for vertex, place in pins:
            uv[loop_vertex == vertex] = place
            pinned |= loop_vertex == vertex
        layer.data.foreach_set("uv", uv.ravel())
        mesh_data.write_loop_pins(mesh, layer, pinned)


def mesh_state(mesh) -> tuple:
    """The bytes an error must not change: positions, loops and every UV layer."""
    co = np.empty(3 * len(mesh.vertices), dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    loops = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", loops)
    active = mesh.uv_layers.active
    return (
        co.tobytes(),
        loops.tobytes(),
        uv_layer_bytes(mesh),
        [layer.name for layer in mesh.uv_layers],
        active and active.name,
    )


def expectation(case) -> str:
    return BLENDER_EXPECT.get(case["id"], (case["expect"], ""))[0]


CASES = load_cases()


def test_every_case_is_run_or_skipped_with_a_reason():
    ids = {c["id"] for c in CASES}
    assert set(SKIPPED) <= ids and set(BLENDER_EXPECT) <= ids
    assert not set(SKIPPED) & set(BLENDER_EXPECT)
    assert all(reason for reason in SKIPPED.values())


@pytest.mark.parametrize("case", CASES, ids=lambda c: c["id"])
def test_catalogue_case_through_the_operator(case):
    if case["id"] in SKIPPED:
        pytest.skip(SKIPPED[case["id"]])
    if "known_bug" in case:
        pytest.skip("known bug (disabled in C++ too): " + case["known_bug"])
    verts, faces, edges = read_mesh(os.path.join(CATALOGUE, case["mesh"]))
    ob = new_scene_object(case["id"], verts, faces, edges)
    apply_document(ob, case_document(case))
    before = mesh_state(ob.data)

    edit_faces(ob)
    if expectation(case) == "error":
        with pytest.raises(RuntimeError) as error:
            bpy.ops.uv.constrained_unwrap()
        print(f"{case['id']}: {error.value}")
        assert str(error.value).strip()
        assert bpy.context.mode == "EDIT_MESH"
        object_mode()
        after = mesh_state(ob.data)
        assert after[0] == before[0], "vertex positions changed"
        assert after[1] == before[1], "loops changed"
        assert after[3:] == before[3:], "UV layers added, removed or re-activated"
        assert after[2] == before[2], "a UV layer changed"
    else:
        assert bpy.ops.uv.constrained_unwrap() == {"FINISHED"}
        object_mode()
        arrays = mesh_arrays(ob.data)
        uv = loop_uvs(ob.data)
        assert np.isfinite(uv).all()
        areas = uv_signed_areas(arrays, uv)
        if expectation(case) == "unwrap, 1 degenerate":
            # The needle: no area, or a float32 rounding of either sign.
            needle = np.abs(areas) <= 1e-6 * np.abs(areas).max()
            assert needle.sum() == 1, f"{int(needle.sum())} degenerate triangles"
            areas = areas[~needle]
        assert (areas > 0).all(), f"{int((areas <= 0).sum())} of {len(areas)} triangles flipped"

# SPDX-License-Identifier: GPL-2.0-or-later
"""Scene set-up and UV geometry measured from the mesh itself.

Nothing here uses the add-on's code or the solver's report: the tests
judge the UVs as stored in the UV layer.
"""

from __future__ import annotations


import os
import sys
from dataclasses import dataclass, fields

import bmesh
import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURES = os.path.join(os.path.dirname(os.path.dirname(HERE)), "blend-fixtures")


# --- scene -------------------------------------------------------------------


def open_fixture(filename: str, name: str | None = None) -> bpy.types.Object:
    """Open blend-fixtures/FILENAME; return the named, or the only, mesh object."""
    bpy.ops.wm.open_mainfile(filepath=os.path.join(FIXTURES, filename), load_ui=False)
    if name is not None:
        return bpy.data.objects[name]
    meshes = [ob for ob in bpy.data.objects if ob.type == "MESH"]
    assert len(meshes) == 1, [ob.name for ob in meshes]
    return meshes[0]


def append_object(filename: str, name: str) -> bpy.types.Object:
    """Append object NAME from blend-fixtures/FILENAME into the current scene."""
    with bpy.data.libraries.load(os.path.join(FIXTURES, filename)) as (source, target):
        target.objects = [name]
    ob = target.objects[0]
    bpy.context.scene.collection.objects.link(ob)
    return ob


def edit_faces(objects, select=None) -> None:
    """Put the objects in Edit Mode (face select mode) with the chosen faces selected.

    :arg select: None for all faces, else a function mesh -> bool mask over polygons.
    """
    if not isinstance(objects, (list, tuple)):
        objects = [objects]
    object_mode()
    for ob in bpy.context.view_layer.objects:
        ob.select_set(ob in objects)
    bpy.context.view_layer.objects.active = objects[0]
    bpy.context.scene.tool_settings.mesh_select_mode = (False, False, True)
    bpy.ops.object.mode_set(mode="EDIT")
    for ob in objects:
        mask = None if select is None else np.asarray(select(ob.data), dtype=bool)
        bm = bmesh.from_edit_mesh(ob.data)
        for face in bm.faces:
            face.select_set(False)
        for face in bm.faces:
            if mask is None or mask[face.index]:
                face.select_set(True)
        bm.select_flush_mode()
        bmesh.update_edit_mesh(ob.data, loop_triangles=False, destructive=False)


def object_mode() -> None:
    if bpy.context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")


class RecordingOperator:
    """Stands in for the operator instance, to see what execute() returns.

    Through bpy.ops an ERROR report becomes a RuntimeError (hiding the
    returned set) and other reports are only printed.
    """

    def __init__(self, **options):
        from constrained_uv import solve

        defaults = solve.Settings()
        for field in fields(defaults):  # the operator's properties, at their defaults
            setattr(self, field.name, getattr(defaults, field.name))
        self.__dict__.update(options)
        self.reports = []

    def report(self, kind, message):
        self.reports.append((kind, message))


# --- mesh arrays ---------------------------------------------------------------


def _get(collection, attribute, count, dtype):
    buffer = np.empty(count, dtype=dtype)
    collection.foreach_get(attribute, buffer)
    return buffer


@dataclass
class MeshArrays:
    positions: np.ndarray  # (V, 3)
    loop_vertex: np.ndarray  # (L,)
    polygon_start: np.ndarray  # (P,)
    polygon_total: np.ndarray  # (P,)
    triangle_loops: np.ndarray  # (T, 3)
    triangle_polygon: np.ndarray  # (T,)
    edge_vertices: np.ndarray  # (E, 2)
    edge_seam: np.ndarray  # (E,) bool


def mesh_arrays(mesh: bpy.types.Mesh) -> MeshArrays:
    """Read a mesh (Object Mode) into numpy."""
    mesh.calc_loop_triangles()
    n_tri = len(mesh.loop_triangles)
    return MeshArrays(
        positions=_get(mesh.vertices, "co", 3 * len(mesh.vertices), np.float64).reshape(-1, 3),
        loop_vertex=_get(mesh.loops, "vertex_index", len(mesh.loops), np.int64),
        polygon_start=_get(mesh.polygons, "loop_start", len(mesh.polygons), np.int64),
        polygon_total=_get(mesh.polygons, "loop_total", len(mesh.polygons), np.int64),
        triangle_loops=_get(mesh.loop_triangles, "loops", 3 * n_tri, np.int64).reshape(-1, 3),
        triangle_polygon=_get(mesh.loop_triangles, "polygon_index", n_tri, np.int64),
        edge_vertices=_get(mesh.edges, "vertices", 2 * len(mesh.edges), np.int64).reshape(-1, 2),
        edge_seam=_get(mesh.edges, "use_seam", len(mesh.edges), bool),
    )


def uv_layer_bytes(mesh: bpy.types.Mesh) -> dict[str, bytes]:
    """Every UV layer's raw float32 data, by name (for byte-identity checks)."""
    return {
        layer.name: _get(layer.data, "uv", 2 * len(mesh.loops), np.float32).tobytes()
        for layer in mesh.uv_layers
    }


def loop_uvs(mesh: bpy.types.Mesh, name: str | None = None) -> np.ndarray:
    """(L, 2) UVs of the active (or named) layer, as stored (float32 -> float64)."""
    layer = mesh.uv_layers[name] if name else mesh.uv_layers.active
    assert layer is not None, f"mesh {mesh.name} has no UV layer"
    return _get(layer.data, "uv", 2 * len(mesh.loops), np.float32).reshape(-1, 2).astype(np.float64)


# --- geometry --------------------------------------------------------------------


def uv_signed_areas(arrays: MeshArrays, uv: np.ndarray, polygons=None) -> np.ndarray:
    """Signed UV area of each loop triangle (of the given polygons)."""
    loops = arrays.triangle_loops
    if polygons is not None:
        loops = loops[np.isin(arrays.triangle_polygon, polygons)]
    a, b, c = uv[loops[:, 0]], uv[loops[:, 1]], uv[loops[:, 2]]
    return 0.5 * ((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])


@dataclass
class Sides:
    """Every polygon side (a real mesh edge seen from one polygon)."""

    loop_a: np.ndarray
    loop_b: np.ndarray
    vertex_a: np.ndarray
    vertex_b: np.ndarray
    polygon: np.ndarray


def polygon_sides(arrays: MeshArrays, polygons=None) -> Sides:
    polygon_ids = np.arange(len(arrays.polygon_start)) if polygons is None else np.asarray(polygons)
    totals = arrays.polygon_total[polygon_ids]
    owner = np.repeat(polygon_ids, totals)
    corner = np.arange(totals.sum()) - np.repeat(np.cumsum(totals) - totals, totals)
    start = arrays.polygon_start[owner]
    total = arrays.polygon_total[owner]
    loop_a = start + corner
    loop_b = start + (corner + 1) % total
    return Sides(loop_a, loop_b, arrays.loop_vertex[loop_a], arrays.loop_vertex[loop_b], owner)


def length_ratios(arrays: MeshArrays, uv: np.ndarray, polygons=None) -> np.ndarray:
    """UV length / 3D length of every polygon side."""
    sides = polygon_sides(arrays, polygons)
    uv_len = np.linalg.norm(uv[sides.loop_a] - uv[sides.loop_b], axis=1)
    xyz_len = np.linalg.norm(
        arrays.positions[sides.vertex_a] - arrays.positions[sides.vertex_b], axis=1
    )
    return uv_len / xyz_len


def uv_overlap_fraction(triangles: np.ndarray, resolution: int = 400) -> float:
    """Fraction of the covered sample points that more than one UV triangle covers.

    :arg triangles: (T, 3, 2) UV triangles. Points on shared edges count for
       neither side (strict inside test), so a valid layout gives 0.
    """
    count = np.zeros((resolution, resolution), dtype=np.int32)
    lo = triangles.min(axis=(0, 1))
    span = (triangles.max(axis=(0, 1)) - lo).max()
    t = (triangles - lo) / span * resolution
    for tri in t:
        (x0, y0), (x1, y1) = np.floor(tri.min(0)).astype(int), np.ceil(tri.max(0)).astype(int)
        x0, y0 = max(x0, 0), max(y0, 0)
        x1, y1 = min(x1, resolution), min(y1, resolution)
        if x1 <= x0 or y1 <= y0:
            continue
        px, py = np.meshgrid(np.arange(x0, x1) + 0.5, np.arange(y0, y1) + 0.5)
        a, b, c = tri
        d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        if d == 0:
            continue
        w1 = ((px - a[0]) * (c[1] - a[1]) - (py - a[1]) * (c[0] - a[0])) / d
        w2 = ((b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0])) / d
        eps = 1e-6
        inside = (w1 > eps) & (w2 > eps) & (1 - w1 - w2 > eps)
        count[y0:y1, x0:x1] += inside
    covered = (count > 0).sum()
    return float((count > 1).sum()) / max(int(covered), 1)


@dataclass
class SharedEdges:
    """Edges shared by two polygons, with the UV gap at each end."""

    vertices: np.ndarray  # (n, 2) vertex pairs, low index first
    seam: np.ndarray  # (n,) bool, the edge is marked as a seam
    gaps: np.ndarray  # (n, 2) UV distance between the two polygons' corners, per end
    polygons: np.ndarray  # (n, 2) the two polygons


def shared_edges(arrays: MeshArrays, uv: np.ndarray, polygons=None) -> SharedEdges:
    """For every edge between two (of the given) polygons, how far apart its
    two sides are in UV at each end: 0 where the UVs are continuous."""
    sides = polygon_sides(arrays, polygons)
    n_vertices = len(arrays.positions)
    low = np.minimum(sides.vertex_a, sides.vertex_b)
    high = np.maximum(sides.vertex_a, sides.vertex_b)
    key = low * n_vertices + high
    order = np.argsort(key, kind="stable")
    pair = np.flatnonzero(key[order][1:] == key[order][:-1])
    s1, s2 = order[pair], order[pair + 1]

    def loop_at(side, vertex):
        return np.where(sides.vertex_a[side] == vertex, sides.loop_a[side], sides.loop_b[side])

    gaps = np.stack(
        [
            np.linalg.norm(uv[loop_at(s1, v)] - uv[loop_at(s2, v)], axis=1)
            for v in (low[s1], high[s1])
        ],
        axis=1,
    )
    edge_low = arrays.edge_vertices.min(axis=1)
    edge_high = arrays.edge_vertices.max(axis=1)
    seam_keys = (edge_low * n_vertices + edge_high)[arrays.edge_seam]
    return SharedEdges(
        vertices=np.stack([low[s1], high[s1]], axis=1),
        seam=np.isin(key[s1], seam_keys),
        gaps=gaps,
        polygons=np.stack([sides.polygon[s1], sides.polygon[s2]], axis=1),
    )


def uv_islands(arrays: MeshArrays, uv: np.ndarray) -> np.ndarray:
    """(P,) island label of each polygon: polygons sharing an edge whose two
    sides meet in UV at both ends (gaps below 1e-6) are in one island."""
    edges = shared_edges(arrays, uv)
    joined = edges.polygons[edges.gaps.max(axis=1) < 1e-6]
    parent = list(range(len(arrays.polygon_start)))

    def root(p):
        while parent[p] != p:
            parent[p] = parent[parent[p]]
            p = parent[p]
        return p

    for a, b in joined.tolist():
        parent[root(a)] = root(b)
    return np.unique([root(p) for p in range(len(parent))], return_inverse=True)[1]


def island_boxes(arrays: MeshArrays, uv: np.ndarray, islands: np.ndarray) -> np.ndarray:
    """(k, 2) width and height of each island's UV bounding box."""
    sides = polygon_sides(arrays)  # each loop starts one side
    owner = islands[sides.polygon]
    boxes = np.zeros((islands.max() + 1, 2))
    for i in range(len(boxes)):
        xy = uv[sides.loop_a[owner == i]]
        boxes[i] = xy.max(axis=0) - xy.min(axis=0)
    return boxes


def triangle_uvs(arrays: MeshArrays, uv: np.ndarray, polygons=None) -> np.ndarray:
    """(T, 3, 2) UVs of the loop triangles (of the given polygons)."""
    loops = arrays.triangle_loops
    if polygons is not None:
        loops = loops[np.isin(arrays.triangle_polygon, polygons)]
    return uv[loops]


def singular_values(arrays: MeshArrays, uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(T, 2) singular values of the 3D -> UV map of each loop triangle, with
    the UV area scaled to the 3D area, and (T,) the triangles' 3D areas."""
    loops = arrays.triangle_loops
    p = arrays.positions[arrays.loop_vertex[loops]]  # (T, 3, 3)
    x1, x2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    normal = np.cross(x1, x2)
    area3 = 0.5 * np.linalg.norm(normal, axis=1)
    ex = x1 / np.linalg.norm(x1, axis=1)[:, None]
    ey = np.cross(normal / (2 * area3)[:, None], ex)
    X = np.stack([np.stack([np.linalg.norm(x1, axis=1), np.zeros(len(p))], 1),
                  np.stack([(x2 * ex).sum(1), (x2 * ey).sum(1)], 1)], 2)
    t = uv[loops]
    U = np.stack([t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]], 2)
    s = np.linalg.svd(U @ np.linalg.inv(X), compute_uv=False)
    scale = np.sqrt(area3.sum() / np.abs(np.linalg.det(U) / 2).sum())
    return s * scale, area3


def isometric_distortion(arrays: MeshArrays, uv: np.ndarray) -> float:
    """Area-weighted mean of (s1 - 1)^2 + (s2 - 1)^2 (0 for an isometry)."""
    s, area = singular_values(arrays, uv)
    return float((area * ((s[:, 0] - 1) ** 2 + (s[:, 1] - 1) ** 2)).sum() / area.sum())


def symmetric_dirichlet(arrays: MeshArrays, uv: np.ndarray) -> float:
    """Area-weighted mean of s1^2 + s2^2 + s1^-2 + s2^-2 (4 for an isometry):
    the energy the refinement lowers."""
    s, area = singular_values(arrays, uv)
    return float((area * (s**2 + s**-2).sum(axis=1)).sum() / area.sum())


# --- constraints, measured on the stored UVs -------------------------------------


def vertex_uvs(arrays: MeshArrays, uv: np.ndarray, vertices) -> np.ndarray:
    """(k, 2) UV of each vertex (all its loops agree: no seam through it)."""
    vertices = np.asarray(vertices)
    out = np.empty((len(vertices), 2))
    for row, vertex in enumerate(vertices.tolist()):
        loops = np.flatnonzero(arrays.loop_vertex == vertex)
        assert len(loops), f"vertex {vertex} has no loop"
        spread = np.abs(uv[loops] - uv[loops[0]]).max()
        assert spread < 1e-6, f"vertex {vertex}: its loops differ by {spread} in UV"
        out[row] = uv[loops[0]]
    return out


def line_residual(points: np.ndarray) -> float:
    """Largest distance from the best-fit line, relative to the points' extent along it."""
    centred = points - points.mean(axis=0)
    direction, normal = np.linalg.svd(centred)[2]
    return float(np.abs(centred @ normal).max() / np.ptp(centred @ direction))


def circle_residual(points: np.ndarray) -> float:
    """Largest deviation of the radius from its mean, relative to the mean radius."""
    a = np.c_[2 * points, np.ones(len(points))]
    b = (points**2).sum(axis=1)
    cx, cy, _ = np.linalg.lstsq(a, b, rcond=None)[0]
    radii = np.linalg.norm(points - (cx, cy), axis=1)
    return float(np.abs(radii - radii.mean()).max() / radii.mean())


def similarity_residual(reference: np.ndarray, points: np.ndarray) -> float:
    """Best similarity (no mirror) from 2D ``reference`` onto ``points``:
    largest miss relative to the points' diameter."""
    x = reference[:, 0] + 1j * reference[:, 1]
    p = points[:, 0] + 1j * points[:, 1]
    x, p = x - x.mean(), p - p.mean()
    z = (np.conj(x) @ p) / (np.conj(x) @ x)
    diameter = np.abs(p[:, None] - p[None, :]).max()
    return float(np.abs(p - z * x).max() / diameter)


def plane_projection(points3d: np.ndarray) -> np.ndarray:
    """3D points on their best-fit plane, as 2D coordinates (orientation free)."""
    centred = points3d - points3d.mean(axis=0)
    basis = np.linalg.svd(centred)[2]
    return centred @ basis[:2].T


def direction_degrees(points: np.ndarray) -> float:
    d = points[-1] - points[0]
    return float(np.degrees(np.arctan2(d[1], d[0])))


def select_edges(ob: bpy.types.Object, pairs) -> None:
    """Edit Mode on ``ob``, edge select mode, exactly the edges (vertex pairs) selected."""
    object_mode()
    for other in bpy.context.view_layer.objects:
        other.select_set(other == ob)
    bpy.context.view_layer.objects.active = ob
    bpy.context.scene.tool_settings.mesh_select_mode = (False, True, False)
    bpy.ops.object.mode_set(mode="EDIT")
    bm = bmesh.from_edit_mesh(ob.data)
    bm.verts.ensure_lookup_table()
    for sequence in (bm.faces, bm.edges, bm.verts):
        for element in sequence:
            element.select_set(False)
    for a, b in pairs:
        edge = bm.edges.get((bm.verts[a], bm.verts[b]))
        assert edge is not None, (a, b)
        edge.select_set(True)
    bmesh.update_edit_mesh(ob.data, loop_triangles=False, destructive=False)


def path_pairs(vertices) -> list[tuple[int, int]]:
    vertices = list(vertices)
    return list(zip(vertices, vertices[1:]))


def edge_attribute(mesh: bpy.types.Mesh, name: str) -> np.ndarray:
    attribute = mesh.attributes[name]
    return _get(attribute.data, "value", len(attribute.data), np.int64)


# --- other processes ----------------------------------------------------------------

ROOT = os.path.dirname(FIXTURES)
BATCH = os.path.join(ROOT, "addon", "constrained_uv", "batch.py")


def in_blender_binary() -> bool:
    """True inside the Blender program, False inside the ``bpy`` module."""
    return bool(bpy.app.binary_path)


def script_command(script: str, blend_file: str | None = None, args=()) -> list[str]:
    """Run ``script`` in a fresh Blender of the same kind as this one.

    Blender: ``blender -b --factory-startup [FILE] --python-exit-code 1 -P SCRIPT -- ARGS``.
    The bpy module: ``python SCRIPT [--input FILE] ARGS`` (batch.py takes both forms).
    """
    if in_blender_binary():
        command = [bpy.app.binary_path, "-b", "--factory-startup"]
        if blend_file:
            command.append(blend_file)
        return [*command, "--python-exit-code", "1", "-P", script, "--", *args]
    command = [sys.executable, script]
    if blend_file:
        command += ["--input", blend_file]
    return [*command, *args]


def code_command(code: str) -> list[str]:
    """Run Python ``code`` in a fresh Blender of the same kind as this one."""
    if in_blender_binary():
        return [
            bpy.app.binary_path,
            "-b",
            "--factory-startup",
            "--python-exit-code",
            "1",
            "--python-expr",
            code,
        ]
    return [sys.executable, "-c", "import bpy\n" + code]


def run(command, env=None, cwd=None, timeout=120):
    """Run a command; returns the CompletedProcess (output captured as text)."""
    import subprocess

    return subprocess.run(
        command,
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd or ROOT,
        timeout=timeout,
        check=False,
    )

# SPDX-License-Identifier: GPL-2.0-or-later
"""Blender mesh <-> numpy, in bulk (``foreach_get`` / ``foreach_set``).

Everything that depends on Blender's data API or its version lives here, so
the rest of the add-on (``solve.py``, ``layout.py``) works on numpy arrays.

Conventions:

- Positions are float64 (the solver's precision); ``foreach_get`` fills a
  float64 buffer directly. Object transforms are not applied (Blender's own
  Unwrap works on the unscaled mesh as well).
- Polygons are triangulated by Blender itself (``mesh.loop_triangles``), so
  quads, n-gons and concave polygons all work; each triangle corner is a
  Blender *loop*, which is where per-corner UVs go.
- The mesh arrays are only valid in Object Mode: the callers switch mode
  once per operator call with :func:`object_mode`.

Version notes (the add-on targets Blender 3.4+):

- ``MeshUVLoopLayer.data[i].uv`` exists from 2.8 to 4.x (3.5 added the
  ``uv_layer.uv`` attribute view and moved pins to ``uv_layer.pin``).
- 3.4's ``uv.pack_islands`` reads the UV-editor selection unless UV sync
  selection is on; see :func:`pack_islands`.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass

import bpy
import numpy as np

DEFAULT_UV_LAYER_NAME = "UVMap"


@dataclass
class MeshSelection:
    """The part of a mesh handed to the solver, with the way back to Blender.

    ``n`` used vertices, ``m`` triangles, ``k`` seams.
    """

    vertices: np.ndarray  # (n, 3) float64, positions of the used vertices
    triangles: np.ndarray  # (m, 3) int32, indices into ``vertices``, counter-clockwise
    seams: np.ndarray  # (k, 2) int32, indices into ``vertices``; each a triangle edge
    corner_loops: np.ndarray  # (m, 3) int32, the Blender loop of each triangle corner
    triangle_polygons: np.ndarray  # (m,) int32, the Blender polygon of each triangle
    vertex_ids: np.ndarray  # (n,) int32, the Blender vertex of each used vertex
    polygons: np.ndarray  # (p,) int32, the Blender polygons included, ascending

    @property
    def face_count(self) -> int:
        return len(self.polygons)


def _get(collection, attribute: str, count: int, dtype) -> np.ndarray:
    buffer = np.empty(count, dtype=dtype)
    collection.foreach_get(attribute, buffer)
    return buffer


def read_selection(mesh: bpy.types.Mesh, only_selected: bool = True) -> MeshSelection:
    """Gather the triangles of the selected (or all visible) polygons.

    Only the used vertices are passed on, renumbered in ascending Blender
    order, so edges between included and excluded polygons become boundary.
    Seam edges become vertex pairs when they are edges of the included
    triangles (a seam elsewhere cannot cut anything that is solved).

    :arg mesh: a mesh in Object Mode.
    :arg only_selected: include only selected polygons (else all visible ones).
    """
    n_vertices = len(mesh.vertices)
    n_polygons = len(mesh.polygons)
    n_edges = len(mesh.edges)

    include = ~_get(mesh.polygons, "hide", n_polygons, bool)
    if only_selected:
        include &= _get(mesh.polygons, "select", n_polygons, bool)

    mesh.calc_loop_triangles()
    n_triangles = len(mesh.loop_triangles)
    tri_polygons = _get(mesh.loop_triangles, "polygon_index", n_triangles, np.int32)
    keep = include[tri_polygons]
    tri_vertices = _get(mesh.loop_triangles, "vertices", 3 * n_triangles, np.int32)
    tri_vertices = tri_vertices.reshape(-1, 3)[keep]
    tri_loops = _get(mesh.loop_triangles, "loops", 3 * n_triangles, np.int32)
    tri_loops = tri_loops.reshape(-1, 3)[keep]
    tri_polygons = tri_polygons[keep]

    used = np.unique(tri_vertices).astype(np.int32)
    remap = np.full(n_vertices, -1, dtype=np.int32)
    remap[used] = np.arange(len(used), dtype=np.int32)

    positions = _get(mesh.vertices, "co", 3 * n_vertices, np.float64).reshape(-1, 3)

    edge_vertices = _get(mesh.edges, "vertices", 2 * n_edges, np.int32).reshape(-1, 2)
    seam_edges = edge_vertices[_get(mesh.edges, "use_seam", n_edges, bool)]
    seams = np.empty((0, 2), dtype=np.int32)
    if len(seam_edges) and len(tri_vertices):
        tri_edges = np.sort(tri_vertices[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
        tri_keys = tri_edges[:, 0].astype(np.int64) * n_vertices + tri_edges[:, 1]
        seam_sorted = np.sort(seam_edges, axis=1)
        seam_keys = seam_sorted[:, 0].astype(np.int64) * n_vertices + seam_sorted[:, 1]
        seams = remap[seam_edges[np.isin(seam_keys, tri_keys)]]

    return MeshSelection(
        vertices=np.ascontiguousarray(positions[used]),
        triangles=np.ascontiguousarray(remap[tri_vertices]),
        seams=np.ascontiguousarray(seams, dtype=np.int32),
        corner_loops=np.ascontiguousarray(tri_loops),
        triangle_polygons=np.ascontiguousarray(tri_polygons),
        vertex_ids=used,
        polygons=np.flatnonzero(include).astype(np.int32),
    )


def read_loop_uvs(mesh: bpy.types.Mesh) -> np.ndarray | None:
    """The active UV layer as a (loops, 2) float32 array, or None without one."""
    layer = mesh.uv_layers.active
    if layer is None:
        return None
    return _get(layer.data, "uv", 2 * len(mesh.loops), np.float32).reshape(-1, 2)


def write_corner_uvs(mesh: bpy.types.Mesh, corner_loops: np.ndarray, uv: np.ndarray) -> str:
    """Write per-corner UVs into the active UV layer (created if missing).

    Loops not listed in ``corner_loops`` keep their UVs. Call only with
    finite values: this is the single place the add-on writes UVs.

    :arg corner_loops: (m, 3) Blender loop indices.
    :arg uv: (m, 3, 2) UVs of those corners.
    :return: the name of the layer written.
    """
    assert np.isfinite(uv).all(), "non-finite UVs must be rejected before writing"
    layer = mesh.uv_layers.active
    if layer is None:
        layer = mesh.uv_layers.new(name=DEFAULT_UV_LAYER_NAME)
        if layer is None:
            raise RuntimeError(f"mesh {mesh.name!r}: cannot add a UV layer")
        mesh.uv_layers.active = layer
    loop_uvs = _get(layer.data, "uv", 2 * len(mesh.loops), np.float32).reshape(-1, 2)
    loop_uvs[corner_loops.reshape(-1)] = uv.reshape(-1, 2)
    layer.data.foreach_set("uv", loop_uvs.reshape(-1))
    mesh.update()
    return layer.name


def has_non_uniform_scale(ob: bpy.types.Object) -> bool:
    """True when the object's world scale differs between axes (UVs ignore it)."""
    scale = [abs(s) for s in ob.matrix_world.to_scale()]
    return max(scale) > (1.0 + 1e-6) * min(scale)


@contextlib.contextmanager
def object_mode(context: bpy.types.Context):
    """Leave Edit Mode (every object in it, in one switch) and come back after.

    Mesh arrays are only current outside Edit Mode, and each mode switch
    costs a full mesh conversion, so callers switch once per operator call.
    The same objects are in Edit Mode afterwards, with the same active
    object and object selection.
    """
    if context.mode != "EDIT_MESH":
        yield
        return
    in_mode = list(context.objects_in_mode)
    active = context.view_layer.objects.active
    bpy.ops.object.mode_set(mode="OBJECT", toggle=False)
    try:
        yield
    finally:
        # Entering Edit Mode takes the selected objects: select exactly the
        # ones that were in it, then restore the object selection.
        selected = [ob for ob in context.view_layer.objects if ob.select_get()]
        for ob in context.view_layer.objects:
            ob.select_set(ob in in_mode)
        context.view_layer.objects.active = active
        bpy.ops.object.mode_set(mode="EDIT", toggle=False)
        for ob in context.view_layer.objects:
            ob.select_set(ob in selected)


def pack_islands(context: bpy.types.Context, margin: float, rotate: bool = True) -> bool:
    """Run Blender's island packer on the selected faces (Edit Mode).

    Works in ``blender -b``: the packer needs no UV editor. Without UV sync
    selection, 3.4's packer takes only UVs selected in the UV editor (none on
    a new layer), so sync selection is switched on for the call: then it packs
    the selected faces of every object in Edit Mode, together.

    :return: True when the packer ran.
    """
    tool_settings = context.scene.tool_settings
    sync = tool_settings.use_uv_select_sync
    tool_settings.use_uv_select_sync = True
    try:
        result = bpy.ops.uv.pack_islands(rotate=rotate, margin=margin)
    finally:
        tool_settings.use_uv_select_sync = sync
    return "FINISHED" in result


def select_only_faces(context: bpy.types.Context, faces: dict[bpy.types.Mesh, np.ndarray]) -> None:
    """In Edit Mode, make the given polygons the whole face selection.

    :arg faces: polygon indices per edit mesh; other meshes in Edit Mode are
       deselected too.
    """
    import bmesh

    bpy.ops.mesh.select_all(action="DESELECT")
    for mesh, polygons in faces.items():
        if len(polygons) == 0:
            continue
        bm = bmesh.from_edit_mesh(mesh)
        bm.faces.ensure_lookup_table()
        for index in polygons:
            bm.faces[int(index)].select_set(True)
        bm.select_flush_mode()
        bmesh.update_edit_mesh(mesh, loop_triangles=False, destructive=False)

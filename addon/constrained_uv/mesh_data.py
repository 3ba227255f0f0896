# SPDX-License-Identifier: GPL-2.0-or-later
"""Blender mesh <-> numpy, in bulk (``foreach_get`` / ``foreach_set``).

Everything that depends on Blender's data API or its version lives here, so
the rest of the add-on (``cut.py``, ``tags.py``, ``layout.py``, ``solve.py``)
works on numpy arrays.

Conventions:

- Positions are float64 (the solver's precision), read as the float32
  Blender stores and converted (see :func:`_get`). Object transforms are
  not applied (Blender's own Unwrap works on the unscaled mesh as well).
- Polygons are triangulated by Blender itself (``mesh.loop_triangles``), so
  quads, n-gons and concave polygons all work; each triangle corner is a
  Blender *loop*, which is where per-corner UVs and pins live.
- The mesh arrays are only valid in Object Mode (or after
  ``Object.update_from_editmode``), and in Edit Mode the UV layers read as
  empty: the unwrap and the tag list read a copy of each mesh, and the
  unwrap loads its written copy back into Edit Mode
  (:func:`edit_mesh_copies`).

Version switches (the add-on runs on Blender 3.4 up to the newest ``bpy``):

- Pins: ``uv_layer.data[i].pin_uv`` everywhere (3.5 added the ``uv_layer.pin``
  attribute view, which is empty until something is pinned); see
  :func:`read_loop_pins` and :func:`write_loop_pins`.
- Face groups: face maps up to 3.x (``mesh.face_maps`` + ``object.face_maps``
  for the names), boolean face attributes from 4.0 on, when face maps were
  removed; see :func:`read_face_groups`.
- Sharp edges: ``MeshEdge.use_edge_sharp`` (an attribute, ``sharp_edge``,
  behind it from 4.0 on).
- 3.4's ``uv.pack_islands`` reads the UV-editor selection unless UV sync
  selection is on; see :func:`pack_islands`.
- Internal boolean face attributes that are not face groups: names starting
  with ``.``, ``sharp_face`` (4.1+ flat shading) and this add-on's own
  ``cuv_flipped``.
- Bulk copies: where Blender keeps a flag or the UVs in a generic attribute
  (hidden and selected faces and edges from 3.4, sharp edges from 4.0,
  seams from 5.0, UV layers from 3.5), it is read and written through the
  attribute, whose ``foreach_get`` is a plain copy; the element property
  goes value by value (on bear, 27k faces: 1 ms a flag on 3.4, 5-18 ms on
  5.0; the UVs 4.5 ms against 0.03 ms on 5.0). See :func:`_flags` and
  :func:`_uv_values`.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import bpy
import numpy as np

DEFAULT_UV_LAYER_NAME = "UVMap"

# Attributes this add-on stores in the mesh (saved with the .blend).
EDGE_CONSTRAINT_ATTRIBUTE = "cuv_constraint"  # INT, EDGE: tags.EdgeTag values
FACE_REGION_ATTRIBUTE = "cuv_region"  # INT, FACE: >0 region id, -1 none, 0 default
FLIPPED_ATTRIBUTE = "cuv_flipped"  # BOOLEAN, FACE: written by the unwrap

HAS_FACE_MAPS = bpy.app.version < (4, 0, 0)
NOT_FACE_GROUPS = {"sharp_face", FLIPPED_ATTRIBUTE}


@dataclass
class FaceGroup:
    """A face map (3.x) or boolean face attribute (4.x+): a Keep Shape region."""

    label: str  # "face map 'Roof'" / "face attribute 'Roof'"
    polygons: np.ndarray  # (p,) polygon indices, ascending


@dataclass
class MeshSnapshot:
    """A mesh read into numpy (Object Mode), with the part handed to the solver.

    Blender indices throughout: ``V`` vertices, ``E`` edges, ``P`` polygons,
    ``L`` loops; ``m`` triangles of the included polygons.
    """

    name: str  # object name, for messages
    positions: np.ndarray  # (V, 3) float64
    edge_vertices: np.ndarray  # (E, 2) int64
    edge_seam: np.ndarray  # (E,) bool
    edge_sharp: np.ndarray  # (E,) bool
    edge_constraint: np.ndarray  # (E,) int32, tags.EdgeTag; 0 where unset
    face_region: np.ndarray  # (P,) int32: >0 marked region, -1 explicitly none, 0 default
    face_groups: list[FaceGroup]
    polygons: np.ndarray  # (p,) int32, the included polygons, ascending
    tri_vertices: np.ndarray  # (m, 3) int64 Blender vertices, counter-clockwise
    tri_loops: np.ndarray  # (m, 3) int64 Blender loop of each corner
    tri_polygons: np.ndarray  # (m,) int64 Blender polygon of each triangle
    uv_layer: str | None  # the target UV layer's name (None: to be created)
    loop_uv: np.ndarray | None  # (L, 2) float32 target layer UVs, None without the layer or a pin
    loop_pin: np.ndarray  # (L,) bool pinned loops of the target layer (all False without)
    angles: list[dict] = field(default_factory=list)  # stored angle constraints (read_angles)
    n_loops: int = 0
    edge_selected: np.ndarray | None = None  # (E,) bool, filled by the tag list

    @property
    def face_count(self) -> int:
        return len(self.polygons)

    def edge_key_index(self) -> dict[int, int]:
        """Blender edge index by key ``low * V + high`` of its vertices."""
        n = len(self.positions)
        low = self.edge_vertices.min(axis=1)
        high = self.edge_vertices.max(axis=1)
        return dict(zip((low * n + high).tolist(), range(len(low))))


def _get(collection, attribute: str, count: int, dtype, stored=None) -> np.ndarray:
    """``foreach_get`` into a ``dtype`` array. ``stored``: the type Blender
    keeps the values in; ``foreach_get`` copies in bulk only into a buffer of
    that type (and converts value by value otherwise: 5-17x slower for
    indices into int64, measured on 3.4 and 5.0), so read that and convert."""
    buffer = np.empty(count, dtype=stored or dtype)
    if count:
        collection.foreach_get(attribute, buffer)
    return buffer if stored is None else buffer.astype(dtype)


# Element flags and the generic attribute Blender keeps each in, from the
# version on which an absent attribute means no element has the flag.
FLAG_ATTRIBUTES = {
    ("polygons", "hide"): (".hide_poly", (3, 4, 0)),
    ("polygons", "select"): (".select_poly", (3, 4, 0)),
    ("edges", "select"): (".select_edge", (3, 4, 0)),
    ("edges", "use_edge_sharp"): ("sharp_edge", (4, 0, 0)),
    ("edges", "use_seam"): ("uv_seam", (5, 0, 0)),
}
FLAG_DOMAINS = {"polygons": "FACE", "edges": "EDGE"}


def _flags(mesh: bpy.types.Mesh, elements: str, flag: str) -> np.ndarray:
    """One bool per element of ``mesh.<elements>``: the flag's attribute where
    this Blender keeps it in one (see FLAG_ATTRIBUTES), else the property."""
    collection = getattr(mesh, elements)
    name, since = FLAG_ATTRIBUTES[(elements, flag)]
    if bpy.app.version >= since:
        attribute = _attribute(mesh, name, FLAG_DOMAINS[elements], "BOOLEAN")
        if attribute is None:
            return np.zeros(len(collection), dtype=bool)
        return _get(attribute.data, "value", len(collection), bool)
    return _get(collection, flag, len(collection), bool)


def _uv_attribute(mesh: bpy.types.Mesh, layer):
    """The FLOAT2 corner attribute behind a UV layer (3.5+), else None."""
    return _attribute(mesh, layer.name, "CORNER", "FLOAT2")


def _uv_values(mesh: bpy.types.Mesh, layer) -> np.ndarray:
    """(L, 2) float32: the layer's UVs."""
    attribute = _uv_attribute(mesh, layer)
    n = 2 * len(mesh.loops)
    if attribute is not None:
        return _get(attribute.data, "vector", n, np.float32).reshape(-1, 2)
    return _get(layer.data, "uv", n, np.float32).reshape(-1, 2)


def _set_uv_values(mesh: bpy.types.Mesh, layer, uv: np.ndarray) -> None:
    attribute = _uv_attribute(mesh, layer)
    if attribute is not None:
        attribute.data.foreach_set("vector", uv.reshape(-1))
    else:
        layer.data.foreach_set("uv", uv.reshape(-1))


def _attribute(mesh: bpy.types.Mesh, name: str, domain: str, data_type: str):
    attribute = mesh.attributes.get(name)
    if attribute is None or attribute.domain != domain or attribute.data_type != data_type:
        return None
    return attribute


def _int_attribute(mesh: bpy.types.Mesh, name: str, domain: str, count: int) -> np.ndarray:
    attribute = _attribute(mesh, name, domain, "INT")
    if attribute is None:
        return np.zeros(count, dtype=np.int32)
    return _get(attribute.data, "value", count, np.int32)


def target_uv_layer(mesh: bpy.types.Mesh, name: str = ""):
    """The UV layer to write: the named one, else the active one (None if missing)."""
    if name:
        return mesh.uv_layers.get(name)
    return mesh.uv_layers.active


MAX_UV_LAYERS = 8  # Blender's limit (MAX_MTFACE)


def missing_uv_layer_problem(mesh: bpy.types.Mesh, name: str = "") -> str | None:
    """Why the target UV layer cannot be added (None: it exists or can be)."""
    if target_uv_layer(mesh, name) is not None or len(mesh.uv_layers) < MAX_UV_LAYERS:
        return None
    return (f"cannot add the UV map {name or DEFAULT_UV_LAYER_NAME!r}: the mesh has "
            f"{len(mesh.uv_layers)}, Blender's most")


def read_loop_pins(mesh: bpy.types.Mesh, layer) -> np.ndarray:
    """(L,) bool: the loops pinned in ``layer`` (3.4: ``pin_uv``; 3.5+: same view)."""
    n_loops = len(mesh.loops)
    if layer is None:
        return np.zeros(n_loops, dtype=bool)
    pins = getattr(layer, "pin", None)  # 3.5+: an attribute view, empty until used
    if pins is not None and len(pins) != n_loops:
        return np.zeros(n_loops, dtype=bool)
    if pins is not None:
        return _get(pins, "value", n_loops, bool)
    return _get(layer.data, "pin_uv", n_loops, bool)


def write_loop_pins(mesh: bpy.types.Mesh, layer, pins: np.ndarray) -> None:
    """Set the pinned loops of ``layer`` (tests and fixtures use this)."""
    pins = np.asarray(pins, dtype=bool)
    view = getattr(layer, "pin", None)
    if view is not None and len(view) == len(pins):
        view.foreach_set("value", pins)
    else:  # 3.4, or 3.5+ before anything was pinned (setting pin_uv creates the layer)
        layer.data.foreach_set("pin_uv", pins)


def read_face_groups(ob: bpy.types.Object, mesh: bpy.types.Mesh | None = None) -> list[FaceGroup]:
    """Face maps (3.x) or boolean face attributes (4.x+), each a polygon list
    (``mesh``: the object's mesh or a copy of it, see :func:`edit_mesh_copies`)."""
    mesh = mesh or ob.data
    n_polygons = len(mesh.polygons)
    groups = []
    if HAS_FACE_MAPS:
        if len(mesh.face_maps) and len(ob.face_maps):
            index = _get(mesh.face_maps[0].data, "value", n_polygons, np.int32)
            for face_map in ob.face_maps:
                polygons = np.flatnonzero(index == face_map.index)
                if len(polygons):
                    groups.append(FaceGroup(f"face map '{face_map.name}'", polygons))
    for attribute in mesh.attributes:
        if attribute.domain != "FACE" or attribute.data_type != "BOOLEAN":
            continue
        if attribute.name.startswith(".") or attribute.name in NOT_FACE_GROUPS:
            continue
        if HAS_FACE_MAPS:
            continue  # 3.x: face maps are the groups (attributes there are rare)
        mask = _get(attribute.data, "value", n_polygons, bool)
        if mask.any():
            groups.append(FaceGroup(f"face attribute '{attribute.name}'", np.flatnonzero(mask)))
    return groups


def add_face_group(ob: bpy.types.Object, name: str, polygons) -> None:
    """Create a face group (face map in 3.x, boolean face attribute in 4.x+).

    Object Mode; used by the fixtures and tests.
    """
    mesh = ob.data
    mask = np.zeros(len(mesh.polygons), dtype=bool)
    mask[np.asarray(polygons, dtype=np.int64)] = True
    if HAS_FACE_MAPS:
        face_map = ob.face_maps.new(name=name)
        face_map.add([int(i) for i in np.flatnonzero(mask)])
    else:
        attribute = mesh.attributes.new(name, "BOOLEAN", "FACE")
        attribute.data.foreach_set("value", mask)


def read_angles(mesh: bpy.types.Mesh) -> list[dict]:
    """The angle constraints stored with the mesh (``Mesh.cuv_angles``)."""
    stored = getattr(mesh, "cuv_angles", None)
    if stored is None:
        return []
    return [
        {
            "index": i,
            "edge_a": tuple(item.edge_a),
            "edge_b": tuple(item.edge_b),
            "kind": item.kind,
            "degrees": float(item.degrees),
        }
        for i, item in enumerate(stored)
    ]


def read_mesh(
    ob: bpy.types.Object, only_selected: bool = True, uv_layer: str = "", mesh: bpy.types.Mesh | None = None
) -> MeshSnapshot:
    """Read a mesh object (Object Mode) into a :class:`MeshSnapshot`.

    :arg only_selected: include only selected polygons (else all visible ones).
    :arg uv_layer: the target UV layer's name ("" for the active layer).
    :arg mesh: read this copy of the object's mesh (:func:`edit_mesh_copies`)
       instead of ``ob.data``.
    """
    mesh = mesh or ob.data
    n_vertices = len(mesh.vertices)
    n_polygons = len(mesh.polygons)
    n_edges = len(mesh.edges)
    n_loops = len(mesh.loops)

    include = ~_flags(mesh, "polygons", "hide")
    if only_selected:
        include &= _flags(mesh, "polygons", "select")

    mesh.calc_loop_triangles()
    n_triangles = len(mesh.loop_triangles)
    tri_polygons = _get(mesh.loop_triangles, "polygon_index", n_triangles, np.int64, np.uint32)
    keep = include[tri_polygons]
    tri_vertices = _get(mesh.loop_triangles, "vertices", 3 * n_triangles, np.int64, np.uint32)
    tri_loops = _get(mesh.loop_triangles, "loops", 3 * n_triangles, np.int64, np.uint32)

    layer = target_uv_layer(mesh, uv_layer)
    # In Edit Mode (after update_from_editmode, for the tag list) the UV
    # layers read as empty: tags only, no UVs or pins.
    uvs_readable = layer is not None and not mesh.is_editmode
    loop_pin = read_loop_pins(mesh, layer if uvs_readable else None)
    # The layer's UVs place the pins; without pins they are not needed
    # (bunny00's 226k loops: 2.5 ms).
    loop_uv = _uv_values(mesh, layer) if uvs_readable and loop_pin.any() else None

    return MeshSnapshot(
        name=ob.name,
        positions=_get(mesh.vertices, "co", 3 * n_vertices, np.float64, np.float32).reshape(-1, 3),
        edge_vertices=_get(mesh.edges, "vertices", 2 * n_edges, np.int64, np.uint32).reshape(-1, 2),
        edge_seam=_flags(mesh, "edges", "use_seam"),
        edge_sharp=_flags(mesh, "edges", "use_edge_sharp"),
        edge_constraint=_int_attribute(mesh, EDGE_CONSTRAINT_ATTRIBUTE, "EDGE", n_edges),
        face_region=_int_attribute(mesh, FACE_REGION_ATTRIBUTE, "FACE", n_polygons),
        face_groups=read_face_groups(ob, mesh),
        polygons=np.flatnonzero(include).astype(np.int32),
        tri_vertices=tri_vertices.reshape(-1, 3)[keep],
        tri_loops=tri_loops.reshape(-1, 3)[keep],
        tri_polygons=tri_polygons[keep],
        uv_layer=layer.name if layer is not None else (uv_layer or None),
        loop_uv=loop_uv,
        loop_pin=loop_pin,
        angles=read_angles(mesh),
        n_loops=n_loops,
    )


def read_edge_selection(mesh: bpy.types.Mesh) -> np.ndarray:
    """(E,) bool: the selected edges (Object Mode)."""
    return _flags(mesh, "edges", "select")


def read_loop_uvs(mesh: bpy.types.Mesh, name: str = "") -> np.ndarray | None:
    """The target UV layer as a (loops, 2) float32 array, or None without one."""
    layer = target_uv_layer(mesh, name)
    if layer is None:
        return None
    return _uv_values(mesh, layer)


def write_corner_uvs(
    mesh: bpy.types.Mesh, corner_loops: np.ndarray, uv: np.ndarray, name: str = ""
) -> str:
    """Write per-corner UVs into the target UV layer (created if missing).

    Loops not listed in ``corner_loops`` keep their UVs. Call only with
    finite values and where the layer can be added
    (:func:`missing_uv_layer_problem`): this is the single place the add-on
    writes UVs.

    :arg corner_loops: (m, 3) Blender loop indices.
    :arg uv: (m, 3, 2) UVs of those corners.
    :arg name: the layer's name ("" for the active layer, or "UVMap" when
       the mesh has none); a new layer becomes active only when the mesh had
       no active layer.
    :return: the name of the layer written.
    """
    assert np.isfinite(uv).all(), "non-finite UVs must be rejected before writing"
    layer = target_uv_layer(mesh, name)
    if layer is None:
        layer = mesh.uv_layers.new(name=name or DEFAULT_UV_LAYER_NAME)
        if layer is None:
            raise RuntimeError(missing_uv_layer_problem(mesh, name) or "cannot add a UV layer")
        if mesh.uv_layers.active is None or not name:
            mesh.uv_layers.active = layer
    loops = corner_loops.reshape(-1)
    written = np.zeros(len(mesh.loops), dtype=bool)
    written[loops] = True
    # Every loop written (all faces unwrapped): nothing of the layer to keep.
    if written.all():
        loop_uvs = np.empty((len(mesh.loops), 2), dtype=np.float32)
    else:
        loop_uvs = _uv_values(mesh, layer)
    loop_uvs[loops] = uv.reshape(-1, 2)
    _set_uv_values(mesh, layer, loop_uvs)
    mesh.update()
    return layer.name


def write_flipped(mesh: bpy.types.Mesh, polygons: np.ndarray, flipped: np.ndarray) -> None:
    """Store the flip state of the unwrapped polygons in the ``cuv_flipped`` attribute.

    :arg polygons: the polygons that were unwrapped, each once (others keep their value).
    :arg flipped: the polygons among them with a flipped triangle.
    """
    attribute = _attribute(mesh, FLIPPED_ATTRIBUTE, "FACE", "BOOLEAN")
    if attribute is None:
        if FLIPPED_ATTRIBUTE in mesh.attributes:
            mesh.attributes.remove(mesh.attributes[FLIPPED_ATTRIBUTE])
        attribute = mesh.attributes.new(FLIPPED_ATTRIBUTE, "BOOLEAN", "FACE")
    polygons = np.asarray(polygons, dtype=np.int64)
    # Every polygon unwrapped (the usual case): nothing of the old values to keep.
    if len(polygons) == len(mesh.polygons):
        values = np.zeros(len(mesh.polygons), dtype=bool)
    else:
        values = _get(attribute.data, "value", len(mesh.polygons), bool)
        values[polygons] = False
    values[np.asarray(flipped, dtype=np.int64)] = True
    attribute.data.foreach_set("value", values)


def read_flipped(mesh: bpy.types.Mesh) -> np.ndarray:
    """Polygons marked in ``cuv_flipped`` (empty without the attribute)."""
    attribute = _attribute(mesh, FLIPPED_ATTRIBUTE, "FACE", "BOOLEAN")
    if attribute is None:
        return np.zeros(0, dtype=np.int64)
    return np.flatnonzero(_get(attribute.data, "value", len(mesh.polygons), bool))


def has_non_uniform_scale(ob: bpy.types.Object) -> bool:
    """True when the object's world scale differs between axes (UVs ignore it)."""
    scale = [abs(s) for s in ob.matrix_world.to_scale()]
    return max(scale) > (1.0 + 1e-6) * min(scale)


def call_operator(idname: str, **properties) -> set:
    """Run a Blender operator (``"object.mode_set"``) from inside this add-on's.

    ``bpy.ops`` re-evaluates the view layer before and after every call
    (``bpy/ops.py``), and the unwrap's own call is wrapped the same way (or,
    from the UI, followed by Blender's own update): the evaluations in
    between are redone after it. Without them the unwrap took 3% less on
    bear (27k faces) and 5% less on bunny00 (75k). So the operator is called
    as the wrapper calls it (:func:`call_operator_directly`), else through
    the wrapper.
    """
    result = call_operator_directly(idname, properties)
    if result is not None:
        return result
    module, name = idname.split(".")
    return getattr(getattr(bpy.ops, module), name)(**properties)


def call_operator_directly(idname: str, properties: dict) -> set | None:
    """``_bpy.ops.call``, the call inside ``bpy.ops``, with the arguments of
    this Blender (4.0 dropped the context dictionary); None where that call
    is missing or takes other arguments."""
    try:
        from _bpy import ops as blender_ops
    except ImportError:
        return None
    try:
        if bpy.app.version >= (4, 0, 0):
            return blender_ops.call(idname, properties)
        return blender_ops.call(idname, None, properties)
    except TypeError:
        return None


@contextlib.contextmanager
def object_mode(context: bpy.types.Context):
    """Leave Edit Mode (every object in it, in one switch) and come back after.

    Mesh arrays are only current outside Edit Mode, and each mode switch
    costs a full mesh conversion, so this switches once for all objects.
    The same objects are in Edit Mode afterwards, with the same active
    object and object selection. (:func:`edit_mesh_copies` needs it only
    where its copies cannot go back.)
    """
    if context.mode != "EDIT_MESH":
        yield
        return
    in_mode = list(context.objects_in_mode)
    active = context.view_layer.objects.active
    call_operator("object.mode_set", mode="OBJECT", toggle=False)
    try:
        yield
    finally:
        # Entering Edit Mode takes the selected objects: select exactly the
        # ones that were in it, then restore the object selection.
        selected = [ob for ob in context.view_layer.objects if ob.select_get()]
        for ob in context.view_layer.objects:
            ob.select_set(ob in in_mode)
        context.view_layer.objects.active = active
        call_operator("object.mode_set", mode="EDIT", toggle=False)
        for ob in context.view_layer.objects:
            ob.select_set(ob in selected)


# Above this many faces (all objects together) the unwrap leaves Edit Mode
# as before: the edit BMesh that stays through the solve, with the copy,
# costs about 0.86 KB a face (a 1M-face grid: peak 2.85 against 1.99 GB
# through the operator), and there it saved no time (9.4-12.5 against
# 8.9-11.0 s over three calls); at 300k it saved 0.01-0.52 s of 2.6-2.8 s
# (three calls) for 0.25 GB more.
MAX_FACES_KEPT_IN_EDIT_MODE = 400_000


@contextlib.contextmanager
def edit_mesh_copies(context: bpy.types.Context, objects):
    """Meshes to read and write in bulk while ``objects`` are in Edit Mode,
    {object: mesh}; :func:`load_edit_mesh` makes a written one the object's
    edit mesh.

    In Edit Mode the mesh arrays are stale and the UV layers read as empty.
    Each mesh is a temporary copy taken after ``update_from_editmode``
    (``Object.to_mesh``: outside ``bpy.data``, so undo stays Edit Mode's own
    step; a ``Mesh.copy()`` made every unwrap a whole-file undo step). That
    costs less than leaving Edit Mode and coming back (the medians of 12,
    the depsgraph's updates included: bunny00, 75k faces, 0.116 against
    0.140 s; armadillo, 52k, 0.077 against 0.102 s) and leaves modes,
    selection and the active object alone.

    Otherwise (:func:`_copies_can_go_back`) this leaves Edit Mode instead
    (:func:`object_mode`) and yields the objects' own meshes.
    """
    if not _copies_can_go_back(objects):
        with object_mode(context):
            yield {ob: ob.data for ob in objects}
        return
    copies = {}
    try:
        for ob in objects:
            ob.update_from_editmode()
            copies[ob] = ob.to_mesh(preserve_all_data_layers=True)
        yield copies
    finally:
        for ob in copies:
            ob.to_mesh_clear()


def _copies_can_go_back(objects) -> bool:
    """Whether :func:`edit_mesh_copies` can stay in Edit Mode: every object
    is still in it (a modal unwrap writes after its solve, when the user may
    have left), the faces are at most ``MAX_FACES_KEPT_IN_EDIT_MODE``, and
    no script holds a ``bmesh.from_edit_mesh`` of them. Loading clears the
    edit BMesh, which (3.4) seems to drop the BMesh's link to its Python
    object: one that a script still held outlived the BMesh, and Blender
    crashed when it was released. ``from_edit_mesh`` hands out one object
    per edit mesh, so it is held when references other than this
    function's two (its name and ``getrefcount``'s argument) exist."""
    import sys

    import bmesh

    faces = 0
    for ob in objects:
        if not ob.data.is_editmode:
            return False
        bm = bmesh.from_edit_mesh(ob.data)
        if sys.getrefcount(bm) > 2:
            return False
        faces += len(bm.faces)
    return faces <= MAX_FACES_KEPT_IN_EDIT_MODE


def load_edit_mesh(ob: bpy.types.Object, mesh: bpy.types.Mesh) -> None:
    """Make ``mesh`` (from :func:`edit_mesh_copies`) the object's edit mesh.

    What Edit Mode keeps in the mesh (selection, the active face, hidden
    elements, shape keys) comes back with it, and the shape key being
    edited gives the positions, as on entering Edit Mode (without it the
    basis showed while another key was edited). Clearing the BMesh also
    empties its select mode, so that is put back.
    """
    if mesh == ob.data:  # written outside Edit Mode
        return
    import bmesh

    bm = bmesh.from_edit_mesh(ob.data)
    select_mode = bm.select_mode
    bm.clear()
    bm.from_mesh(mesh, use_shape_key=True, shape_key_index=ob.active_shape_key_index)
    bm.select_mode = select_mode
    bmesh.update_edit_mesh(ob.data, loop_triangles=True, destructive=True)


# Before 3.5, the packer's ``rotate`` turns each island by the angle that
# fits the convex hull of its UVs into the smallest box, then upright (read
# in 3.4's uvedit_islands.c, checked by tests/blender): the add-on does that
# itself from each island's border (solve._turned_for_packer) and packs
# without rotating. Later packers search rotations of their own.
PACKER_TURNS_BY_BOX_FIT = bpy.app.version < (3, 5)

# From 3.6 the packer packs the islands' exact shapes unless told otherwise
# (shape_method CONCAVE): in 5.0.1, 1.8-8.3 s on meshes of Smart UV Project's
# islands that Blender's own Unwrap packs in 1-10 ms, by bounding boxes, as
# here (the same layout, measured on rotor and fandisk).
PACKER_SHAPE = {"shape_method": "AABB"} if bpy.app.version >= (3, 6) else {}


def box_fit_angle(points: list) -> float:
    """The packer's own fit: the angle that turns ``points`` (2D) into the
    smallest axis-aligned box around them."""
    import mathutils

    return mathutils.geometry.box_fit_2d(points)


def pack_islands(
    context: bpy.types.Context,
    margin: float,
    rotate: bool = True,
    uv_layers: dict[bpy.types.Mesh, str] | None = None,
) -> bool:
    """Run Blender's island packer on the selected faces (Edit Mode).

    Works in ``blender -b``: the packer needs no UV editor. Without UV sync
    selection, 3.4's packer takes only UVs selected in the UV editor (none on
    a new layer), so sync selection is switched on for the call: then it packs
    the selected faces of every object in Edit Mode, together. The packer
    works on the active UV layer, so each mesh's target layer is made active
    for the call.

    :arg uv_layers: the layer to pack, per mesh (None: the active ones).
    :return: True when the packer ran.
    """
    tool_settings = context.scene.tool_settings
    sync = tool_settings.use_uv_select_sync
    tool_settings.use_uv_select_sync = True
    active = {}
    for mesh, name in (uv_layers or {}).items():
        layer = mesh.uv_layers.get(name)
        if layer is not None and mesh.uv_layers.active != layer:
            active[mesh] = mesh.uv_layers.active.name
            mesh.uv_layers.active = layer
    try:
        result = call_operator("uv.pack_islands", rotate=rotate, margin=margin, **PACKER_SHAPE)
    finally:
        tool_settings.use_uv_select_sync = sync
        for mesh, name in active.items():
            mesh.uv_layers.active = mesh.uv_layers[name]
    return "FINISHED" in result


def selected_faces(context: bpy.types.Context) -> dict[bpy.types.Mesh, np.ndarray]:
    """The selected polygons of each mesh in Edit Mode."""
    import bmesh

    out = {}
    for ob in context.objects_in_mode_unique_data:
        if ob.type != "MESH":
            continue
        bm = bmesh.from_edit_mesh(ob.data)
        out[ob.data] = np.array([f.index for f in bm.faces if f.select], dtype=np.int64)
    return out


def select_only(
    context: bpy.types.Context,
    faces: dict[bpy.types.Mesh, np.ndarray] | None = None,
    edges: dict[bpy.types.Mesh, np.ndarray] | None = None,
    vertices: dict[bpy.types.Mesh, np.ndarray] | None = None,
) -> None:
    """In Edit Mode, make the given elements the whole selection.

    Meshes not named are deselected too. Faces select their edges and
    vertices; edges their vertices.
    """
    import bmesh

    faces, edges, vertices = faces or {}, edges or {}, vertices or {}
    for ob in context.objects_in_mode_unique_data:
        if ob.type != "MESH":
            continue
        mesh = ob.data
        bm = bmesh.from_edit_mesh(mesh)
        for sequence in (bm.faces, bm.edges, bm.verts):
            for element in sequence:
                element.select_set(False)
        for sequence, chosen in (
            (bm.verts, vertices.get(mesh)),
            (bm.edges, edges.get(mesh)),
            (bm.faces, faces.get(mesh)),
        ):
            if chosen is None or len(chosen) == 0:
                continue
            sequence.ensure_lookup_table()
            for index in np.asarray(chosen, dtype=np.int64).tolist():
                if 0 <= index < len(sequence):
                    sequence[index].select_set(True)
        bm.select_flush_mode()
        bmesh.update_edit_mesh(mesh, loop_triangles=False, destructive=False)


def select_only_faces(context: bpy.types.Context, faces: dict[bpy.types.Mesh, np.ndarray]) -> None:
    """In Edit Mode, make the given polygons the whole face selection."""
    select_only(context, faces=faces)


def ensure_select_mode(
    context: bpy.types.Context, edges: bool = False, faces: bool = False
) -> None:
    """Turn on edge (or face) select mode so a selection of that kind is visible."""
    mode = list(context.scene.tool_settings.mesh_select_mode)
    if edges and not (mode[1] or mode[0]):
        mode[1] = True
    if faces and not mode[2] and not (mode[0] or mode[1]):
        mode[2] = True
    context.scene.tool_settings.mesh_select_mode = mode


# --- edit-mode tags (bmesh layers; the mark operators) ---------------------------


def edit_int_layer(bm, domain: str, name: str, create: bool = True):
    """The bmesh INT layer ``name`` on edges or faces (created when asked)."""
    layers = (bm.edges if domain == "EDGE" else bm.faces).layers.int
    layer = layers.get(name)
    if layer is None and create:
        layer = layers.new(name)
    return layer

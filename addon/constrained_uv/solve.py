# SPDX-License-Identifier: GPL-2.0-or-later
"""The unwrap itself: read -> cut -> tags -> ``cuv_native.unwrap`` -> lay out -> write.

No ``bpy.types`` classes here, so the operator, the tests and the batch
script share one code path. Writes are all-or-nothing: every object is
solved and checked first, and UVs are written only when all succeeded, so
a failure leaves every mesh untouched (an operator that returns CANCELLED
pushes no undo step, so a partial write could not be undone).

Scale: the solver works in 3D units. Islands without pins are laid out side
by side and scaled into the UV square (then packed by Blender's packer if
asked). An island with pins keeps the texel density its faces have now
(``tags.island_uv_scale``): the pins go to the solver divided by that scale
and the result comes back multiplied by it, so pinned UVs stay where they
are; such islands are neither moved by the layout nor packed.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import bpy
import numpy as np

from . import cut as cutting
from . import layout, mesh_data, messages, native, tags


@dataclass
class Settings:
    """What the operator's options control; defaults match the operator's."""

    max_iterations: int = 40  # re-weighting iterations against flipped triangles
    pack_islands: bool = True  # run Blender's packer after the row layout
    margin: float = 0.001  # space between islands, in UV units
    only_selected: bool = True  # unwrap selected faces only (else all visible)
    uv_map: str = ""  # target UV layer ("" = the active one, created if missing)
    sharp_edges: str = "AUTO"  # AUTO (lines, circles), SHAPE, IGNORE
    face_groups: bool = True  # face maps / boolean face attributes -> regions
    use_marked: bool = True  # Mark Line / Circle / Keep Shape / Region tags
    use_angles: bool = True  # angle constraints stored with the mesh
    align_to_axes: bool = False  # lines without an axis become horizontal / vertical
    use_pins: bool = True  # pinned UVs stay put

    def tag_options(self) -> tags.TagOptions:
        return tags.TagOptions(
            sharp_edges=self.sharp_edges,
            face_groups=self.face_groups,
            use_marked=self.use_marked,
            use_angles=self.use_angles,
            align_to_axes=self.align_to_axes,
            use_pins=self.use_pins,
        )


@dataclass
class ConstraintOutcome:
    """One constraint as the solver measured it on the UVs."""

    name: str  # "sharp chain through vertices 12..40 (line)"
    type: str
    residual: float
    satisfied: bool


@dataclass
class ObjectOutcome:
    """What happened to one mesh."""

    name: str  # object name
    mesh: bpy.types.Mesh
    faces: int  # polygons unwrapped
    triangles: int
    islands: int
    flipped_faces: np.ndarray  # polygon indices with a flipped triangle, ascending
    polygons: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    pinned_polygons: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    constraints: list[ConstraintOutcome] = field(default_factory=list)
    uv_layer: str = ""
    seconds: float = 0.0  # solver time (cuv_native.unwrap, both passes)
    timings: dict[str, float] = field(default_factory=dict)  # the solver's stage timings

    @property
    def unmet(self) -> list[ConstraintOutcome]:
        return [c for c in self.constraints if not c.satisfied]


@dataclass
class Outcome:
    """The result of one unwrap call over one or more objects."""

    objects: list[ObjectOutcome] = field(default_factory=list)
    error: str | None = None  # set when nothing was written
    # What the error names, per mesh: (faces, edges, vertices) Blender indices.
    error_selection: dict = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)  # warnings that did not stop the unwrap
    seconds: float = 0.0  # wall time of the whole call
    # Some line has an absolute U / V direction: the packer must not rotate.
    axis_aligned: bool = False

    @property
    def ok(self) -> bool:
        return self.error is None

    @property
    def faces(self) -> int:
        return sum(o.faces for o in self.objects)

    @property
    def islands(self) -> int:
        return sum(o.islands for o in self.objects)

    @property
    def flipped(self) -> int:
        return sum(len(o.flipped_faces) for o in self.objects)

    @property
    def constraint_count(self) -> int:
        return sum(len(o.constraints) for o in self.objects)

    @property
    def unmet(self) -> list[tuple[str, ConstraintOutcome]]:
        return [(o.name, c) for o in self.objects for c in o.unmet]

    def summary(self) -> str:
        text = f"Unwrapped {self.faces} faces in {self.islands} islands, {self.flipped} flipped"
        if self.constraint_count:
            met = self.constraint_count - len(self.unmet)
            text += f"; {met} of {self.constraint_count} constraints met"
        return text

    def unmet_reports(self) -> list[str]:
        return [f"{name}: {c.name} not met (residual {c.residual:.2g})" for name, c in self.unmet]


def solver_options(settings: Settings) -> dict:
    """The ``options`` dict passed to ``cuv_native.unwrap``."""
    return {"max_iterations": int(settings.max_iterations)}


def _failure(ob, text: str, selection: messages.Selection | None) -> Outcome:
    outcome = Outcome(error=f"{ob.name}: {text}")
    if selection:
        outcome.error_selection[ob.data] = (
            sorted(selection.faces),
            sorted(selection.edges),
            sorted(selection.vertices),
        )
    return outcome


@dataclass
class _Solved:
    ob: object
    snapshot: mesh_data.MeshSnapshot
    cut: cutting.Cut
    cset: tags.ConstraintSet
    result: dict
    seconds: float


def _solve_object(cuv, ob, settings: Settings, notes: list[str]):
    """Solve one object; returns ``_Solved``, None (nothing to do) or an error Outcome."""
    snapshot = mesh_data.read_mesh(ob, settings.only_selected, settings.uv_map)
    if len(snapshot.tri_vertices) == 0:
        return None
    if mesh_data.has_non_uniform_scale(ob):
        notes.append(f"{ob.name}: object has non-uniform scale; unwrapped its unscaled mesh")
    n_vertices = len(snapshot.positions)
    seam_keys = cutting.edge_keys(snapshot.edge_vertices[snapshot.edge_seam], n_vertices)
    cut = cutting.cut_along_seams(snapshot.tri_vertices, n_vertices, seam_keys)
    try:
        cset = tags.build(snapshot, cut, settings.tag_options())
    except tags.TagError as error:
        selection = messages.Selection()
        if error.origin is not None:
            selection.add_origin(error.origin)
        return _failure(ob, str(error), selection)
    notes.extend(f"{ob.name}: {note}" for note in cset.notes)

    positions = np.ascontiguousarray(snapshot.positions[cut.copy_vertex])
    triangles = np.ascontiguousarray(cut.triangles)
    seams = np.zeros((0, 2), dtype=np.int32)
    options = solver_options(settings)
    translator = messages.Translator(snapshot, cut, cset.origins)
    start = time.perf_counter()
    try:
        constraints = cset.constraints
        if cset.needs_first_pass:
            first = [
                c
                for i, c in enumerate(cset.constraints)
                if i not in {index for index, _ in cset.angles}
            ]
            kept = [i for i in range(len(cset.constraints)) if i not in {a for a, _ in cset.angles}]
            translator.origins = [cset.origins[i] for i in kept]
            result = cuv.unwrap(positions, triangles, seams, first, options)
            copy_uv = np.zeros((len(positions), 2))
            copy_uv[cut.copy_of_corner] = np.asarray(result["uv"]).reshape(-1, 2)
            constraints = tags.second_pass(cset, cut, copy_uv, positions)
            translator.origins = cset.origins
        result = cuv.unwrap(positions, triangles, seams, constraints, options)
    except (cuv.InputError, cuv.SolverError) as error:
        text, selection = translator.translate(str(error))
        return _failure(ob, text, selection)
    cset.constraints = constraints
    return _Solved(ob, snapshot, cut, cset, result, time.perf_counter() - start)


def unwrap_meshes(objects, settings: Settings, progress=None) -> Outcome:
    """Unwrap the selected faces of each object's mesh (Object Mode).

    :arg objects: mesh objects, each mesh listed once.
    :arg progress: called with (done, total) after each object, or None.
    :return: an Outcome; UVs were written (into each mesh's target layer,
       created if missing) exactly when ``outcome.ok``.
    """
    try:
        cuv = native.load()
    except native.NativeUnavailable as error:
        return Outcome(error=str(error))

    notes: list[str] = []
    solved: list[_Solved] = []
    for done, ob in enumerate(objects):
        item = _solve_object(cuv, ob, settings, notes)
        if isinstance(item, Outcome):
            item.notes = notes
            return item
        if item is not None:
            solved.append(item)
        if progress is not None:
            progress(done + 1, len(objects))

    if not solved:
        return Outcome(error="No faces selected", notes=notes)

    uvs, islands, counts, keeps = [], [], [], []
    for s in solved:
        uv = np.array(s.result["uv"], dtype=np.float64)
        island_of_face = np.asarray(s.result["island_of_face"], dtype=np.int64)
        count = len(s.result["islands"])
        keep = np.zeros(count, dtype=bool)
        for island, scale in s.cset.island_scale.items():
            mine = s.cut.island_of_triangle == island
            uv[mine] *= scale
            keep[np.unique(island_of_face[mine])] = True
        uvs.append(uv)
        islands.append(island_of_face)
        counts.append(count)
        keeps.append(keep)
    try:
        placed = layout.shelf_layout(uvs, islands, counts, settings.margin, keeps)
    except ValueError as error:
        return Outcome(error=str(error), notes=notes)

    stored = []
    for s, uv in zip(solved, placed):
        uv32 = uv.astype(np.float32)  # what the UV layer will hold
        if not np.isfinite(uv32).all():
            return Outcome(error=f"{s.ob.name}: the solver returned non-finite UVs", notes=notes)
        # Flips as stored: the solver's list, plus any triangle that float32
        # rounding made degenerate.
        flipped = np.zeros(len(uv32), dtype=bool)
        flipped[np.asarray(s.result["flipped_faces"], dtype=np.int64)] = True
        flipped |= layout.signed_areas(uv32) <= 0.0
        stored.append((s, uv32, flipped))

    outcome = Outcome(notes=notes)
    outcome.axis_aligned = any("axis" in c for s in solved for c in s.cset.constraints)
    for s, uv32, flipped in stored:
        mesh = s.ob.data
        layer = mesh_data.write_corner_uvs(mesh, s.snapshot.tri_loops, uv32, settings.uv_map)
        flipped_polygons = np.unique(s.snapshot.tri_polygons[flipped])
        mesh_data.write_flipped(mesh, s.snapshot.polygons, flipped_polygons)
        pinned = np.isin(s.cut.island_of_triangle, list(s.cset.island_scale))
        reports = s.result.get("constraints", [])
        outcome.objects.append(
            ObjectOutcome(
                name=s.ob.name,
                mesh=mesh,
                faces=s.snapshot.face_count,
                triangles=len(s.snapshot.tri_vertices),
                islands=len(s.result["islands"]),
                flipped_faces=flipped_polygons,
                polygons=s.snapshot.polygons.astype(np.int64),
                pinned_polygons=np.unique(s.snapshot.tri_polygons[pinned]),
                constraints=[
                    ConstraintOutcome(
                        origin.name(), r["type"], float(r["residual"]), bool(r["satisfied"])
                    )
                    for origin, r in zip(s.cset.origins, reports)
                ],
                uv_layer=layer,
                seconds=s.seconds,
                timings=dict(s.result.get("timings", {})),
            )
        )
    return outcome


def unwrap_edit_mode(context: bpy.types.Context, settings: Settings) -> Outcome:
    """Unwrap the selected faces of every object in Edit Mode.

    Switches to Object Mode and back once for all objects, packs the islands
    without pins with Blender's packer when asked, and leaves the flipped
    faces (if any) as the face selection. On failure, the elements the error
    names become the selection.
    """
    start = time.perf_counter()
    objects = [ob for ob in context.objects_in_mode_unique_data if ob.type == "MESH"]
    wm = context.window_manager
    wm.progress_begin(0, max(len(objects), 1))
    try:
        with mesh_data.object_mode(context):
            outcome = unwrap_meshes(objects, settings, lambda done, _: wm.progress_update(done))
    finally:
        wm.progress_end()
    if outcome.ok:
        if settings.pack_islands:
            _pack(context, outcome, settings)
        if outcome.flipped:
            mesh_data.select_only_faces(context, {o.mesh: o.flipped_faces for o in outcome.objects})
    elif outcome.error_selection:
        meshes = outcome.error_selection
        mesh_data.select_only(
            context,
            faces={m: np.array(f) for m, (f, _, _) in meshes.items()},
            edges={m: np.array(e) for m, (_, e, _) in meshes.items()},
            vertices={m: np.array(v) for m, (_, _, v) in meshes.items()},
        )
        if any(e for _, e, _ in meshes.values()):
            mesh_data.ensure_select_mode(context, edges=True)
    outcome.seconds = time.perf_counter() - start
    return outcome


def _pack(context, outcome: Outcome, settings: Settings) -> None:
    """Blender's packer over the unwrapped faces whose islands have no pins."""
    pinned = any(len(o.pinned_polygons) for o in outcome.objects)
    if pinned:
        to_pack = {o.mesh: np.setdiff1d(o.polygons, o.pinned_polygons) for o in outcome.objects}
        if not any(len(p) for p in to_pack.values()):
            return
        mesh_data.select_only_faces(context, to_pack)
    # Rotating islands would turn U-lines into V-lines (or tilt them).
    layers = {o.mesh: o.uv_layer for o in outcome.objects}
    if not mesh_data.pack_islands(
        context, settings.margin, rotate=not outcome.axis_aligned, uv_layers=layers
    ):
        outcome.notes.append("Blender's island packer did not run; islands left in rows")
    if pinned:
        mesh_data.select_only_faces(context, {o.mesh: o.polygons for o in outcome.objects})

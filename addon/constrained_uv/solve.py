# SPDX-License-Identifier: GPL-2.0-or-later
"""The unwrap itself: gather -> ``cuv_native.unwrap`` -> lay out -> write.

No ``bpy.types`` classes here, so the operator, the tests and headless
scripts share one code path. Writes are all-or-nothing: every object is
solved and checked first, and UVs are written only when all succeeded, so
a failure leaves every mesh untouched (an operator that returns CANCELLED
pushes no undo step, so a partial write could not be undone).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import bpy
import numpy as np

from . import layout, mesh_data, native


@dataclass
class Settings:
    """What the operator's options control; defaults match the operator's."""

    max_iterations: int = 40  # re-weighting iterations against flipped triangles
    pack_islands: bool = True  # run Blender's packer after the row layout
    margin: float = 0.001  # space between islands, in UV units
    only_selected: bool = True  # unwrap selected faces only (else all visible)


@dataclass
class ObjectOutcome:
    """What happened to one mesh."""

    name: str  # object name
    mesh: bpy.types.Mesh
    faces: int  # polygons unwrapped
    triangles: int
    islands: int
    flipped_faces: np.ndarray  # polygon indices with a flipped triangle, ascending
    uv_layer: str = ""
    seconds: float = 0.0  # solver time (cuv_native.unwrap)
    timings: dict[str, float] = field(default_factory=dict)  # the solver's stage timings


@dataclass
class Outcome:
    """The result of one unwrap call over one or more objects."""

    objects: list[ObjectOutcome] = field(default_factory=list)
    error: str | None = None  # set when nothing was written
    notes: list[str] = field(default_factory=list)  # warnings that did not stop the unwrap
    seconds: float = 0.0  # wall time of the whole call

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

    def summary(self) -> str:
        return f"Unwrapped {self.faces} faces in {self.islands} islands, {self.flipped} flipped"


def solver_options(settings: Settings) -> dict:
    """The ``options`` dict passed to ``cuv_native.unwrap``."""
    return {"max_iterations": int(settings.max_iterations)}


def unwrap_meshes(objects, settings: Settings) -> Outcome:
    """Unwrap the selected faces of each object's mesh (Object Mode).

    :arg objects: mesh objects, each mesh listed once.
    :return: an Outcome; UVs were written (into each mesh's active layer,
       created if missing) exactly when ``outcome.ok``. The UVs fill the
       0..1 square, islands side by side in rows.
    """
    try:
        cuv = native.load()
    except native.NativeUnavailable as error:
        return Outcome(error=str(error))

    outcome = Outcome()
    solved = []
    for ob in objects:
        selection = mesh_data.read_selection(ob.data, settings.only_selected)
        if len(selection.triangles) == 0:
            continue
        if mesh_data.has_non_uniform_scale(ob):
            outcome.notes.append(
                f"{ob.name}: object has non-uniform scale; unwrapped its unscaled mesh"
            )
        start = time.perf_counter()
        try:
            result = cuv.unwrap(
                selection.vertices,
                selection.triangles,
                selection.seams,
                [],
                solver_options(settings),
            )
        except (cuv.InputError, cuv.SolverError) as error:
            return Outcome(error=f"{ob.name}: {error}")
        seconds = time.perf_counter() - start
        solved.append((ob, selection, result, seconds))

    if not solved:
        return Outcome(error="No faces selected")

    try:
        placed = layout.shelf_layout(
            [np.asarray(r["uv"], dtype=np.float64) for _, _, r, _ in solved],
            [np.asarray(r["island_of_face"], dtype=np.int64) for _, _, r, _ in solved],
            [len(r["islands"]) for _, _, r, _ in solved],
            settings.margin,
        )
    except ValueError as error:
        return Outcome(error=str(error))

    stored = []
    for (ob, selection, result, seconds), uv in zip(solved, placed):
        uv32 = uv.astype(np.float32)  # what the UV layer will hold
        if not np.isfinite(uv32).all():
            return Outcome(error=f"{ob.name}: the solver returned non-finite UVs")
        # Flips as stored: the solver's list, plus any triangle that float32
        # rounding made degenerate.
        flipped = np.zeros(len(uv32), dtype=bool)
        flipped[np.asarray(result["flipped_faces"], dtype=np.int64)] = True
        flipped |= layout.signed_areas(uv32) <= 0.0
        stored.append((ob, selection, result, seconds, uv32, flipped))

    for ob, selection, result, seconds, uv32, flipped in stored:
        layer = mesh_data.write_corner_uvs(ob.data, selection.corner_loops, uv32)
        outcome.objects.append(
            ObjectOutcome(
                name=ob.name,
                mesh=ob.data,
                faces=selection.face_count,
                triangles=len(selection.triangles),
                islands=len(result["islands"]),
                flipped_faces=np.unique(selection.triangle_polygons[flipped]),
                uv_layer=layer,
                seconds=seconds,
                timings=dict(result.get("timings", {})),
            )
        )
    return outcome


def unwrap_edit_mode(context: bpy.types.Context, settings: Settings) -> Outcome:
    """Unwrap the selected faces of every object in Edit Mode.

    Switches to Object Mode and back once for all objects, packs the islands
    with Blender's packer when asked, and leaves the flipped faces (if any)
    as the face selection.
    """
    start = time.perf_counter()
    objects = [ob for ob in context.objects_in_mode_unique_data if ob.type == "MESH"]
    with mesh_data.object_mode(context):
        outcome = unwrap_meshes(objects, settings)
    if outcome.ok:
        if settings.pack_islands and not mesh_data.pack_islands(context, settings.margin):
            outcome.notes.append("Blender's island packer did not run; islands left in rows")
        if outcome.flipped:
            mesh_data.select_only_faces(
                context, {o.mesh: o.flipped_faces for o in outcome.objects}
            )
    outcome.seconds = time.perf_counter() - start
    return outcome

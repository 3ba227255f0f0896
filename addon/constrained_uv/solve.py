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
are; such islands are neither moved by the layout nor packed. Two pins or
more fix the island's scale themselves (the solver fits the whole map to
them, as Blender's own unwrap does), so there the density is only the
units the solver works in.
"""

from __future__ import annotations

import collections
import os
import time
from dataclasses import dataclass, field

import bpy
import numpy as np

from . import cut as cutting
from . import layout, mesh_data, messages, native, tags


def physical_memory_bytes() -> int:
    """The machine's RAM (0 when unknown): /proc/meminfo, else sysconf."""
    try:
        with open("/proc/meminfo", encoding="ascii") as handle:
            for line in handle:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, OSError, ValueError):
        return 0


def default_memory_limit_gb() -> float:
    """75% of the RAM, in GB (one decimal), so a solve fails with a message
    before the machine swaps; 0 (no limit) when the RAM is unknown."""
    return round(0.75 * physical_memory_bytes() / 1e9, 1)


@dataclass
class Settings:
    """What the operator's options control; defaults match the operator's."""

    max_iterations: int = 40  # most re-weighting iterations against flipped triangles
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
    # The solver refuses (before allocating) what would need more (0: no limit).
    memory_limit_gb: float = field(default_factory=lambda: default_memory_limit_gb())
    minimize_distortion: bool = False  # refine every island, not only those left with flips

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
    cancelled: bool = False  # the user cancelled the solve (error is "Cancelled")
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
    options = {"max_iterations": int(settings.max_iterations),
               "minimize_distortion": bool(settings.minimize_distortion)}
    if settings.memory_limit_gb > 0:
        options["memory_limit_mb"] = float(settings.memory_limit_gb) * 1000.0
    return options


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


@dataclass
class _Prepared:
    """One object's solver input, read from Blender (no bpy needed to solve it)."""

    ob: object
    snapshot: mesh_data.MeshSnapshot
    cut: cutting.Cut
    cset: tags.ConstraintSet
    positions: np.ndarray
    triangles: np.ndarray
    seams: np.ndarray
    options: dict
    translator: messages.Translator


def _prepare_object(ob, mesh, settings: Settings, notes: list[str], cuv):
    """Read one object (from ``mesh``: its mesh or a copy) and cut it
    (``cuv``: the native module); returns ``_Prepared``, None (nothing to
    do) or an error Outcome."""
    snapshot = mesh_data.read_mesh(ob, settings.only_selected, settings.uv_map, mesh)
    if len(snapshot.tri_vertices) == 0:
        return None
    if mesh_data.has_non_uniform_scale(ob):
        notes.append(f"{ob.name}: object has non-uniform scale; unwrapped its unscaled mesh")
    n_vertices = len(snapshot.positions)
    cut = cutting.cut_along_seams(
        snapshot.tri_vertices,
        n_vertices,
        snapshot.edge_vertices[snapshot.edge_seam],
        cuv.cut_corners,
        cuv.split_chains,
    )
    try:
        cset = tags.build(snapshot, cut, settings.tag_options())
    except tags.TagError as error:
        selection = messages.Selection()
        if error.origin is not None:
            selection.add_origin(error.origin)
        return _failure(ob, str(error), selection)
    notes.extend(f"{ob.name}: {note}" for note in cset.notes)
    return _Prepared(
        ob=ob,
        snapshot=snapshot,
        cut=cut,
        cset=cset,
        positions=np.ascontiguousarray(snapshot.positions[cut.copy_vertex]),
        triangles=np.ascontiguousarray(cut.triangles),
        seams=np.zeros((0, 2), dtype=np.int32),
        options=solver_options(settings),
        translator=messages.Translator(snapshot, cut, cset.origins),
    )


# How many times one object's unwrap may run again after leaving
# sharp-default constraints free. Each run stops where it fails, but names
# every fault it found on the way (the error's ``also``): all of them are
# left free before the next.
MAX_RUNS_LEAVING_FREE = 16


def _solve_prepared(cuv, p: _Prepared, cancel=None, notes: list[str] | None = None):
    """Run the solver on one prepared object (any thread: no bpy here).

    The sharp-edge default's constraints (not the marks) give way, each
    with a note, where they cannot hold (``_solve_leaving_free``) and where
    an island keeps flipped faces with them: edges are marked sharp for
    shading as often as for the UVs. Where an island keeps flipped faces,
    the lines through the faces about the flipped ones, then all the
    island's, come off the axes Align to Axes gave them; then its sharp
    chains are left free the same way, each step kept if the unwrap after
    it flips fewer faces (``_GIVING_WAY``).

    :arg cancel: a ``cuv_native.CancelToken`` or None.
    :arg notes: receives what was left free.
    :return: ``_Solved``, or an error Outcome (``cancelled`` set when cancelled).
    """
    extra = {} if cancel is None else {"cancel": cancel}
    # Every run below solves the same mesh: an island whose constraints a
    # run did not change is not solved again (cuv_native.IslandCache).
    # Without constraints there is one run, and no key to pay for (bunny00's
    # 75k faces: 5-8 ms).
    if p.cset.constraints:
        extra["cache"] = cuv.IslandCache()
    notes = [] if notes is None else notes
    start = time.perf_counter()
    solved = _solve_leaving_free(cuv, p, p.cset, extra, notes)
    if isinstance(solved, Outcome):
        return solved
    result, cset = solved
    for give_way in _GIVING_WAY:
        way = give_way(p, cset, result)
        if way is None:
            continue
        changed, what = way
        notes_again: list[str] = []
        again = _solve_leaving_free(cuv, p, changed, extra, notes_again)
        if isinstance(again, Outcome) and again.cancelled:
            return again
        before = len(result["flipped_faces"])
        if not isinstance(again, Outcome) and len(again[0]["flipped_faces"]) < before:
            notes.append(f"{p.ob.name}: {what(before, len(again[0]['flipped_faces']))}")
            notes.extend(notes_again)
            result, cset = again
    return _Solved(p.ob, p.snapshot, p.cut, cset, result, time.perf_counter() - start)


def _solve_leaving_free(cuv, p: _Prepared, cset: tags.ConstraintSet, extra: dict, notes: list[str]):
    """The unwrap with ``cset``; the sharp-default constraints that cannot
    hold are left free (a note each) and the unwrap runs again without
    them, up to MAX_RUNS_LEAVING_FREE times. With Smart UV Project's seams
    and the edges sharper than 30 degrees marked sharp, 9 of 35 CGAL meshes
    were refused for such chains even after the tag mapping's own splits
    (tags.py). What the artist marked stays an error.

    :return: (the native result, the constraint set that it took), or an
       error Outcome.
    """
    translator = p.translator
    cancelled = getattr(cuv, "Cancelled", None)
    for run in range(MAX_RUNS_LEAVING_FREE + 1):
        try:
            # Chosen once: the runs after a failure keep the axes and senses
            # with which the solver found that the rest can hold. A first
            # solve of each run may choose others, and cost a solve a run.
            cset = _decided(cuv, p, cset, extra)
            translator.origins = cset.origins
            result = cuv.unwrap(p.positions, p.triangles, p.seams, cset.constraints, p.options, **extra)
            break
        except (cuv.InputError, cuv.SolverError) as error:
            faults = _faults(cuv, translator, error)
            held = next((fault for fault, origin in faults if origin is None), None)
            if held is not None or run == MAX_RUNS_LEAVING_FREE:
                text, selection = translator.translate(held or faults[0][0])
                return _failure(p.ob, text, selection)
            freed = []
            for fault, origin in faults:
                if not any(origin is o for o in freed):
                    freed.append(origin)
                    notes.append(f"{p.ob.name}: left {origin.name()} free: {translator.translate(fault)[0]}")
            cset = cset.without([i for i, o in enumerate(cset.origins) if any(o is f for f in freed)])
        except Exception as error:
            if cancelled is not None and isinstance(error, cancelled):
                return Outcome(error="Cancelled", cancelled=True)
            raise
    return result, cset


def _flipped_islands(p: _Prepared, result: dict):
    """The islands that kept flipped faces (cut island numbers), and a text
    naming them by a face each ("" when there are none)."""
    flipped = np.asarray(result["flipped_faces"], dtype=np.int64)
    if len(flipped) == 0:
        return np.zeros(0, dtype=np.int64), ""
    island_of_flipped = p.cut.island_of_triangle[flipped]
    islands = np.unique(island_of_flipped)
    first = [int(flipped[island_of_flipped == island][0]) for island in islands[:3].tolist()]
    faces = p.translator.faces_text(first, messages.Selection()) or "their faces"
    return islands, faces + (", ..." if len(islands) > 3 else "")


def _island_of(p: _Prepared, constraint: dict) -> int:
    """The cut island a constraint lies in."""
    copy = constraint["vertex"] if constraint["type"] == "pin" else constraint["vertices"][0]
    return int(p.cut.island_of_copy[copy])


def _in_islands(p: _Prepared, cset: tags.ConstraintSet, indices, islands) -> list[int]:
    return [i for i in indices if _island_of(p, cset.constraints[i]) in islands]


def _near_flips(p: _Prepared, cset: tags.ConstraintSet, result: dict, indices) -> list[int]:
    """Of the constraints at ``indices``, those through the faces around the
    flipped ones (those sharing a vertex with them)."""
    flipped = np.asarray(result["flipped_faces"], dtype=np.int64)
    triangles = p.triangles
    near = np.zeros(len(p.positions), dtype=bool)
    near[triangles[flipped]] = True
    near[triangles[near[triangles].any(axis=1)]] = True
    return [i for i in indices if near[cset.constraints[i]["vertices"]].any()]


def _turning_only(p: _Prepared, cset: tags.ConstraintSet, indices) -> set[int]:
    """Of the constraints at ``indices``, the lines whose axis only turns
    their island: the island's one constraint with an axis, and no pin
    there. Such an axis turns the whole map and changes nothing of its
    shape, so taking it off unflips nothing (cheese: a solve for nothing
    where an island's last line along U / V came off)."""
    axes = collections.Counter(_island_of(p, c) for c in cset.constraints if "axis" in c)
    pinned = {_island_of(p, c) for c in cset.constraints if c["type"] == "pin"}
    lone = {island for island, count in axes.items() if count == 1 and island not in pinned}
    return {i for i in indices if "axis" in cset.constraints[i] and _island_of(p, cset.constraints[i]) in lone}


def _giving_way(lines: bool, near: bool):
    """One step of what gives way where islands keep flipped faces: a
    function of (p, cset, result) to the changed set and the note that says
    so (a function of the flipped faces before and after), or None.

    :arg lines: the lines that Align to Axes turned onto U / V come off the
       axes, straight (a hole's wall on cheese, an annulus whose rims' lines
       all took V, has no map without flipped faces: the axes are chosen
       line by line); else the sharp-default constraints are left free.
    :arg near: only those through the faces about the flipped ones; else
       all of the islands' (b9_mesh with its sharp edges as seams: 6 lines
       unflip what the islands' 209 did; femur: 1 chain what 385 did).
    """

    def step(p: _Prepared, cset: tags.ConstraintSet, result: dict):
        islands, faces = _flipped_islands(p, result)
        if not len(islands):
            return None
        pool = cset.aligned if lines else [i for i, o in enumerate(cset.origins) if o.from_default]
        picked = _near_flips(p, cset, result, pool) if near else _in_islands(p, cset, pool, islands)
        if lines:
            turning = _turning_only(p, cset, picked)
            picked = [i for i in picked if i not in turning]
        if not picked:
            return None
        where = f"about the flipped triangles around {faces}" if near else f"of the island(s) around {faces}"
        if lines:
            return cset.off_axes(picked), lambda before, after: (
                f"left the {len(picked)} line(s) {where} off U / V: "
                f"along them {before} triangles stayed flipped, off them {after}"
            )
        return cset.without(picked), lambda before, after: (
            f"left the {len(picked)} sharp chain(s) {where} free: "
            f"with them {before} triangles stayed flipped, without them {after}"
        )

    return step


# What gives way, in turn, where islands keep flipped faces.
_GIVING_WAY = (
    _giving_way(lines=True, near=True),
    _giving_way(lines=True, near=False),
    _giving_way(lines=False, near=True),
    _giving_way(lines=False, near=False),
)


def _decided(cuv, p: _Prepared, cset: tags.ConstraintSet, extra: dict) -> tags.ConstraintSet:
    """``cset`` with its lines' axes and its angles' senses chosen from a
    first solve without them (``tags.second_pass``), or ``cset`` itself
    when it has none to choose."""
    if not cset.needs_first_pass:
        return cset
    angles = {index for index, _ in cset.angles}
    kept = [i for i in range(len(cset.constraints)) if i not in angles]
    p.translator.origins = [cset.origins[i] for i in kept]
    first = [cset.constraints[i] for i in kept]
    # Only its lines' directions are read: the local repair of its flipped
    # faces stays, the whole-island untangling (the last resort, a fifth of
    # a second to seconds where it fails) does not run. The hard-surface
    # habits with lines along U / V, 99 runs interleaved: the same UVs,
    # 26.5 -> 24.7 s (femur 4.71 -> 3.27 s).
    first_options = dict(p.options, untangle_iterations=0)
    result = cuv.unwrap(p.positions, p.triangles, p.seams, first, first_options, **extra)
    copy_uv = np.zeros((len(p.positions), 2))
    copy_uv[p.cut.copy_of_corner] = np.asarray(result["uv"]).reshape(-1, 2)
    return tags.decided(cset, tags.second_pass(cset, p.cut, copy_uv, p.positions))


def _faults(cuv, translator: messages.Translator, error: Exception) -> list[tuple[str, object]]:
    """Each fault the failed solve found (its message, and the origin of the
    sharp default's constraint to leave free for it, or None)."""
    if not isinstance(error, cuv.InputError):
        return [(str(error), None)]  # (a SolverError is the numerics', never the tags')
    faults = [str(error)] + list(getattr(error, "also", ()))
    return [(fault, _default_at_fault(translator, fault)) for fault in faults]


def _default_at_fault(translator: messages.Translator, message: str):
    """The origin of the sharp default's constraint to leave free for this
    error, or None: of those the message names, the last one (a conflict
    names the constraint that first fails after the ones it fails with)."""
    origins = translator.origins
    named = [i for i in translator.constraint_indices(message) if i < len(origins)]
    defaults = [i for i in named if origins[i].from_default]
    return origins[max(defaults)] if defaults else None


class Plan:
    """An unwrap in three phases, so the solve can run on another thread:

    1. ``Plan(objects, settings)`` reads the meshes (main thread, Object Mode);
    2. ``solve(cancel)`` runs the native solver (any thread; touches no bpy);
    3. ``write()`` lays out and writes the UVs (main thread, Object Mode).

    In Edit Mode, steps 1 and 3 take ``{object: mesh}``, copies of the
    meshes to read and to write (``mesh_data.edit_mesh_copies``).

    ``outcome`` is set as soon as the plan has failed (or was cancelled);
    ``write()`` returns it then, and writes nothing.
    """

    def __init__(self, objects, settings: Settings, meshes: dict | None = None):
        self.settings = settings
        self.notes: list[str] = []
        self.prepared: list[_Prepared] = []
        self.solved: list[_Solved] = []
        self.outcome: Outcome | None = None
        self.done = 0  # objects solved
        self.loop_counts = [len(_mesh_of(ob, meshes).loops) for ob in objects]
        self.objects = list(objects)
        try:
            self.cuv = native.load()
        except native.NativeUnavailable as error:
            self.outcome = Outcome(error=str(error))
            return
        for ob in self.objects:
            item = _prepare_object(ob, _mesh_of(ob, meshes), settings, self.notes, self.cuv)
            if isinstance(item, Outcome):
                self.outcome = item
                return
            if item is not None:
                self.prepared.append(item)
        if not self.prepared:
            self.outcome = Outcome(error="No faces selected")

    def solve(self, cancel=None, progress=None) -> None:
        """Solve every prepared object; stops at the first failure or cancel."""
        for p in self.prepared:
            if self.outcome is not None:
                break
            if cancel is not None and cancel.is_set():
                self.outcome = Outcome(error="Cancelled", cancelled=True)
                break
            item = _solve_prepared(self.cuv, p, cancel, self.notes)
            if isinstance(item, Outcome):
                self.outcome = item
                break
            self.solved.append(item)
            self.done += 1
            if progress is not None:
                progress(self.done, len(self.prepared))

    def write(self, meshes: dict | None = None) -> Outcome:
        """Lay out and write every solved object's UVs, or none of them."""
        if self.outcome is None:
            changed = [
                ob.name
                for ob, count in zip(self.objects, self.loop_counts)
                if len(_mesh_of(ob, meshes).loops) != count
            ]
            if changed:
                self.outcome = Outcome(
                    error=f"{', '.join(changed)}: the mesh changed during the solve; nothing written"
                )
        if self.outcome is not None:
            self.outcome.notes = self.notes + self.outcome.notes
            return self.outcome
        return _write(self.solved, self.settings, self.notes, meshes)


def _mesh_of(ob, meshes: dict | None):
    """The mesh to read or write for ``ob``: its copy, else its own."""
    return meshes[ob] if meshes is not None else ob.data


def unwrap_meshes(objects, settings: Settings, progress=None, cancel=None) -> Outcome:
    """Unwrap the selected faces of each object's mesh (Object Mode).

    :arg objects: mesh objects, each mesh listed once.
    :arg progress: called with (done, total) after each object, or None.
    :arg cancel: a ``cuv_native.CancelToken`` (set from another thread to
       stop the solve; the outcome is then ``cancelled``), or None.
    :return: an Outcome; UVs were written (into each mesh's target layer,
       created if missing) exactly when ``outcome.ok``.
    """
    plan = Plan(objects, settings)
    plan.solve(cancel, progress)
    return plan.write()


def _turned_for_packer(s: _Solved, uv: np.ndarray, island_of_face: np.ndarray, count: int,
                       keep: np.ndarray) -> np.ndarray:
    """``uv`` with each island to be packed already turned as Blender's
    packer (before 3.5) would turn it (``layout.packer_rotations``), so
    that the packer can run without rotating: its own turning spent 0.1 s
    of 0.15 on a 75k-face island collecting every UV, where the island's
    border is enough."""
    island_of_copy = np.zeros(len(s.cut.copy_vertex), dtype=np.int64)
    island_of_copy[s.cut.copy_of_corner] = np.repeat(island_of_face, 3)
    outline = s.cut.border_copy.copy()
    flipped = np.asarray(s.result["flipped_faces"], dtype=np.int64)
    if len(flipped):  # a flipped face may put an inner vertex on the hull
        outline |= np.isin(island_of_copy, island_of_face[flipped])
    points = layout.outline_points(uv, s.cut.copy_of_corner, island_of_copy, outline, count)
    angles = layout.packer_rotations(points, mesh_data.box_fit_angle, turn=~keep)
    return layout.rotate_islands(uv, island_of_face, angles)


def _write(solved: list[_Solved], settings: Settings, notes: list[str], meshes: dict | None) -> Outcome:
    axis_aligned = any("axis" in c for s in solved for c in s.cset.constraints)
    # Rotating islands would turn U-lines into V-lines (or tilt them).
    turn_here = settings.pack_islands and not axis_aligned and mesh_data.PACKER_TURNS_BY_BOX_FIT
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
        if turn_here:
            uv = _turned_for_packer(s, uv, island_of_face, count, keep)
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
        problem = mesh_data.missing_uv_layer_problem(_mesh_of(s.ob, meshes), settings.uv_map)
        if problem:
            return Outcome(error=f"{s.ob.name}: {problem}", notes=notes)
        # Flips as stored: the solver's list, plus any triangle that float32
        # rounding made degenerate.
        flipped = np.zeros(len(uv32), dtype=bool)
        flipped[np.asarray(s.result["flipped_faces"], dtype=np.int64)] = True
        flipped |= layout.signed_areas(uv32) <= 0.0
        stored.append((s, uv32, flipped))

    outcome = Outcome(notes=notes)
    outcome.axis_aligned = axis_aligned
    for s, uv32, flipped in stored:
        target = _mesh_of(s.ob, meshes)
        layer = mesh_data.write_corner_uvs(target, s.snapshot.tri_loops, uv32, settings.uv_map)
        flipped_polygons = np.unique(s.snapshot.tri_polygons[flipped])
        mesh_data.write_flipped(target, s.snapshot.polygons, flipped_polygons)
        pinned = np.isin(s.cut.island_of_triangle, list(s.cset.island_scale))
        reports = s.result.get("constraints", [])
        outcome.objects.append(
            ObjectOutcome(
                name=s.ob.name,
                mesh=s.ob.data,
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

    Reads and writes a copy of each mesh and loads the written copies back
    into Edit Mode, packs the islands without pins with Blender's packer
    when asked, and leaves the flipped faces (if any) as the face selection.
    On failure, the elements the error names become the selection.
    """
    start = time.perf_counter()
    objects = [ob for ob in context.objects_in_mode_unique_data if ob.type == "MESH"]
    wm = context.window_manager
    wm.progress_begin(0, max(len(objects), 1))
    try:
        with mesh_data.edit_mesh_copies(context, objects) as copies:  # one copy to read and write
            plan = Plan(objects, settings, copies)
            plan.solve(progress=lambda done, _: wm.progress_update(done))
            outcome = _write_edit_meshes(plan, copies)
    finally:
        wm.progress_end()
    return _after_write(context, outcome, settings, start)


def _write_edit_meshes(plan: Plan, copies: dict) -> Outcome:
    """``plan.write`` into the copies, then the written ones into Edit Mode."""
    outcome = plan.write(copies)
    if outcome.ok:
        for s in plan.solved:
            mesh_data.load_edit_mesh(s.ob, copies[s.ob])
    return outcome


class EditModeJob:
    """``unwrap_edit_mode`` in three steps, for the modal operator:

    - ``EditModeJob(context, settings)`` reads the meshes in Edit Mode;
    - ``start()`` solves on a worker thread (``solve()`` on this one), which
      ``cancel()`` stops (it sets the native cancel flag and joins the thread);
    - ``finish(context)``, on the main thread once ``running`` is False,
      writes the UVs (nothing after a failure or a cancel) and selects.
    """

    def __init__(self, context: bpy.types.Context, settings: Settings):
        self.start_time = time.perf_counter()
        self.settings = settings
        self.objects = [ob for ob in context.objects_in_mode_unique_data if ob.type == "MESH"]
        self.thread = None
        self.token = None
        with mesh_data.edit_mesh_copies(context, self.objects) as copies:
            self.plan = Plan(self.objects, settings, copies)
        if self.plan.outcome is None:
            self.token = (
                self.plan.cuv.CancelToken() if hasattr(self.plan.cuv, "CancelToken") else None
            )

    @property
    def failed(self) -> bool:
        """Nothing to solve: the plan failed while reading the meshes."""
        return self.plan.outcome is not None

    @property
    def running(self) -> bool:
        return self.thread is not None and self.thread.is_alive()

    def progress(self) -> tuple[int, int, int, int]:
        """(objects done, objects, islands done, islands) of the running solve."""
        islands = self.token.progress if self.token is not None else (0, 0)
        return self.plan.done, len(self.plan.prepared), islands[0], islands[1]

    def solve(self) -> None:
        try:
            self.plan.solve(self.token)
        except Exception as error:  # never leave a worker's error unseen
            self.plan.outcome = Outcome(error=f"the solver failed: {error}")

    def start(self) -> None:
        import threading

        self.thread = threading.Thread(target=self.solve, name="constrained_uv solve", daemon=True)
        self.thread.start()

    def cancel(self) -> None:
        """Stop the solve (returns once the worker has stopped); nothing is written."""
        if self.token is not None:
            self.token.set()
        if self.thread is not None:
            self.thread.join()
        self.plan.outcome = Outcome(error="Cancelled", cancelled=True)

    def finish(self, context: bpy.types.Context) -> Outcome:
        if self.thread is not None:
            self.thread.join()
        if self.plan.outcome is None:
            # Fresh copies: whatever changed in Edit Mode during the solve
            # stays (or, when it changed the loops, stops the write).
            with mesh_data.edit_mesh_copies(context, self.objects) as copies:
                outcome = _write_edit_meshes(self.plan, copies)
        else:
            outcome = self.plan.write()  # the failure; writes nothing
        return _after_write(context, outcome, self.settings, self.start_time)


def _after_write(context, outcome: Outcome, settings: Settings, start: float) -> Outcome:
    """Pack and select after a write; select what the error names after a failure."""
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
    # (before 3.5 _write turned them as the packer would)
    rotate = not outcome.axis_aligned and not mesh_data.PACKER_TURNS_BY_BOX_FIT
    layers = {o.mesh: o.uv_layer for o in outcome.objects}
    if not mesh_data.pack_islands(context, settings.margin, rotate=rotate, uv_layers=layers):
        outcome.notes.append("Blender's island packer did not run; islands left in rows")
    if pinned:
        mesh_data.select_only_faces(context, {o.mesh: o.polygons for o in outcome.objects})

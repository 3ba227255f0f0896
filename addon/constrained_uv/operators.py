# SPDX-License-Identifier: GPL-2.0-or-later
"""Operators. Thin: options and reports here, the work in ``solve.py``.

- ``uv.constrained_unwrap``: the unwrap (3D View UV menu, UV editor).
- ``mesh.cuv_mark_line`` / ``_circle`` / ``_shape`` / ``mesh.cuv_clear_constraint``:
  the explicit per-edge constraint (attribute ``cuv_constraint``), overriding
  the sharp-edge default.
- ``mesh.cuv_mark_region`` / ``mesh.cuv_clear_region``: Keep Shape regions on
  faces (attribute ``cuv_region``), overriding face groups.
- ``mesh.cuv_add_angle`` / ``mesh.cuv_remove_angle``: angles between chains,
  stored with the mesh (``Mesh.cuv_angles``).
- ``mesh.cuv_refresh_tags`` / ``mesh.cuv_select_tag`` / ``mesh.cuv_set_chain_type``:
  the sidebar's tag list.
"""

from __future__ import annotations

import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from . import cut as cutting
from . import mesh_data, native, properties, solve, taglist, tags

SHARP_EDGE_ITEMS = (
    (
        "AUTO",
        "Lines and Circles",
        "Open chains of sharp edges become straight lines, closed loops circles",
    ),
    ("SHAPE", "Keep Shape", "Chains of sharp edges keep their 3D shape (projected on their plane)"),
    ("IGNORE", "Ignore", "Sharp edges are not constraints (marked constraints still are)"),
)

FACE_GROUPS_NAME = (
    "Face Maps as Regions" if mesh_data.HAS_FACE_MAPS else "Face Attributes as Regions"
)
FACE_GROUPS_DESCRIPTION = (
    "Each face map keeps its shape (one region per face map and island)"
    if mesh_data.HAS_FACE_MAPS
    else "Each boolean face attribute keeps its shape (one region per attribute and island)"
)


def _edit_poll(cls, context: bpy.types.Context) -> bool:
    if context.mode != "EDIT_MESH":
        cls.poll_message_set("Works on meshes in Edit Mode")
        return False
    return True


class UV_OT_constrained_unwrap(bpy.types.Operator):
    """Unwrap the selected faces with the Constrained UV solver: seams cut islands, sharp edges become straight lines and circles, face groups keep their shape, pins stay"""

    bl_idname = "uv.constrained_unwrap"
    bl_label = "Constrained Unwrap"
    # Redo re-runs execute from the restored state, so options can be tweaked
    # in the redo panel; every run re-reads the mesh, its tags and pins.
    bl_options = {"REGISTER", "UNDO"}

    uv_map: StringProperty(
        name="UV Map",
        description="UV map to write (empty: the active one; created when missing)",
        default="",
    )
    sharp_edges: EnumProperty(
        name="Sharp Edges",
        description="What chains of marked-sharp edges become",
        items=SHARP_EDGE_ITEMS,
        default="AUTO",
    )
    face_groups: BoolProperty(
        name=FACE_GROUPS_NAME, description=FACE_GROUPS_DESCRIPTION, default=True
    )
    use_marked: BoolProperty(
        name="Marked Constraints",
        description="Use the edges and faces tagged with Mark Line / Circle / Keep Shape / Region "
        "(they override the sharp-edge and face-group defaults)",
        default=True,
    )
    use_angles: BoolProperty(
        name="Angle Constraints",
        description="Enforce the angles between chains stored with the mesh",
        default=True,
    )
    align_to_axes: BoolProperty(
        name="Align Lines to U/V",
        description="Straight lines without an axis of their own run along the nearest of U and V, "
        "the way they run without it (where faces stay flipped, lines come off U/V, with a warning)",
        default=False,
    )
    use_pins: BoolProperty(
        name="Use Pins",
        description="Pinned UVs stay where they are (two or more also set their island's turn and scale); pinned islands are not packed",
        default=True,
    )
    pack_islands: BoolProperty(
        name="Pack Islands",
        description="Pack the islands into the UV square with Blender's island packer",
        default=True,
    )
    margin: FloatProperty(
        name="Margin",
        description="Space between islands, as a fraction of the UV square",
        default=0.001,
        min=0.0,
        max=1.0,
        soft_max=0.1,
        precision=3,
    )
    max_iterations: IntProperty(
        name="Max Iterations",
        description="Most re-weighting iterations against flipped triangles (0: solve once; "
        "constrained edges it turns back are still righted); "
        "the faces still flipped are then untangled where they are",
        default=40,
        min=0,
        soft_max=100,
    )
    minimize_distortion: BoolProperty(
        name="Minimize Distortion",
        description="Refine every island for the lowest stretch (symmetric Dirichlet, no flips), "
        "constraints kept exact; slower. Off: only islands that would keep flipped faces are refined",
        default=False,
    )
    memory_limit_gb: FloatProperty(
        name="Memory Limit",
        description="The solver refuses, with a message and before allocating, an unwrap that "
        "would need more memory than this, in GB (0: no limit; default: 75% of the RAM)",
        default=solve.default_memory_limit_gb(),
        min=0.0,
        soft_max=256.0,
        step=10,
        precision=1,
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        if not _edit_poll(cls, context):
            return False
        if not native.available():
            cls.poll_message_set(native.load_error() or "cuv_native is not available")
            return False
        return True

    def draw(self, context: bpy.types.Context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        ob = context.active_object
        if ob is not None and ob.type == "MESH":
            layout.prop_search(self, "uv_map", ob.data, "uv_layers")
        else:
            layout.prop(self, "uv_map")
        column = layout.column(heading="Tags")
        column.prop(self, "sharp_edges")
        column.prop(self, "face_groups")
        column.prop(self, "use_marked")
        column.prop(self, "use_angles")
        column.prop(self, "align_to_axes")
        column.prop(self, "use_pins")
        column = layout.column(heading="Layout")
        column.prop(self, "pack_islands")
        row = column.row()
        row.active = self.pack_islands
        row.prop(self, "margin")
        layout.prop(self, "max_iterations")
        layout.prop(self, "minimize_distortion")
        layout.prop(self, "memory_limit_gb")

    def settings(self) -> solve.Settings:
        return solve.Settings(
            max_iterations=self.max_iterations,
            pack_islands=self.pack_islands,
            margin=self.margin,
            uv_map=self.uv_map,
            sharp_edges=self.sharp_edges,
            face_groups=self.face_groups,
            use_marked=self.use_marked,
            use_angles=self.use_angles,
            align_to_axes=self.align_to_axes,
            use_pins=self.use_pins,
            memory_limit_gb=self.memory_limit_gb,
            minimize_distortion=self.minimize_distortion,
        )

    def execute(self, context: bpy.types.Context) -> set[str]:
        """Synchronous: scripts, the redo panel, background mode."""
        outcome = solve.unwrap_edit_mode(context, UV_OT_constrained_unwrap.settings(self))
        return UV_OT_constrained_unwrap.report_outcome(self, outcome)

    # --- interactive: the solve on a worker thread, Esc cancels ----------------------

    def invoke(self, context: bpy.types.Context, event) -> set[str]:
        if bpy.app.background or context.window is None:
            return self.execute(context)
        job = solve.EditModeJob(context, UV_OT_constrained_unwrap.settings(self))
        if job.failed:
            return UV_OT_constrained_unwrap.report_outcome(self, job.finish(context))
        job.start()
        self._job = job
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.1, window=context.window)
        wm.modal_handler_add(self)
        UV_OT_constrained_unwrap.show_progress(self, context)
        return {"RUNNING_MODAL"}

    def modal(self, context: bpy.types.Context, event) -> set[str]:
        """Esc or right-click cancels; every other event waits (the mesh must not
        change under the solve), the timer polls the worker."""
        job = self._job
        if event.type in {"ESC", "RIGHTMOUSE"} and event.value == "PRESS":
            UV_OT_constrained_unwrap.stop(self, context, cancel=True)
            return UV_OT_constrained_unwrap.report_outcome(self, job.finish(context))
        if event.type == "TIMER":
            if not job.running:
                UV_OT_constrained_unwrap.stop(self, context, cancel=False)
                return UV_OT_constrained_unwrap.report_outcome(self, job.finish(context))
            UV_OT_constrained_unwrap.show_progress(self, context)
        return {"RUNNING_MODAL"}

    def cancel(self, context: bpy.types.Context) -> None:
        """Blender ends the modal operator (window closed, file loaded): stop the solve."""
        if getattr(self, "_job", None) is not None:
            UV_OT_constrained_unwrap.stop(self, context, cancel=True)

    def stop(self, context: bpy.types.Context, cancel: bool) -> None:
        if cancel:
            self._job.cancel()  # sets the native flag and joins the worker
        timer = getattr(self, "_timer", None)
        if timer is not None:
            context.window_manager.event_timer_remove(timer)
            self._timer = None
        UV_OT_constrained_unwrap.set_status(self, context, None)

    def show_progress(self, context: bpy.types.Context) -> None:
        objects_done, objects, islands_done, islands = self._job.progress()
        text = "Constrained Unwrap: solving"
        if objects > 1:
            text += f" object {min(objects_done + 1, objects)} of {objects}"
        if islands:
            text += f", {islands_done} of {islands} islands"
        text += " (Esc to cancel)"
        UV_OT_constrained_unwrap.set_status(self, context, text)

    def set_status(self, context: bpy.types.Context, text) -> None:
        """The status bar and the area's header (None clears them)."""
        for owner, method in (
            (context.workspace, "status_text_set"),
            (context.area, "header_text_set"),
        ):
            if owner is None:
                continue
            try:
                getattr(owner, method)(text)
            except (RuntimeError, TypeError, AttributeError):  # no window (background)
                pass

    def report_outcome(self, outcome: solve.Outcome) -> set[str]:
        """The operator's reports and return value for an outcome."""
        for note in outcome.notes:
            self.report({"WARNING"}, note)
        if outcome.cancelled:
            self.report({"INFO"}, "Cancelled: the mesh and its UVs are unchanged")
            return {"CANCELLED"}
        if not outcome.ok:
            self.report({"ERROR"}, outcome.error)
            return {"CANCELLED"}
        for text in outcome.unmet_reports():
            self.report({"WARNING"}, text)
        warn = outcome.flipped or outcome.unmet
        self.report({"WARNING"} if warn else {"INFO"}, outcome.summary())
        return {"FINISHED"}


# --- marking edges and faces ---------------------------------------------------------


def _meshes_in_edit_mode(context):
    return [ob for ob in context.objects_in_mode_unique_data if ob.type == "MESH"]


def _set_selected(context, domain: str, name: str, value) -> int:
    """Set an INT layer on the selected edges or faces of every mesh in Edit Mode.

    :arg value: an int, or a function mesh -> int (called once per mesh).
    :return: how many elements were set.
    """
    import bmesh

    total = 0
    for ob in _meshes_in_edit_mode(context):
        bm = bmesh.from_edit_mesh(ob.data)
        elements = bm.edges if domain == "EDGE" else bm.faces
        if not any(e.select for e in elements):
            continue
        # Adding a layer reallocates the elements: look them up only after.
        created = mesh_data.edit_int_layer(bm, domain, name, create=False) is None
        layer = mesh_data.edit_int_layer(bm, domain, name)
        elements = bm.edges if domain == "EDGE" else bm.faces
        chosen = [e for e in elements if e.select]
        v = value(bm, layer) if callable(value) else value
        for element in chosen:
            element[layer] = v
        total += len(chosen)
        bmesh.update_edit_mesh(ob.data, loop_triangles=False, destructive=created)
    return total


def _refresh_quietly(context) -> None:
    try:
        taglist.refresh(context)
    except Exception as error:  # the list is a convenience; never fail a mark for it
        print(f"constrained_uv: tag list not refreshed: {error}")


class _MarkEdges:
    bl_options = {"REGISTER", "UNDO"}
    tag = tags.EdgeTag.DEFAULT
    what = ""

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _edit_poll(cls, context)

    def edge_tag(self) -> int:
        return int(self.tag)

    def execute(self, context: bpy.types.Context) -> set[str]:
        count = _set_selected(context, "EDGE", mesh_data.EDGE_CONSTRAINT_ATTRIBUTE, self.edge_tag())
        if count == 0:
            self.report({"WARNING"}, "Select the edges to mark first")
            return {"CANCELLED"}
        _refresh_quietly(context)
        self.report({"INFO"}, f"{self.what}: {count} edges")
        return {"FINISHED"}


class MESH_OT_cuv_mark_line(_MarkEdges, bpy.types.Operator):
    """Mark the selected edges as straight lines in UV (overrides the sharp-edge default)"""

    bl_idname = "mesh.cuv_mark_line"
    bl_label = "Mark Line"
    what = "Marked as line"

    axis: EnumProperty(
        name="Axis",
        description="Direction of the line in UV",
        items=(
            ("FREE", "Any", "Any direction (Align Lines to U/V in the unwrap may still align it)"),
            ("U", "U", "Horizontal in UV"),
            ("V", "V", "Vertical in UV"),
        ),
        default="FREE",
    )

    def edge_tag(self) -> int:
        return int(
            {"FREE": tags.EdgeTag.LINE, "U": tags.EdgeTag.LINE_U, "V": tags.EdgeTag.LINE_V}[
                self.axis
            ]
        )


class MESH_OT_cuv_mark_circle(_MarkEdges, bpy.types.Operator):
    """Mark the selected edges (closed loops) as circles in UV (overrides the sharp-edge default)"""

    bl_idname = "mesh.cuv_mark_circle"
    bl_label = "Mark Circle"
    tag = tags.EdgeTag.CIRCLE
    what = "Marked as circle"


class MESH_OT_cuv_mark_shape(_MarkEdges, bpy.types.Operator):
    """Mark the selected edges to keep their 3D shape in UV (overrides the sharp-edge default)"""

    bl_idname = "mesh.cuv_mark_shape"
    bl_label = "Mark Keep Shape"
    tag = tags.EdgeTag.SHAPE
    what = "Marked to keep shape"


class MESH_OT_cuv_clear_constraint(_MarkEdges, bpy.types.Operator):
    """Clear the constraint of the selected edges: free in UV even when marked sharp"""

    bl_idname = "mesh.cuv_clear_constraint"
    bl_label = "Clear Constraint"

    reset: BoolProperty(
        name="Back to Default",
        description="Forget the mark instead: the tag mapping (sharp edges -> lines and circles) applies again",
        default=False,
    )

    @property
    def what(self) -> str:
        return "Constraint reset to default" if self.reset else "Constraint cleared"

    def edge_tag(self) -> int:
        return int(tags.EdgeTag.DEFAULT if self.reset else tags.EdgeTag.NONE)


def _next_region(bm, layer) -> int:
    return max((f[layer] for f in bm.faces), default=0) + 1


class MESH_OT_cuv_mark_region(bpy.types.Operator):
    """Make the selected faces one Keep Shape region (overrides face groups)"""

    bl_idname = "mesh.cuv_mark_region"
    bl_label = "Mark Keep Shape Region"
    bl_options = {"REGISTER", "UNDO"}

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _edit_poll(cls, context)

    def execute(self, context: bpy.types.Context) -> set[str]:
        count = _set_selected(context, "FACE", mesh_data.FACE_REGION_ATTRIBUTE, _next_region)
        if count == 0:
            self.report({"WARNING"}, "Select the faces of the region first")
            return {"CANCELLED"}
        _refresh_quietly(context)
        self.report({"INFO"}, f"Marked a Keep Shape region of {count} faces")
        return {"FINISHED"}


class MESH_OT_cuv_clear_region(bpy.types.Operator):
    """Take the selected faces out of every Keep Shape region (face groups included)"""

    bl_idname = "mesh.cuv_clear_region"
    bl_label = "Clear Keep Shape Region"
    bl_options = {"REGISTER", "UNDO"}

    reset: BoolProperty(
        name="Back to Default",
        description="Forget the mark instead: face groups make regions again",
        default=False,
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _edit_poll(cls, context)

    def execute(self, context: bpy.types.Context) -> set[str]:
        value = 0 if self.reset else -1
        count = _set_selected(context, "FACE", mesh_data.FACE_REGION_ATTRIBUTE, value)
        if count == 0:
            self.report({"WARNING"}, "Select faces first")
            return {"CANCELLED"}
        _refresh_quietly(context)
        self.report({"INFO"}, f"Cleared the region of {count} faces")
        return {"FINISHED"}


# --- angles ------------------------------------------------------------------------------


def _two_chains(snapshot) -> list[list[int]] | None:
    """Two vertex paths for the selected edges: the tagged chains they touch, or
    else the two connected pieces of the selection itself."""
    selected_edges = np.flatnonzero(snapshot.edge_selected)
    if len(selected_edges) == 0:
        return None
    chains = tags.blender_chains(snapshot, tags.TagOptions())
    chosen = set(selected_edges.tolist())
    touched = [c for c in chains if chosen & set(c.edges)]
    if len(touched) == 2:
        return [c.vertices for c in touched]
    pairs = snapshot.edge_vertices[selected_edges]
    vertices, inverse = np.unique(pairs, return_inverse=True)
    inverse = inverse.reshape(-1, 2)
    labels = cutting.components(len(vertices), inverse[:, 0], inverse[:, 1])
    if labels.max() != 1:
        return None
    edge_label = labels[inverse[:, 0]]
    return [cutting.split_chains(pairs[edge_label == k])[0].nodes for k in (0, 1)]


class MESH_OT_cuv_add_angle(bpy.types.Operator):
    """Constrain the angle between two chains (select edges of both); stored with the mesh"""

    bl_idname = "mesh.cuv_add_angle"
    bl_label = "Add Angle Constraint"
    bl_options = {"REGISTER", "UNDO"}

    kind: EnumProperty(
        name="Kind",
        description="How the two chains meet in UV",
        items=properties.ANGLE_KINDS,
        default="PERPENDICULAR",
    )
    degrees: FloatProperty(
        name="Degrees",
        description="Angle between the chains in UV (for Kind: Angle)",
        default=45.0,
        min=0.0,
        max=180.0,
    )

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _edit_poll(cls, context)

    def draw(self, context: bpy.types.Context) -> None:
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "kind")
        row = layout.row()
        row.active = self.kind == "ANGLE"
        row.prop(self, "degrees")

    def execute(self, context: bpy.types.Context) -> set[str]:
        found = [
            (ob, _two_chains(snapshot))
            for ob, snapshot in taglist.snapshots(context)
            if snapshot.edge_selected.any()
        ]
        if len(found) != 1 or found[0][1] is None:
            self.report({"ERROR"}, "Select edges of exactly two chains, in one object")
            return {"CANCELLED"}
        ob, (first, second) = found[0]
        item = ob.data.cuv_angles.add()
        item.edge_a = first[:2]
        item.edge_b = second[:2]
        item.kind = self.kind
        item.degrees = self.degrees
        _refresh_quietly(context)
        self.report(
            {"INFO"},
            f"{ob.name}: angle constraint {len(ob.data.cuv_angles) - 1} ({self.kind.lower()}) "
            f"between the chains through vertices {first[0]}..{first[-1]} and {second[0]}..{second[-1]}",
        )
        return {"FINISHED"}


class MESH_OT_cuv_remove_angle(bpy.types.Operator):
    """Remove an angle constraint from the mesh"""

    bl_idname = "mesh.cuv_remove_angle"
    bl_label = "Remove Angle Constraint"
    bl_options = {"REGISTER", "UNDO"}

    object_name: StringProperty(name="Object", description="Object whose mesh holds the angle")
    index: IntProperty(name="Index", description="Which angle constraint", min=0)

    def execute(self, context: bpy.types.Context) -> set[str]:
        ob = bpy.data.objects.get(self.object_name) or context.active_object
        if ob is None or ob.type != "MESH" or self.index >= len(ob.data.cuv_angles):
            self.report({"ERROR"}, f"No angle constraint {self.index} on {self.object_name!r}")
            return {"CANCELLED"}
        ob.data.cuv_angles.remove(self.index)
        _refresh_quietly(context)
        return {"FINISHED"}


# --- the sidebar's tag list -------------------------------------------------------------


class MESH_OT_cuv_refresh_tags(bpy.types.Operator):
    """List the tagged chains, regions and angles of the meshes in Edit Mode"""

    bl_idname = "mesh.cuv_refresh_tags"
    bl_label = "Refresh Tags"
    bl_options = {"REGISTER"}  # only the session's list changes: nothing to undo

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _edit_poll(cls, context)

    def execute(self, context: bpy.types.Context) -> set[str]:
        count = taglist.refresh(context)
        self.report({"INFO"}, f"{count} tags")
        return {"FINISHED"}


class MESH_OT_cuv_select_tag(bpy.types.Operator):
    """Select the edges or faces of this tag"""

    bl_idname = "mesh.cuv_select_tag"
    bl_label = "Select Tag"
    bl_options = {"REGISTER", "UNDO"}

    item: IntProperty(name="Item", description="Row of the tag list", min=0)

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _edit_poll(cls, context)

    def execute(self, context: bpy.types.Context) -> set[str]:
        items = context.window_manager.cuv_tags
        if self.item >= len(items):
            return {"CANCELLED"}
        row = items[self.item]
        found = taglist.elements(row.object_name, row.kind, row.index)
        ob = bpy.data.objects.get(row.object_name)
        if found is None or ob is None:
            self.report({"WARNING"}, "The list is out of date: press Refresh")
            return {"CANCELLED"}
        if row.kind == "REGION":
            mesh_data.select_only(context, faces={ob.data: found})
            mesh_data.ensure_select_mode(context, faces=True)
        else:
            mesh_data.select_only(context, edges={ob.data: found})
            mesh_data.ensure_select_mode(context, edges=True)
        context.window_manager.cuv_tags_index = self.item
        return {"FINISHED"}


CHAIN_TYPES = (
    ("LINE", "Line", "A straight line in UV"),
    ("LINE_U", "Line U", "A horizontal line in UV"),
    ("LINE_V", "Line V", "A vertical line in UV"),
    ("CIRCLE", "Circle", "A circle in UV (closed loops)"),
    ("SHAPE", "Keep Shape", "Keeps its 3D shape in UV"),
    ("NONE", "None", "Free in UV, even when marked sharp"),
    ("DEFAULT", "Default", "Whatever the tag mapping makes of it (sharp: line or circle)"),
)


class MESH_OT_cuv_set_chain_type(bpy.types.Operator):
    """Change what this chain becomes in UV (sets the edges' explicit constraint)"""

    bl_idname = "mesh.cuv_set_chain_type"
    bl_label = "Set Chain Type"
    bl_options = {"REGISTER", "UNDO"}

    item: IntProperty(name="Item", description="Row of the tag list", min=0)
    type: EnumProperty(name="Type", description="What the chain becomes", items=CHAIN_TYPES)

    @classmethod
    def poll(cls, context: bpy.types.Context) -> bool:
        return _edit_poll(cls, context)

    def execute(self, context: bpy.types.Context) -> set[str]:
        import bmesh

        items = context.window_manager.cuv_tags
        if self.item >= len(items) or items[self.item].kind != "CHAIN":
            return {"CANCELLED"}
        row = items[self.item]
        edges = taglist.elements(row.object_name, "CHAIN", row.index)
        ob = bpy.data.objects.get(row.object_name)
        if edges is None or ob is None or ob.data.is_editmode is False:
            self.report({"WARNING"}, "The list is out of date: press Refresh")
            return {"CANCELLED"}
        bm = bmesh.from_edit_mesh(ob.data)
        name = mesh_data.EDGE_CONSTRAINT_ATTRIBUTE
        created = mesh_data.edit_int_layer(bm, "EDGE", name, create=False) is None
        layer = mesh_data.edit_int_layer(bm, "EDGE", name)
        bm.edges.ensure_lookup_table()
        value = int(tags.EdgeTag[self.type])
        for index in edges.tolist():
            bm.edges[index][layer] = value
        bmesh.update_edit_mesh(ob.data, loop_triangles=False, destructive=created)
        _refresh_quietly(context)
        return {"FINISHED"}


classes = (
    UV_OT_constrained_unwrap,
    MESH_OT_cuv_mark_line,
    MESH_OT_cuv_mark_circle,
    MESH_OT_cuv_mark_shape,
    MESH_OT_cuv_clear_constraint,
    MESH_OT_cuv_mark_region,
    MESH_OT_cuv_clear_region,
    MESH_OT_cuv_add_angle,
    MESH_OT_cuv_remove_angle,
    MESH_OT_cuv_refresh_tags,
    MESH_OT_cuv_select_tag,
    MESH_OT_cuv_set_chain_type,
)

register, unregister = bpy.utils.register_classes_factory(classes)

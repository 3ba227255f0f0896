# SPDX-License-Identifier: GPL-2.0-or-later
"""The sidebar's list of tags: chains, regions and angles of the meshes in Edit Mode.

Derived data, rebuilt on demand (Refresh, and after every mark operator)
from the same functions the unwrap uses (``tags.blender_chains``,
``tags.region_groups``), so the list shows exactly what the unwrap will see
with the default tag mapping. The element lists behind each row stay in a
module-level cache keyed by (object, kind, index).
"""

from __future__ import annotations

import bpy
import numpy as np

from . import mesh_data, tags

_ELEMENTS: dict[tuple[str, str, int], np.ndarray] = {}

CHAIN_TYPE = {
    tags.SHARP_AUTO: ("Circle (sharp)", "Line (sharp)"),
    tags.SHARP_SHAPE: ("Keep Shape (sharp)", "Keep Shape (sharp)"),
    tags.EdgeTag.LINE: ("Line", "Line"),
    tags.EdgeTag.LINE_U: ("Line U", "Line U"),
    tags.EdgeTag.LINE_V: ("Line V", "Line V"),
    tags.EdgeTag.CIRCLE: ("Circle", "Circle"),
    tags.EdgeTag.SHAPE: ("Keep Shape", "Keep Shape"),
}


def snapshots(context: bpy.types.Context) -> list[tuple[bpy.types.Object, mesh_data.MeshSnapshot]]:
    """The whole mesh of every object in Edit Mode, with its edge selection.

    Attributes read as empty in Edit Mode, so this reads a copy of each
    mesh (``mesh_data.edit_mesh_copies``), as the unwrap does.
    """
    objects = [ob for ob in context.objects_in_mode_unique_data if ob.type == "MESH"]
    out = []
    with mesh_data.edit_mesh_copies(context, objects) as meshes:
        for ob in objects:
            snapshot = mesh_data.read_mesh(ob, only_selected=False, mesh=meshes[ob])
            snapshot.edge_selected = mesh_data.read_edge_selection(meshes[ob])
            out.append((ob, snapshot))
    return out


def elements(object_name: str, kind: str, index: int) -> np.ndarray | None:
    """Blender edges (chains, angles) or polygons (regions) behind a row."""
    return _ELEMENTS.get((object_name, kind, index))


def refresh(context: bpy.types.Context) -> int:
    """Rebuild ``WindowManager.cuv_tags`` for every mesh in Edit Mode.

    :return: the number of rows.
    """
    items = context.window_manager.cuv_tags
    items.clear()
    _ELEMENTS.clear()
    options = tags.TagOptions()
    for ob, snapshot in snapshots(context):
        rows = []
        for chain in tags.blender_chains(snapshot, options):
            closed_name, open_name = CHAIN_TYPE[chain.chain_class]
            rows.append(
                (
                    "CHAIN",
                    chain.label(),
                    closed_name if chain.closed else open_name,
                    chain.edges,
                    None,
                )
            )
        for label, polygons in tags.region_groups(snapshot, options):
            rows.append(("REGION", label, "Keep Shape", polygons, None))
        key_index = snapshot.edge_key_index()
        n = len(snapshot.positions)
        for angle in snapshot.angles:
            edges = [
                key_index.get(min(p, q) * n + max(p, q))
                for p, q in (angle["edge_a"], angle["edge_b"])
            ]
            kind = angle["kind"].capitalize()
            degrees = tags.ANGLE_KIND_DEGREES.get(angle["kind"], angle["degrees"])
            label = f"angle constraint {angle['index']}: edges " + " and ".join(
                "?" if e is None else str(e) for e in edges
            )
            present = [e for e in edges if e is not None]
            rows.append(("ANGLE", label, f"{kind} {degrees:g}°", present, angle["index"]))
        counters: dict[str, int] = {}
        for kind, label, type_name, element_list, stored_index in rows:
            index = counters.get(kind, 0) if stored_index is None else stored_index
            counters[kind] = counters.get(kind, 0) + 1
            item = items.add()
            item.object_name = ob.name
            item.kind = kind
            item.label = label
            item.type = type_name
            item.index = index
            item.count = len(element_list)
            _ELEMENTS[(ob.name, kind, item.index)] = np.asarray(element_list, dtype=np.int64)
    wm = context.window_manager
    wm.cuv_tags_index = min(wm.cuv_tags_index, max(len(items) - 1, 0))
    return len(items)

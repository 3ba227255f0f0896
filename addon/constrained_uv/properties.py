# SPDX-License-Identifier: GPL-2.0-or-later
"""Data the add-on keeps in Blender.

- ``Mesh.cuv_angles``: the angle constraints between chains, saved with the
  mesh (so they survive save/load and re-unwraps). Each refers to one edge
  of each chain by its two vertices, in chain order.
- ``WindowManager.cuv_tags``: the sidebar's list of tagged chains, regions
  and angles (session only, rebuilt by Refresh and after each mark).

Per-edge and per-face tags are mesh attributes (``mesh_data``), not
properties: they follow the mesh through edits like seams do.
"""

from __future__ import annotations

import bpy
from bpy.props import (
    CollectionProperty,
    EnumProperty,
    FloatProperty,
    IntProperty,
    IntVectorProperty,
    StringProperty,
)

ANGLE_KINDS = (
    ("PARALLEL", "Parallel", "The two chains run parallel in UV"),
    ("PERPENDICULAR", "Perpendicular", "The two chains meet at a right angle in UV"),
    ("ANGLE", "Angle", "The two chains meet at the given angle in UV"),
)

TAG_KINDS = (
    ("CHAIN", "Chain", "Tagged edges (sharp or marked) forming one chain"),
    ("REGION", "Region", "Faces that keep their shape"),
    ("ANGLE", "Angle", "An angle constraint between two chains"),
)


class CUV_PG_angle(bpy.types.PropertyGroup):
    """An angle between two chains, stored with the mesh."""

    edge_a: IntVectorProperty(
        name="First Edge",
        description="Vertices of an edge of the first chain, in chain order",
        size=2,
        min=0,
    )
    edge_b: IntVectorProperty(
        name="Second Edge",
        description="Vertices of an edge of the second chain, in chain order",
        size=2,
        min=0,
    )
    kind: EnumProperty(
        name="Kind",
        description="How the two chains meet in UV",
        items=ANGLE_KINDS,
        default="PERPENDICULAR",
    )
    degrees: FloatProperty(
        name="Degrees",
        description="Angle between the chains in UV (for Kind: Angle)",
        default=90.0,
        min=0.0,
        max=180.0,
    )


class CUV_PG_tag(bpy.types.PropertyGroup):
    """One row of the sidebar's tag list."""

    object_name: StringProperty(name="Object", description="The object the tag belongs to")
    kind: EnumProperty(name="Kind", description="What was tagged", items=TAG_KINDS)
    label: StringProperty(name="Label", description="How reports name this tag")
    type: StringProperty(name="Type", description="The constraint the tag becomes")
    index: IntProperty(name="Index", description="Position in its object's list", min=0)
    count: IntProperty(name="Count", description="Edges or faces in the tag", min=0)


classes = (CUV_PG_angle, CUV_PG_tag)

_register, _unregister = bpy.utils.register_classes_factory(classes)


def register() -> None:
    _register()
    bpy.types.Mesh.cuv_angles = CollectionProperty(
        type=CUV_PG_angle,
        name="Angle Constraints",
        description="Angles between chains that Constrained Unwrap enforces",
    )
    bpy.types.WindowManager.cuv_tags = CollectionProperty(
        type=CUV_PG_tag, name="Tags", description="Tagged chains, regions and angles"
    )
    bpy.types.WindowManager.cuv_tags_index = IntProperty(
        name="Active Tag", description="The tag selected in the list", default=0
    )


def unregister() -> None:
    for owner, name in (
        (bpy.types.WindowManager, "cuv_tags_index"),
        (bpy.types.WindowManager, "cuv_tags"),
        (bpy.types.Mesh, "cuv_angles"),
    ):
        try:
            delattr(owner, name)
        except AttributeError:
            pass
    _unregister()

# SPDX-License-Identifier: GPL-2.0-or-later
"""Rebuild every .blend fixture from code.

    blender -b --factory-startup --python-exit-code 1 \
        -P blend-fixtures/make_fixtures.py [-- [OUT_DIR] [--only FILE ...]]

Each file holds one mesh object (named below), in Object Mode, all faces
selected, built with bmesh so the geometry is exact and reproducible:

- grid.blend          "Grid": 16 x 16 quads, gently curved (z = 0.15 x^2 + 0.05 y^2),
                      a disk; UV layer "UVMap" from the grid primitive.
- cylinder_seam.blend "Cylinder": open cylinder, 32 x 8 quads, radius 1, height 3,
                      one seam along its length; no UV layer.
- sphere_seams.blend  "Sphere": UV sphere 32 x 16 cut open by a seam meridian from
                      pole to pole (a disk); no UV layer.
- closed_cube.blend   "Cube": closed cube without seams (the solver must refuse it);
                      two UV layers, "UVMap" (active) and "Second".
- ngons.blend         "Ngons": a curved disk of one 12-gon, 12 quads and 24
                      triangles; UV layer "UVMap" with every UV at (-1, -1).
- demo.blend          "Suzanne": monkey with seams around its smart-project charts,
                      then subdivided twice; a UV checker material, camera and light.

Tagged fixtures (constraints from Blender's own tags; vertex (i, j) of an
NX x NY grid is vertex j * (NX + 1) + i):

- sharp_open.blend    "Sheet": 16 x 12 quads over [-1.6, 1.6] x [-1.2, 1.2], a
                      non-developable bump; sharp edges along row j = 3 (boundary to
                      boundary) and column i = 11 from j = 6 to the boundary j = 12:
                      two open chains -> lines.
- sharp_hole.blend    "Washer": annulus of 32 segments x 6 rings (radii 0.5..1.5) on a
                      saddle; the hole's boundary loop (ring 0) and ring 3 marked
                      sharp: two closed loops -> circles.
- face_map.blend      "Panel": 16 x 12 quads, developable (z = 0.3 x^2) for y < 0 and
                      curved beyond; face group "Roof" (face map in 3.x, boolean face
                      attribute in 4.x+) on the faces with centre y < -0.2, |x| < 0.8.
- pins.blend          "Pinned": 10 x 10 quads, gently curved, UV layer "UVMap" = the
                      grid's (x, y) mapped to 0..1; the loops of vertices (0, 0),
                      (10, 0) and (5, 10) pinned.
- ngon_tags.blend     "NgonTags": the n-gon disk of ngons.blend with the ring of
                      radius 1 (vertices 12..23) marked sharp (a loop -> circle) and
                      face group "Center" on the 12-gon.
- cylinder_rings.blend "Rings": cylinder_seam.blend's cylinder with its bottom, middle
                      and top rings sharp: the seam cuts each loop open -> lines.
- two_objects.blend   "Sheet" and "Washer" (as above) in one file.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import bmesh
import bpy
from mathutils import Matrix, Vector

HERE = os.path.dirname(os.path.abspath(__file__))
# Face groups and pins through the add-on's one module of version switches.
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))
from constrained_uv import mesh_data  # noqa: E402


def new_scene() -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)


def add_object(name: str, bm: bmesh.types.BMesh) -> bpy.types.Object:
    for face in bm.faces:
        face.select_set(True)
    mesh = bpy.data.meshes.new(name)
    bm.to_mesh(mesh)
    bm.free()
    ob = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(ob)
    bpy.context.view_layer.objects.active = ob
    ob.select_set(True)
    return ob


def save(directory: str, filename: str) -> None:
    path = os.path.join(directory, filename)
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 backups
    bpy.ops.wm.save_as_mainfile(filepath=path, compress=True, check_existing=False)
    print(f"make_fixtures: wrote {path} ({os.path.getsize(path)} bytes)")


def grid() -> None:
    bm = bmesh.new()
    bm.loops.layers.uv.new("UVMap")
    bmesh.ops.create_grid(bm, x_segments=16, y_segments=16, size=1.0, calc_uvs=True)
    for v in bm.verts:
        v.co.z = 0.15 * v.co.x**2 + 0.05 * v.co.y**2
    add_object("Grid", bm)


def cylinder(segments: int = 32, bands: int = 8, radius: float = 1.0, height: float = 3.0) -> None:
    bm = bmesh.new()
    rings = []
    for j in range(bands + 1):
        z = -height / 2 + height * j / bands
        ring = []
        for i in range(segments):
            angle = 2 * math.pi * i / segments
            ring.append(bm.verts.new((radius * math.cos(angle), radius * math.sin(angle), z)))
        rings.append(ring)
    for j in range(bands):
        for i in range(segments):
            k = (i + 1) % segments
            # Around +angle, then up: counter-clockwise seen from outside.
            bm.faces.new((rings[j][i], rings[j][k], rings[j + 1][k], rings[j + 1][i]))
    bm.edges.ensure_lookup_table()
    for j in range(bands):
        bm.edges.get((rings[j][0], rings[j + 1][0])).seam = True
    add_object("Cylinder", bm)


def sphere() -> None:
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=32, v_segments=16, radius=1.0)
    ring_vertex = next(v for v in bm.verts if abs(v.co.z) < 0.99)
    meridian_angle = math.atan2(ring_vertex.co.y, ring_vertex.co.x)

    def on_meridian(v) -> bool:
        if Vector((v.co.x, v.co.y)).length < 1e-6:  # a pole
            return True
        angle = math.atan2(v.co.y, v.co.x) - meridian_angle
        return abs(math.remainder(angle, 2 * math.pi)) < 1e-4

    for edge in bm.edges:
        if all(on_meridian(v) for v in edge.verts):
            edge.seam = True
    add_object("Sphere", bm)


def closed_cube() -> None:
    bm = bmesh.new()
    bm.loops.layers.uv.new("UVMap")
    second = bm.loops.layers.uv.new("Second")
    bmesh.ops.create_cube(bm, size=2.0, calc_uvs=True)
    for face in bm.faces:
        for corner, loop in enumerate(face.loops):
            loop[second].uv = (0.1 * face.index, 0.25 * corner)
    ob = add_object("Cube", bm)
    ob.data.uv_layers.active = ob.data.uv_layers["UVMap"]


def ngons(sides: int = 12) -> None:
    bm = bmesh.new()
    uv_layer = bm.loops.layers.uv.new("UVMap")

    def ring(radius: float, offset: float):
        verts = []
        for i in range(sides):
            angle = 2 * math.pi * (i + offset) / sides
            x, y = radius * math.cos(angle), radius * math.sin(angle)
            verts.append(bm.verts.new((x, y, 0.1 * (x * x + y * y))))
        return verts

    inner, middle, outer = ring(0.5, 0.0), ring(1.0, 0.0), ring(1.6, 0.5)
    bm.faces.new(inner)
    for i in range(sides):
        k = (i + 1) % sides
        bm.faces.new((inner[i], middle[i], middle[k], inner[k]))
        bm.faces.new((middle[i], outer[i], middle[k]))
        bm.faces.new((middle[k], outer[i], outer[k]))
    for face in bm.faces:
        for loop in face.loops:
            loop[uv_layer].uv = (-1.0, -1.0)
    add_object("Ngons", bm)


def checker_material() -> bpy.types.Material:
    material = bpy.data.materials.new("UV Checker")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    links = material.node_tree.links
    bsdf = nodes["Principled BSDF"]
    coords = nodes.new("ShaderNodeTexCoord")
    checker = nodes.new("ShaderNodeTexChecker")
    checker.inputs["Scale"].default_value = 24.0
    checker.inputs["Color1"].default_value = (0.9, 0.9, 0.85, 1.0)
    checker.inputs["Color2"].default_value = (0.15, 0.25, 0.55, 1.0)
    links.new(coords.outputs["UV"], checker.inputs["Vector"])
    links.new(checker.outputs["Color"], bsdf.inputs["Base Color"])
    coords.location = (-600, 300)
    checker.location = (-350, 300)
    return material


def demo() -> None:
    bpy.ops.mesh.primitive_monkey_add(size=2.0)
    ob = bpy.context.object
    ob.name = ob.data.name = "Suzanne"
    # Seams around the charts of Blender's Smart UV Project on the coarse
    # monkey (every chart is a disk, or a disk with holes: the eye sockets),
    # then subdivided: the seams follow the subdivided edges.
    tool_settings = bpy.context.scene.tool_settings
    tool_settings.use_uv_select_sync = True  # so seams_from_islands sees all faces
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")
    bpy.ops.uv.smart_project(angle_limit=math.radians(66.0), island_margin=0.0)
    if bpy.ops.uv.seams_from_islands() != {"FINISHED"}:
        raise RuntimeError("seams_from_islands did not run")
    bpy.ops.object.mode_set(mode="OBJECT")
    tool_settings.use_uv_select_sync = False
    modifier = ob.modifiers.new("Subdivision", "SUBSURF")
    modifier.levels = 2
    bpy.ops.object.modifier_apply(modifier=modifier.name)
    while ob.data.uv_layers:
        ob.data.uv_layers.remove(ob.data.uv_layers[0])
    ob.data.polygons.foreach_set("use_smooth", [True] * len(ob.data.polygons))
    ob.data.materials.append(checker_material())
    ob.rotation_euler = (0.0, 0.0, math.radians(-25.0))
    if sum(e.use_seam for e in ob.data.edges) == 0:
        raise RuntimeError("demo: no seams were marked")

    camera = bpy.data.objects.new("Camera", bpy.data.cameras.new("Camera"))
    camera.matrix_world = Matrix.Translation((0.0, -5.0, 0.35)) @ Matrix.Rotation(
        math.radians(87.0), 4, "X"
    )
    light = bpy.data.objects.new("Light", bpy.data.lights.new("Light", "SUN"))
    light.rotation_euler = (math.radians(40.0), math.radians(10.0), math.radians(-30.0))
    for other in (camera, light):
        bpy.context.scene.collection.objects.link(other)
    bpy.context.scene.camera = camera
    bpy.context.scene.world = bpy.data.worlds.new("World")
    bpy.context.scene.world.color = (0.3, 0.3, 0.32)
    for other in bpy.context.view_layer.objects:
        other.select_set(other == ob)
    bpy.context.view_layer.objects.active = ob


def grid_bmesh(nx: int, ny: int, width: float, height: float, height_of):
    """(nx x ny quads, vertex (i, j) -> index j * (nx + 1) + i, height_of(x, y) -> z)."""
    bm = bmesh.new()
    verts = []
    for j in range(ny + 1):
        for i in range(nx + 1):
            x = -width / 2 + width * i / nx
            y = -height / 2 + height * j / ny
            verts.append(bm.verts.new((x, y, height_of(x, y))))
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i
            bm.faces.new((verts[a], verts[a + 1], verts[a + nx + 2], verts[a + nx + 1]))
    bm.verts.ensure_lookup_table()
    return bm, verts


def mark_sharp_path(bm, verts, indices) -> None:
    for a, b in zip(indices, indices[1:]):
        bm.edges.get((verts[a], verts[b])).smooth = False


def sheet() -> bpy.types.Object:
    nx, ny = 16, 12
    bm, verts = grid_bmesh(
        nx, ny, 3.2, 2.4, lambda x, y: 0.25 * math.sin(1.5 * x) * math.cos(1.2 * y) + 0.1 * x * y
    )
    mark_sharp_path(bm, verts, [3 * (nx + 1) + i for i in range(nx + 1)])
    mark_sharp_path(bm, verts, [j * (nx + 1) + 11 for j in range(6, ny + 1)])
    return add_object("Sheet", bm)


def washer(segments: int = 32, rings: int = 6) -> bpy.types.Object:
    bm = bmesh.new()
    grid = []
    for j in range(rings + 1):
        radius = 0.5 + 1.0 * j / rings
        row = []
        for i in range(segments):
            angle = 2 * math.pi * i / segments
            x, y = radius * math.cos(angle), radius * math.sin(angle)
            row.append(bm.verts.new((x, y, 0.15 * (x * x - y * y))))
        grid.append(row)
    for j in range(rings):
        for i in range(segments):
            k = (i + 1) % segments
            bm.faces.new((grid[j][i], grid[j][k], grid[j + 1][k], grid[j + 1][i]))
    for ring in (0, 3):
        for i in range(segments):
            bm.edges.get((grid[ring][i], grid[ring][(i + 1) % segments])).smooth = False
    return add_object("Washer", bm)


def panel() -> None:
    nx, ny = 16, 12

    def height(x, y):
        return 0.3 * x * x + (0.35 * y * y * x if y > 0 else 0.0)

    bm, _ = grid_bmesh(nx, ny, 3.2, 2.4, height)
    roof = [
        f.index
        for f in bm.faces
        if f.calc_center_median().y < -0.2 and abs(f.calc_center_median().x) < 0.8
    ]
    ob = add_object("Panel", bm)
    mesh_data.add_face_group(ob, "Roof", roof)


def pinned() -> None:
    nx = ny = 10
    bm, verts = grid_bmesh(nx, ny, 2.0, 2.0, lambda x, y: 0.15 * math.sin(2 * x) * math.cos(y))
    layer = bm.loops.layers.uv.new("UVMap")
    for face in bm.faces:
        for loop in face.loops:
            loop[layer].uv = ((loop.vert.co.x + 1) / 2, (loop.vert.co.y + 1) / 2)
    ob = add_object("Pinned", bm)
    mesh = ob.data
    pinned_vertices = {0, nx, ny * (nx + 1) + 5}
    pins = [loop.vertex_index in pinned_vertices for loop in mesh.loops]
    mesh_data.write_loop_pins(mesh, mesh.uv_layers["UVMap"], pins)


def ngon_tags(sides: int = 12) -> None:
    ngons(sides)
    ob = bpy.data.objects["Ngons"]
    ob.name = ob.data.name = "NgonTags"
    mesh = ob.data
    center = next(p.index for p in mesh.polygons if p.loop_total == sides)
    middle = set(range(sides, 2 * sides))  # the ring of radius 1 (vertices 12..23)
    for edge in mesh.edges:
        a, b = edge.vertices
        if a in middle and b in middle:
            edge.use_edge_sharp = True
    mesh_data.add_face_group(ob, "Center", [center])


def cylinder_rings() -> None:
    cylinder()
    ob = bpy.data.objects["Cylinder"]
    ob.name = ob.data.name = "Rings"
    mesh = ob.data
    z = [v.co.z for v in mesh.vertices]
    levels = sorted(set(round(h, 6) for h in z))
    chosen = {levels[0], levels[len(levels) // 2], levels[-1]}
    for edge in mesh.edges:
        a, b = (round(z[v], 6) for v in edge.vertices)
        if a == b and a in chosen:
            edge.use_edge_sharp = True


def two_objects() -> None:
    sheet()
    ob = washer()
    ob.location.x = 4.0


FIXTURES = {
    "grid.blend": grid,
    "cylinder_seam.blend": cylinder,
    "sphere_seams.blend": sphere,
    "closed_cube.blend": closed_cube,
    "ngons.blend": ngons,
    "demo.blend": demo,
    "sharp_open.blend": sheet,
    "sharp_hole.blend": washer,
    "face_map.blend": panel,
    "pins.blend": pinned,
    "ngon_tags.blend": ngon_tags,
    "cylinder_rings.blend": cylinder_rings,
    "two_objects.blend": two_objects,
}


def main(argv: list[str]) -> None:
    parser = argparse.ArgumentParser(description="Rebuild the .blend fixtures.")
    parser.add_argument("out_dir", nargs="?", default=HERE, help="where to write (default: here)")
    parser.add_argument("--only", nargs="+", metavar="FILE", help="rebuild only these files")
    args = parser.parse_args(argv)
    os.makedirs(args.out_dir, exist_ok=True)
    unknown = set(args.only or []) - set(FIXTURES)
    if unknown:
        parser.error(f"unknown fixtures: {', '.join(sorted(unknown))}")
    for filename, build in FIXTURES.items():
        if args.only and filename not in args.only:
            continue
        new_scene()
        build()
        save(args.out_dir, filename)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else [])

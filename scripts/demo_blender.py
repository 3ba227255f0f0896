# SPDX-License-Identifier: GPL-2.0-or-later
"""The demo, inside Blender: unwrap every mesh of the open file with the add-on.

    blender -b --factory-startup blend-fixtures/demo.blend --python-exit-code 1 \
        -P scripts/demo_blender.py -- [OUT_DIR] [--size PIXELS]

Enables the add-on from this checkout, selects all faces of every mesh
object, runs ``uv.constrained_unwrap`` and writes to OUT_DIR (default out/):

- ``demo_unwrapped.blend``: the file with the new UVs (its checker material
  shows them in the viewport);
- ``demo_uv.png``: the UV layout, drawn here with numpy (``uv.export_layout``
  needs a GPU context that ``blender -b`` lacks): faces filled per island,
  flipped faces red, polygon edges dark.

The printed figures are measured from the UV layer written, not taken from
the solver's report. Any failure exits Blender non-zero.
"""

from __future__ import annotations

import argparse
import colorsys
import os
import sys
import time

import addon_utils
import bpy
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse_args() -> argparse.Namespace:
    argv = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else []
    parser = argparse.ArgumentParser(prog="demo_blender.py", description=__doc__.split("\n")[0])
    parser.add_argument("out_dir", nargs="?", default=os.path.join(ROOT, "out"))
    parser.add_argument("--size", type=int, default=1024, help="PNG width and height (pixels)")
    return parser.parse_args(argv)


def get(collection, attribute: str, count: int, dtype) -> np.ndarray:
    buffer = np.empty(count, dtype=dtype)
    collection.foreach_get(attribute, buffer)
    return buffer


class MeshUV:
    """A mesh's loop triangles, polygon sides and active-layer UVs (Object Mode)."""

    def __init__(self, mesh: bpy.types.Mesh):
        mesh.calc_loop_triangles()
        n_tri = len(mesh.loop_triangles)
        n_loops = len(mesh.loops)
        self.uv = get(mesh.uv_layers.active.data, "uv", 2 * n_loops, np.float32).reshape(-1, 2)
        self.tri_loops = get(mesh.loop_triangles, "loops", 3 * n_tri, np.int64).reshape(-1, 3)
        self.tri_polygon = get(mesh.loop_triangles, "polygon_index", n_tri, np.int64)
        start = get(mesh.polygons, "loop_start", len(mesh.polygons), np.int64)
        total = get(mesh.polygons, "loop_total", len(mesh.polygons), np.int64)
        corner = np.arange(n_loops) - np.repeat(start, total)
        self.side_a = np.arange(n_loops)
        self.side_b = np.repeat(start, total) + (corner + 1) % np.repeat(total, total)
        self.polygon_of_loop = np.repeat(np.arange(len(mesh.polygons)), total)
        self.loop_edge = get(mesh.loops, "edge_index", n_loops, np.int64)
        self.edge_seam = get(mesh.edges, "use_seam", len(mesh.edges), bool)
        self.n_polygons = len(mesh.polygons)

    def signed_areas(self) -> np.ndarray:
        a, b, c = (self.uv[self.tri_loops[:, k]].astype(np.float64) for k in range(3))
        return 0.5 * ((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])

    def islands(self) -> np.ndarray:
        """Island of each polygon: polygons joined across non-seam edges."""
        parent = list(range(self.n_polygons))

        def find(i):
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        first_polygon = {}
        for edge, polygon in zip(self.loop_edge.tolist(), self.polygon_of_loop.tolist()):
            if self.edge_seam[edge]:
                continue
            other = first_polygon.setdefault(edge, polygon)
            ra, rb = find(polygon), find(other)
            if ra != rb:
                parent[ra] = rb
        roots = np.array([find(i) for i in range(self.n_polygons)])
        return np.unique(roots, return_inverse=True)[1]


def draw_layout(meshes: list[MeshUV], size: int) -> np.ndarray:
    """RGBA float image (rows bottom-up, as Blender stores pixels) of the UV square."""
    image = np.zeros((size, size, 4), dtype=np.float32)
    image[:] = (0.12, 0.12, 0.13, 1.0)
    grid = (np.arange(size) % max(size // 8, 1)) == 0
    image[grid, :, :3] = image[:, grid, :3] = (0.2, 0.2, 0.22)

    for mesh in meshes:
        island = mesh.islands()
        hues = (np.arange(island.max() + 1) * 0.61803398875) % 1.0
        palette = np.array([colorsys.hsv_to_rgb(h, 0.35, 0.85) for h in hues], dtype=np.float32)
        flipped = mesh.signed_areas() <= 0.0
        colors = palette[island[mesh.tri_polygon]]
        colors[flipped] = (0.9, 0.1, 0.1)
        pixels = mesh.uv[mesh.tri_loops].astype(np.float64) * size  # (T, 3, 2)
        for tri, color in zip(pixels, colors):
            lo = np.clip(np.floor(tri.min(0)).astype(int), 0, size)
            hi = np.clip(np.ceil(tri.max(0)).astype(int) + 1, 0, size)
            if (hi <= lo).any():
                continue
            px, py = np.meshgrid(np.arange(lo[0], hi[0]) + 0.5, np.arange(lo[1], hi[1]) + 0.5)
            a, b, c = tri
            d = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
            if d == 0.0:
                continue
            w1 = ((px - a[0]) * (c[1] - a[1]) - (py - a[1]) * (c[0] - a[0])) / d
            w2 = ((b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0])) / d
            inside = (w1 >= 0) & (w2 >= 0) & (w1 + w2 <= 1)
            image[lo[1] : hi[1], lo[0] : hi[0], :3][inside] = color

        # Polygon edges (not the triangulation's diagonals): seams darker.
        p = mesh.uv[mesh.side_a].astype(np.float64) * size
        q = mesh.uv[mesh.side_b].astype(np.float64) * size
        seam = mesh.edge_seam[mesh.loop_edge]
        steps = np.maximum(np.ceil(np.linalg.norm(q - p, axis=1) * 2).astype(int), 1) + 1
        owner = np.repeat(np.arange(len(p)), steps)
        t = (np.arange(steps.sum()) - np.repeat(np.cumsum(steps) - steps, steps)) / np.repeat(
            steps - 1, steps
        )
        points = p[owner] + (q - p)[owner] * t[:, None]
        ij = np.clip(np.floor(points).astype(int), 0, size - 1)
        image[ij[:, 1], ij[:, 0], :3] = np.where(
            seam[owner][:, None], (0.05, 0.05, 0.08), (0.32, 0.32, 0.36)
        )
    return image


def save_png(pixels: np.ndarray, path: str) -> None:
    size = pixels.shape[0]
    image = bpy.data.images.new("demo_uv", size, size, alpha=True)
    try:
        image.pixels.foreach_set(pixels.reshape(-1))
        image.filepath_raw = path
        image.file_format = "PNG"
        image.save()
    finally:
        bpy.data.images.remove(image)


def main() -> None:
    args = parse_args()
    out_dir = os.path.abspath(args.out_dir)
    os.makedirs(out_dir, exist_ok=True)
    sys.path.insert(0, os.path.join(ROOT, "addon"))

    def fail(error):
        raise error

    addon_utils.enable("constrained_uv", default_set=True, handle_error=fail)
    from constrained_uv import native

    if not native.available():
        raise SystemExit(f"demo: {native.load_error()}")

    objects = [ob for ob in bpy.context.view_layer.objects if ob.type == "MESH"]
    if not objects:
        raise SystemExit("demo: the file has no mesh object")
    for ob in bpy.context.view_layer.objects:
        ob.select_set(ob in objects)
    bpy.context.view_layer.objects.active = objects[0]
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_all(action="SELECT")

    start = time.perf_counter()
    result = bpy.ops.uv.constrained_unwrap()
    seconds = time.perf_counter() - start
    bpy.ops.object.mode_set(mode="OBJECT")
    if result != {"FINISHED"}:
        raise SystemExit(f"demo: uv.constrained_unwrap returned {result}")

    measured = []
    for ob in objects:
        mesh = MeshUV(ob.data)
        if not np.isfinite(mesh.uv).all():
            raise SystemExit(f"demo: {ob.name}: non-finite UVs")
        flipped_polygons = np.unique(mesh.tri_polygon[mesh.signed_areas() <= 0.0])
        measured.append(mesh)
        print(
            f"demo: {ob.name}: {mesh.n_polygons} faces, {mesh.islands().max() + 1} islands, "
            f"{len(flipped_polygons)} flipped, UVs in "
            f"[{mesh.uv.min():.4f}, {mesh.uv.max():.4f}]"
        )
    print(f"demo: uv.constrained_unwrap took {seconds:.2f} s")

    blend_path = os.path.join(out_dir, "demo_unwrapped.blend")
    bpy.context.preferences.filepaths.save_version = 0  # no .blend1 backup
    bpy.ops.wm.save_as_mainfile(filepath=blend_path, compress=True, copy=True)
    png_path = os.path.join(out_dir, "demo_uv.png")
    save_png(draw_layout(measured, args.size), png_path)
    for path in (blend_path, png_path):
        if not os.path.isfile(path):
            raise SystemExit(f"demo: {path} was not written")
        print(f"demo: wrote {path}")


if __name__ == "__main__":
    main()

"""Blender's own Unwrap on a mesh file + case seams; the benchmark baseline.

blender -b --factory-startup --python-exit-code 1 -P tests/bench/blender_unwrap.py -- \
    MESH.off CASE.json OUT.obj [--method ANGLE_BASED|CONFORMAL] [--repeat N]

Builds the mesh from the OFF (vertex and face order kept), marks the case's
seams, selects everything and runs bpy.ops.uv.unwrap(method=..., margin=0)
in Edit Mode. Only the operator call is timed (median of N runs). Writes an
OBJ with the input's v lines in input order, one vt per face corner and
`f v/vt` per face in input order (what uvcheck.py reads), and prints
    BLENDER_UNWRAP method=... faces=... time=SECONDS runs=[...]
"""
import argparse
import json
import os
import statistics
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cgal_meshes import read_off  # noqa: E402


def main(argv):
    ap = argparse.ArgumentParser(prog="blender_unwrap.py")
    ap.add_argument("mesh")
    ap.add_argument("case")
    ap.add_argument("out")
    ap.add_argument("--method", default="ANGLE_BASED", choices=["ANGLE_BASED", "CONFORMAL"])
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args(argv)

    V, F = read_off(args.mesh)
    case = json.load(open(args.case))

    # empty scene, one object built from the file
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob)
    me = bpy.data.meshes.new("bench")
    me.from_pydata(V.tolist(), [], F)
    ob = bpy.data.objects.new("bench", me)
    bpy.context.scene.collection.objects.link(ob)
    bpy.context.view_layer.objects.active = ob
    ob.select_set(True)

    # seams (before Edit Mode, on the plain mesh)
    ev = [0] * (2 * len(me.edges))
    me.edges.foreach_get("vertices", ev)
    edge_of = {(min(a, b), max(a, b)): i for i, (a, b) in enumerate(zip(ev[0::2], ev[1::2]))}
    for a, b in case.get("seams", []):
        e = edge_of.get((min(a, b), max(a, b)))
        if e is None:
            raise SystemExit(f"seam [{a}, {b}] is not an edge of the mesh")
        me.edges[e].use_seam = True
    me.uv_layers.new(name="UVMap")

    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type="FACE")
    bpy.ops.mesh.select_all(action="SELECT")
    runs = []
    for _ in range(max(1, args.repeat)):
        t0 = time.perf_counter()
        r = bpy.ops.uv.unwrap(method=args.method, margin=0)
        runs.append(time.perf_counter() - t0)
        if r != {"FINISHED"}:
            raise SystemExit(f"uv.unwrap returned {r}")
    bpy.ops.object.mode_set(mode="OBJECT")

    # read back: face order and corner order must be the input's
    me = ob.data
    nl = len(me.loops)
    lv = [0] * nl
    me.loops.foreach_get("vertex_index", lv)
    uv = [0.0] * (2 * nl)
    me.uv_layers.active.data.foreach_get("uv", uv)
    starts = [0] * len(me.polygons)
    me.polygons.foreach_get("loop_start", starts)
    if len(me.polygons) != len(F) or len(me.vertices) != len(V):
        raise SystemExit("Blender changed the element counts")
    tmp = args.out + ".part"
    with open(tmp, "w") as f:
        f.write(f"# Blender {bpy.app.version_string} uv.unwrap method={args.method} margin=0\n")
        for x, y, z in V.tolist():
            f.write(f"v {x!r} {y!r} {z!r}\n")
        for i in range(nl):
            f.write(f"vt {uv[2 * i]:.9g} {uv[2 * i + 1]:.9g}\n")
        for fi, fv in enumerate(F):
            s = starts[fi]
            if lv[s:s + len(fv)] != fv:
                raise SystemExit(f"face {fi}: Blender reordered its corners")
            f.write("f " + " ".join(f"{v + 1}/{s + k + 1}" for k, v in enumerate(fv)) + "\n")
    os.replace(tmp, args.out)
    med = statistics.median(runs)
    print(f"BLENDER_UNWRAP method={args.method} faces={len(F)} time={med:.6f} "
          f"runs={json.dumps([round(t, 6) for t in runs])}", flush=True)


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    main(argv)

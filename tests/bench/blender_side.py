"""Inside Blender: one mesh, Blender's own unwrap and ours, interleaved.

blender -b --factory-startup --python-exit-code 1 -P tests/bench/blender_side.py -- \
    --mesh MESH.off --case CASE.json [--constrained CONSTRAINED.json] --out RESULT.json \
    [--repeat 3] [--methods CONFORMAL,ANGLE_BASED,cuv,cuv_constrained] [--addon-root addon]
python3 tests/bench/blender_side.py -- ...   (the same under the pip `bpy` module, 4.3+:
    MINIMUM_STRETCH and the *_min methods then make sense)

Builds the mesh from the OFF file (vertex and face order kept, through
foreach_set: no per-element Python loop), marks the case's seams, and makes
two objects of it: "plain", and "constrained" whose chains (the lines and
circles of CONSTRAINED.json) are marked sharp, which the add-on maps to
lines (open chains) and circles (closed loops). Enables the add-on from
--addon-root (this checkout's addon/ by default, as tests/blender/conftest.py
does; run.py passes its snapshot).

Each round runs every method once, in Edit Mode with all faces selected:
  CONFORMAL, ANGLE_BASED   bpy.ops.uv.unwrap(method=..., margin=0.001) on "plain"
  cuv                      bpy.ops.uv.constrained_unwrap() on "plain"
  cuv_constrained          bpy.ops.uv.constrained_unwrap() on "constrained"
  MINIMUM_STRETCH          Blender 4.3+ only (dropped from the list before)
  cuv_min, cuv_constrained_min   ours with minimize_distortion=True (refine every island)
and only the operator call is timed (perf_counter around it). One untimed
warm-up call of our operator comes first (it loads cuv_native). Inside our
operator the native call (cuv_native.unwrap) and Blender's packer are timed
too, by wrapping them. After the last round the UVs of each method are read
back (foreach_get) for the flipped faces and the distortion (quality()).

Writes RESULT.json: per method the list of run times, native and pack
times, flipped count, plus faces, Blender version.
"""
import argparse
import json
import os
import sys
import time

import bpy  # first: under the pip bpy module it puts addon_utils on the path
import addon_utils  # noqa: E402
import numpy as np

BLENDER_METHODS = ("CONFORMAL", "ANGLE_BASED", "MINIMUM_STRETCH")

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from cgal_meshes import read_off  # noqa: E402


def build_object(name, V, F):
    """A mesh object with V's vertices and F's faces in their order."""
    sizes = np.array([len(f) for f in F], dtype=np.int32)
    loops = np.fromiter((v for f in F for v in f), dtype=np.int32, count=int(sizes.sum()))
    starts = np.zeros(len(F), dtype=np.int32)
    np.cumsum(sizes[:-1], out=starts[1:])
    me = bpy.data.meshes.new(name)
    me.vertices.add(len(V))
    me.vertices.foreach_set("co", np.asarray(V, dtype=np.float32).ravel())
    me.loops.add(len(loops))
    me.loops.foreach_set("vertex_index", loops)
    me.polygons.add(len(F))
    me.polygons.foreach_set("loop_start", starts)
    me.polygons.foreach_set("loop_total", sizes)
    me.update(calc_edges=True)
    me.validate(verbose=False)
    if len(me.polygons) != len(F) or len(me.vertices) != len(V):
        raise SystemExit(f"{name}: Blender changed the element counts")
    me.uv_layers.new(name="UVMap")
    ob = bpy.data.objects.new(name, me)
    bpy.context.scene.collection.objects.link(ob)
    return ob


def edge_index(me):
    ev = np.zeros(2 * len(me.edges), dtype=np.int64)
    me.edges.foreach_get("vertices", ev)
    ev = ev.reshape(-1, 2)
    n = len(me.vertices)
    keys = np.minimum(ev[:, 0], ev[:, 1]) * n + np.maximum(ev[:, 0], ev[:, 1])
    order = np.argsort(keys)
    return keys[order], order, n


def mark_edges(me, pairs, attribute):
    """Sets the boolean edge attribute (use_seam, use_edge_sharp) on the given vertex pairs."""
    if len(pairs) == 0:
        return
    keys, order, n = edge_index(me)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    want = np.minimum(pairs[:, 0], pairs[:, 1]) * n + np.maximum(pairs[:, 0], pairs[:, 1])
    pos = np.searchsorted(keys, want)
    pos = np.minimum(pos, len(keys) - 1)
    if not np.all(keys[pos] == want):
        bad = pairs[keys[pos] != want][0]
        raise SystemExit(f"{attribute}: [{bad[0]}, {bad[1]}] is not an edge of the mesh")
    flags = np.zeros(len(me.edges), dtype=bool)
    me.edges.foreach_get(attribute, flags)
    flags[order[pos]] = True
    me.edges.foreach_set(attribute, flags)


def chain_edges(constraints):
    pairs = []
    for c in constraints:
        v = c["vertices"]
        pairs += list(zip(v, v[1:]))
        if c["type"] == "circle":
            pairs.append((v[-1], v[0]))
    return pairs


def enter_edit(ob):
    if bpy.context.object is not None and bpy.context.object.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    for o in bpy.context.view_layer.objects:
        o.select_set(o == ob)
    bpy.context.view_layer.objects.active = ob
    bpy.ops.object.mode_set(mode="EDIT")
    bpy.ops.mesh.select_mode(type="FACE")
    bpy.ops.mesh.select_all(action="SELECT")


def quality(ob):
    """Flipped faces (signed UV area <= 0, the majority orientation taken as
    positive) and area-weighted distortion of the fan triangles: conformal
    (sigma1 / sigma2) and isometric ((s1 - 1)^2 + (s2 - 1)^2 with the UV area
    scaled to the 3D area), as in the solver's report."""
    me = ob.data
    nl, npoly = len(me.loops), len(me.polygons)
    uv = np.zeros(2 * nl)
    me.uv_layers.active.data.foreach_get("uv", uv)
    uv = uv.reshape(-1, 2)
    co = np.zeros(3 * len(me.vertices))
    me.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    lv = np.zeros(nl, dtype=np.int64)
    me.loops.foreach_get("vertex_index", lv)
    starts = np.zeros(npoly, dtype=np.int64)
    me.polygons.foreach_get("loop_start", starts)
    totals = np.zeros(npoly, dtype=np.int64)
    me.polygons.foreach_get("loop_total", totals)
    # fan triangles (start, start + k, start + k + 1)
    poly = np.repeat(np.arange(npoly), totals - 2)
    k = np.arange(len(poly)) - np.repeat(np.cumsum(totals - 2) - (totals - 2), totals - 2)
    a, b, c = starts[poly], starts[poly] + k + 1, starts[poly] + k + 2
    e1, e2 = uv[b] - uv[a], uv[c] - uv[a]
    uv_area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    poly_area = np.bincount(poly, weights=uv_area, minlength=npoly)
    negative = int((poly_area <= 0).sum())
    flipped = min(negative, npoly - negative)
    sign = 1.0 if negative <= npoly - negative else -1.0
    # 3D triangle in its own 2D frame
    p0, p1, p2 = co[lv[a]], co[lv[b]], co[lv[c]]
    x1, x2 = p1 - p0, p2 - p0
    l1 = np.linalg.norm(x1, axis=1)
    ok = l1 > 0
    ex = x1 / np.where(ok, l1, 1)[:, None]
    n = np.cross(x1, x2)
    area3 = 0.5 * np.linalg.norm(n, axis=1)
    ey = np.cross(n / np.maximum(2 * area3, 1e-300)[:, None], ex)
    X = np.stack([np.stack([l1, np.zeros_like(l1)], 1), np.stack([(x2 * ex).sum(1), (x2 * ey).sum(1)], 1)], 2)
    U = np.stack([e1, e2], 2)
    keep = ok & (area3 > 0)
    J = U[keep] @ np.linalg.inv(X[keep])  # 2x2 Jacobian per triangle
    s = np.linalg.svd(J, compute_uv=False)
    w = area3[keep]
    scale = np.sqrt(w.sum() / max(abs(uv_area).sum(), 1e-300))
    s1, s2 = s[:, 0] * scale, s[:, 1] * scale
    conformal = float((w * (s1 / np.maximum(s2, 1e-300))).sum() / w.sum())
    isometric = float((w * ((s1 - 1) ** 2 + (s2 - 1) ** 2)).sum() / w.sum())
    del sign
    return {"flipped": int(flipped), "conformal": conformal, "isometric": isometric}


class NativeTimer:
    """Wraps cuv_native.unwrap and mesh_data.pack_islands to time them."""

    def __init__(self):
        from constrained_uv import mesh_data, native

        self.module = native.load()
        self.mesh_data = mesh_data
        self.unwrap, self.pack = self.module.unwrap, mesh_data.pack_islands
        self.native = self.packing = 0.0
        self.native_timings = {}

        def timed_unwrap(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                r = self.unwrap(*args, **kwargs)
                self.native_timings = dict(r.get("timings", {}))
                return r
            finally:
                self.native += time.perf_counter() - t0

        def timed_pack(*args, **kwargs):
            t0 = time.perf_counter()
            try:
                return self.pack(*args, **kwargs)
            finally:
                self.packing += time.perf_counter() - t0

        self.module.unwrap = timed_unwrap
        mesh_data.pack_islands = timed_pack

    def reset(self):
        self.native = self.packing = 0.0


def main(argv):
    ap = argparse.ArgumentParser(prog="blender_side.py")
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--constrained")
    ap.add_argument("--out", required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--methods", default="CONFORMAL,ANGLE_BASED,cuv,cuv_constrained")
    ap.add_argument("--addon-root", default=os.path.join(ROOT, "addon"),
                    help="the folder holding constrained_uv/ (run.py passes its snapshot)")
    args = ap.parse_args(argv)
    methods = args.methods.split(",")
    if not args.constrained:
        methods = [m for m in methods if not m.startswith("cuv_constrained")]
    if bpy.app.version < (4, 3, 0) and "MINIMUM_STRETCH" in methods:
        methods.remove("MINIMUM_STRETCH")  # new in Blender 4.3

    t0 = time.perf_counter()
    V, F = read_off(args.mesh)
    case = json.load(open(args.case))
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob)
    plain = build_object("plain", V, F)
    mark_edges(plain.data, case.get("seams", []), "use_seam")
    objects = {"plain": plain}
    n_constraints = 0
    if any(m.startswith("cuv_constrained") for m in methods):
        cons = json.load(open(args.constrained))["constraints"]
        n_constraints = len(cons)
        constrained = build_object("constrained", V, F)
        mark_edges(constrained.data, case.get("seams", []), "use_seam")
        mark_edges(constrained.data, chain_edges(cons), "use_edge_sharp")
        objects["constrained"] = constrained
    setup = time.perf_counter() - t0

    sys.path.insert(0, args.addon_root)
    import constrained_uv  # (this checkout's add-on, or run.py's snapshot of it)

    if not os.path.samefile(os.path.dirname(constrained_uv.__file__),
                            os.path.join(args.addon_root, "constrained_uv")):
        raise SystemExit(f"imported {constrained_uv.__file__}, not the add-on in {args.addon_root}")

    addon_utils.enable("constrained_uv", default_set=True, handle_error=lambda e: (_ for _ in ()).throw(e))
    timer = NativeTimer()

    def call(method):
        ob = objects["constrained" if method.startswith("cuv_constrained") else "plain"]
        if bpy.context.object is not ob or ob.mode != "EDIT":
            enter_edit(ob)
        timer.reset()
        t = time.perf_counter()
        if method in BLENDER_METHODS:
            r = bpy.ops.uv.unwrap(method=method, margin=0.001)
        elif method.endswith("_min"):  # "minimise distortion, keep constraints"
            r = bpy.ops.uv.constrained_unwrap(minimize_distortion=True)
        else:
            r = bpy.ops.uv.constrained_unwrap()
        t = time.perf_counter() - t
        if r != {"FINISHED"}:
            raise SystemExit(f"{method}: the operator returned {r}")
        return t

    results = {m: {"runs": [], "native": [], "pack": []} for m in methods}
    for m in methods:  # warm-up of our operator: cuv_native loads on its first call
        if m.startswith("cuv"):
            call(m)
    for r in range(max(1, args.repeat)):
        for m in methods:
            t = call(m)
            results[m]["runs"].append(t)
            if m.startswith("cuv"):
                results[m]["native"].append(timer.native)
                results[m]["pack"].append(timer.packing)
                results[m]["native_timings"] = timer.native_timings
            if r == args.repeat - 1:
                ob = objects["constrained" if m.startswith("cuv_constrained") else "plain"]
                bpy.ops.object.mode_set(mode="OBJECT")
                results[m].update(quality(ob))
        print(f"BENCH round {r + 1}: " + ", ".join(f"{m} {results[m]['runs'][-1]:.3f}" for m in methods), flush=True)
    import resource
    out = {"mesh": args.mesh, "faces": len(F), "blender": bpy.app.version_string, "setup_seconds": setup,
           "blender_peak_memory_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
           "constraints": n_constraints, "methods": results}
    with open(args.out + ".part", "w") as f:
        json.dump(out, f, indent=1)
    os.replace(args.out + ".part", args.out)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])

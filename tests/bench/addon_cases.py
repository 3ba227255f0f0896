"""The operator's own input to the solver, written as a CLI case.

    blender -b --factory-startup --python-exit-code 1 -P tests/bench/addon_cases.py -- --mesh M.off --case C.json
        [--constrained CONSTRAINTS.json] --out STEM

Builds the object as blender_side.py does (the case's seams marked; with
--constrained the constraint set's chains marked sharp, the add-on's default
tag mapping), runs uv.constrained_unwrap once in Edit Mode and writes what
the add-on handed cuv_native.unwrap: STEM.off (the mesh cut along its seams,
one vertex per UV copy, as the add-on numbers them) and STEM.json (its
constraints and options). The local repair follows small differences in
the map a long way, and the add-on's numbering takes other paths than the
case files' (tests/bench/ab.py --addon runs these cases too).
"""
import argparse
import json
import os
import sys

import addon_utils
import bpy
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import blender_side as bs  # noqa: E402
from cgal_meshes import read_off, write_off  # noqa: E402


def plain(value):
    """numpy scalars and arrays as JSON takes them."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON")


def main(argv):
    ap = argparse.ArgumentParser(prog="addon_cases.py")
    ap.add_argument("--mesh", required=True)
    ap.add_argument("--case", required=True)
    ap.add_argument("--constrained")
    ap.add_argument("--out", required=True, help="STEM: writes STEM.off and STEM.json")
    args = ap.parse_args(argv)
    V, F = read_off(args.mesh)
    case = json.load(open(args.case))
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob)
    ob = bs.build_object("case", V, F)
    bs.mark_edges(ob.data, case.get("seams", []), "use_seam")
    if args.constrained:
        bs.mark_edges(ob.data, bs.chain_edges(json.load(open(args.constrained))["constraints"]), "use_edge_sharp")
    sys.path.insert(0, os.path.join(ROOT, "addon"))
    import constrained_uv  # noqa: F401  (this checkout's add-on)
    from constrained_uv import native

    addon_utils.enable("constrained_uv", default_set=True, handle_error=lambda e: (_ for _ in ()).throw(e))
    module = native.load()
    unwrap, calls = module.unwrap, []

    def recorded(positions, triangles, seams, constraints, options, **kwargs):
        calls.append((np.array(positions), np.array(triangles), np.array(seams), list(constraints), dict(options)))
        return unwrap(positions, triangles, seams, constraints, options, **kwargs)

    module.unwrap = recorded
    try:
        bs.enter_edit(ob)
        if "FINISHED" not in bpy.ops.uv.constrained_unwrap():
            raise SystemExit("addon_cases.py: the operator did not finish")
    finally:
        module.unwrap = unwrap
    if not calls:
        raise SystemExit("addon_cases.py: the operator did not call the solver")
    positions, triangles, seams, constraints, options = calls[-1]  # (the last pass: the one whose map is written)
    write_off(args.out + ".off", positions.reshape(-1, 3), triangles.reshape(-1, 3).tolist())
    out = {"seams": seams.reshape(-1, 2).tolist(), "constraints": constraints, "options": options}
    with open(args.out + ".json", "w") as f:
        json.dump(out, f, default=plain)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])

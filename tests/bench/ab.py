#!/usr/bin/python3
"""Two CLI builds side by side on the benchmark's cases and on shuffled copies of them.

    /usr/bin/python3 tests/bench/ab.py OLD/bin/cuv NEW/bin/cuv [--rounds 2]
        [--meshes lion,man,...] [--shuffles 3] [--plain] [--constrained] [--addon]

The local repair follows small differences in the map a long way, so one
case timed once says little about a change to it: the same mesh with its
vertices and faces numbered otherwise (as the add-on numbers them) can take
twice as long. Each case here is also run as --shuffles copies (build/bench/
ab/): vertices, faces and each face's corners in a seeded random order,
the seams and the constraints renumbered with them, the same geometry.
With --addon each case also runs as the operator hands it to the solver
(tests/bench/addon_cases.py: the mesh cut along its seams in the add-on's
numbering, the constraints from its tag mapping), written once by a
Blender run. Both builds run each case in turn, round after round, under
OPENBLAS_NUM_THREADS=1. The table gives, per case and build, the median
solve seconds (the report's timings without read and write), the repair's
(refine stage's), flipped faces and isometric distortion, then the sums.
Default: the benchmark's constraint sets (--plain for the seams alone,
both flags for both) on the real meshes of 15k faces or more.
"""
import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import constraint_sets  # noqa: E402
import native_stages  # noqa: E402
from cgal_meshes import read_off, write_off  # noqa: E402
from pinned import selected  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
OUT = os.path.join(ROOT, "build", "bench", "ab")
MESHES = ["lion", "cylinder_locally_refined", "lion-head", "mannequin-devil", "man", "diplodocus",
          "armadillo", "bunny00"]


def shuffled(mesh_path, case_path, seed, out_stem):
    """Writes OUT_STEM.off/.json: the case with its elements renumbered at random."""
    V, F = read_off(mesh_path)
    case = json.load(open(case_path))
    rng = random.Random(seed)
    new_of = list(range(len(V)))  # new index of each old vertex
    rng.shuffle(new_of)
    old_of = [0] * len(V)
    for old, new in enumerate(new_of):
        old_of[new] = old
    face_order = list(range(len(F)))  # new face k is old face face_order[k]
    rng.shuffle(face_order)
    new_face = [0] * len(F)
    for k, old in enumerate(face_order):
        new_face[old] = k
    faces = []
    for old in face_order:
        corners = [new_of[v] for v in F[old]]
        turn = rng.randrange(len(corners))
        faces.append(corners[turn:] + corners[:turn])
    write_off(out_stem + ".off", V[old_of], faces)
    out = dict(case, seams=[[new_of[a], new_of[b]] for a, b in case.get("seams", [])])
    constraints = []
    for c in case.get("constraints", []):
        c = dict(c)
        if "vertices" in c:
            c["vertices"] = [new_of[v] for v in c["vertices"]]
        if "vertex" in c:
            c["vertex"] = new_of[c["vertex"]]
        if "edges" in c:
            c["edges"] = [[new_of[a], new_of[b]] for a, b in c["edges"]]
        if "faces" in c:
            c["faces"] = [new_face[t] for t in c["faces"]]
        constraints.append(c)
    out["constraints"] = constraints
    json.dump(out, open(out_stem + ".json", "w"))
    return out_stem + ".off", out_stem + ".json"


def addon_case(mesh_path, seams_case, constrained, out_stem):
    """OUT_STEM.off/.json: what the operator hands the solver for this mesh
    (tests/bench/addon_cases.py, one Blender run; kept once written)."""
    if not (os.path.exists(out_stem + ".off") and os.path.exists(out_stem + ".json")):
        cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "-P",
               os.path.join(HERE, "addon_cases.py"), "--",
               "--mesh", mesh_path, "--case", seams_case, "--out", out_stem]
        if constrained:
            cmd += ["--constrained", constrained]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return out_stem + ".off", out_stem + ".json"


def cases(args):
    out = []
    for name in args.meshes.split(","):
        mesh, seams = selected(name)
        kinds = ([("", seams)] if args.plain else []) + \
                ([("+", constraint_sets.make(name, args.old))] if args.constrained else [])
        for mark, case in kinds:
            out.append((name + mark, mesh, case))
            stem = os.path.join(OUT, f"{name}{mark.replace('+', '_c')}")
            for k in range(1, args.shuffles + 1):
                out.append((f"{name}{mark} s{k}",) + shuffled(mesh, case, k, f"{stem}_s{k}"))
            if args.addon:
                out.append((f"{name}{mark} addon",) + addon_case(mesh, seams, case if mark else None, f"{stem}_addon"))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--meshes", default=",".join(MESHES))
    parser.add_argument("--shuffles", type=int, default=3)
    parser.add_argument("--plain", action="store_true", help="the seams alone")
    parser.add_argument("--constrained", action="store_true", help="the constraint sets (the default)")
    parser.add_argument("--addon", action="store_true",
                        help="each case also as the operator hands it to the solver (Blender, once)")
    args = parser.parse_args()
    if not args.plain:
        args.constrained = True
    os.makedirs(OUT, exist_ok=True)
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    todo = cases(args)
    runs = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.rounds):
            for label, mesh, case in todo:
                for build in (args.old, args.new):
                    runs.setdefault((label, build), []).append(native_stages.run_once(build, mesh, case, tmp))

    def cell(rs):
        solve = statistics.median(sum(v for k, v in r["timings"].items() if k not in ("read", "write")) for r in rs)
        repair = statistics.median(r["timings"].get("refine", 0.0) for r in rs)
        return solve, repair, len(rs[0]["flipped_faces"]), rs[0]["distortion"]["isometric"]

    print("| case | old s (repair) | new s (repair) | new / old | flipped old / new | isometric old / new |")
    print("|---|---|---|---|---|---|")
    sums = [0.0, 0.0]
    for label, _, _ in todo:
        a, b = cell(runs[(label, args.old)]), cell(runs[(label, args.new)])
        sums[0] += a[0]
        sums[1] += b[0]
        print(f"| {label} | {a[0]:.3f} ({a[1]:.3f}) | {b[0]:.3f} ({b[1]:.3f}) | {b[0] / a[0]:.2f} | "
              f"{a[2]} / {b[2]} | {a[3]:.3g} / {b[3]:.3g} |")
    print(f"| all {len(todo)} | {sums[0]:.3f} | {sums[1]:.3f} | {sums[1] / sums[0]:.2f} | | |")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Pins far from the map's own scale: the CLI on each benchmark mesh with two pins.

    /usr/bin/python3 tests/bench/pinned.py [--cuv build/bin/cuv] [--before OTHER_CUV]
        [--repeat 3] [MESH ...]

For each mesh (default: the real single-island meshes of 15k faces or
more) and each of its cases, its seams alone and with its constraint set
(the benchmark's own, made here if missing: cgal_meshes.py,
constraint_sets.py), adds two pins, at the vertices of least and greatest
x, held at (0, 0) and (0.5, 0.2): a few hundred times closer together
than the map of the mesh's own size puts them, as UVs laid out in the
unit square are. Runs `cuv unwrap` --repeat times per case (with
--before, that binary's runs interleaved with --cuv's) under
OPENBLAS_NUM_THREADS=1 and prints a table: median seconds, re-weighting
iterations, flipped faces and isometric distortion from the report.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import constraint_sets  # noqa: E402
import native_stages  # noqa: E402
from cgal_meshes import read_off  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "build", "bench")
MESHES = ["lion", "cylinder_locally_refined", "mannequin-devil", "man", "diplodocus", "armadillo",
          "bunny00", "fandisk_large"]
PINS = ([0.0, 0.0], [0.5, 0.2])


def pinned_case(mesh, case_path, out_path):
    xs = [v[0] for v in read_off(mesh)[0]]
    ends = (xs.index(min(xs)), xs.index(max(xs)))
    case = json.load(open(case_path))
    case["constraints"] = case.get("constraints", []) + [
        {"type": "pin", "vertex": v, "uv": uv} for v, uv in zip(ends, PINS)
    ]
    with open(out_path, "w") as handle:
        json.dump(case, handle)


def selected(name):
    """The benchmark's mesh and seams case for a CGAL mesh (cgal_meshes.py)."""
    path = os.path.join(BENCH, "selected.json")
    if not os.path.exists(path):
        subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(__file__), "cgal_meshes.py"), "--quiet"],
                       check=True)
    s = {s["name"]: s for s in json.load(open(path))}[name]
    return os.path.join(ROOT, s["mesh"]), os.path.join(ROOT, s["case"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cuv", default=os.path.join(ROOT, "build", "bin", "cuv"))
    parser.add_argument("--before", help="another cuv binary, run interleaved and shown first")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("meshes", nargs="*", default=MESHES)
    args = parser.parse_args()
    os.environ["OPENBLAS_NUM_THREADS"] = "1"  # (the CLI runs inherit it)
    binaries = [b for b in (args.before, args.cuv) if b]
    print("| mesh | case | " + " | ".join(f"{name} s / it. / flips / isometric" for name in
                                         (["before", "after"] if args.before else ["cuv"])) + " |")
    print("|---|---|" + "---|" * len(binaries))
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.meshes:
            mesh, plain = selected(name)
            for kind, source in (("seams", plain), ("constrained", constraint_sets.make(name, args.cuv))):
                case = os.path.join(tmp, "case.json")
                pinned_case(mesh, source, case)
                runs = {b: [] for b in binaries}
                for _ in range(args.repeat):
                    for b in binaries:
                        runs[b].append(native_stages.run_once(b, mesh, case, tmp))
                cells = []
                for b in binaries:
                    seconds = statistics.median(r["wall"] for r in runs[b])
                    first = runs[b][0]
                    cells.append(f"{seconds:.3f} / {first['iterations']} / {len(first['flipped_faces'])} / "
                                 f"{first['distortion']['isometric']:.3g}")
                print(f"| {name} | {kind} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""A real mesh cut into many islands, as production meshes are: seams
wherever an edge crosses a plane of a k x k x k grid over the mesh's bounding
box (bunny00 at k = 4: 169 islands of 1 to 4.6k faces). Blender's own unwrap
is fast on many small islands (its solve grows faster than linearly with an
island's size), so the fixed costs of an operator call weigh more here than
on one large island.

usage: tiled.py NAME [--cells 4]   (prints the case's path)
"""
import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cgal_meshes import read_off  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "build", "bench", "tiled")


def tile_seams(V, F, cells):
    """(k, 2) vertex pairs: the edges whose ends lie in different grid cells."""
    V, F = np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64)
    edges = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    lo, hi = V.min(axis=0), V.max(axis=0)
    cell = np.minimum((cells * (V - lo) / np.maximum(hi - lo, 1e-300)).astype(np.int64), cells - 1)
    return edges[(cell[edges[:, 0]] != cell[edges[:, 1]]).any(axis=1)]


def make(name, mesh, cells=4, out=OUT):
    """Writes (if missing) and returns the case path of mesh `name` cut into tiles."""
    os.makedirs(out, exist_ok=True)
    case = os.path.join(out, f"{name}.tiles{cells}.json")
    if not os.path.exists(case):
        V, F = read_off(mesh)
        json.dump({"seams": tile_seams(V, F, cells).tolist(), "constraints": []}, open(case + ".part", "w"))
        os.replace(case + ".part", case)
    return case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("name")
    ap.add_argument("--cells", type=int, default=4)
    args = ap.parse_args()
    selected = {s["name"]: s for s in json.load(open(os.path.join(ROOT, "build", "bench", "selected.json")))}
    print(make(args.name, os.path.join(ROOT, selected[args.name]["mesh"]), args.cells))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Synthetic benchmark meshes: wavy triangle grids and a realistic constraint set.

    /usr/bin/python3 tests/bench/synthetic.py [--sizes 10k,100k,300k,1M]

writes build/bench/synthetic/grid_SIZE.off (a single island: an nx x ny
grid of squares, each cut into two triangles along the same diagonal, over
a gentle height field so that step 1 has curvature to absorb) and
grid_SIZE.json (no seams, no constraints) and grid_SIZE.constrained.json
(the constraint set below). Idempotent: existing files are kept.

The constraint set, "dozens of lines and circles": the grid is divided into
a 6 x 6 board of cells; cells alternate between a line (a horizontal grid
row across the middle 60% of the cell: an open chain along mesh edges) and
a circle (the boundary of the k-ring of the cell's centre vertex: a hexagon
of 6k vertices on this triangulation, k ~ cell size / 5). Chains never
share a vertex, so they do not interact except through the surface.
"""
import argparse
import json
import os

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "build", "bench", "synthetic")
SIZES = {"10k": 10_000, "100k": 100_000, "300k": 300_000, "1M": 1_000_000}


def grid_shape(n_triangles):
    n = int(round(np.sqrt(n_triangles / 2)))
    return n, n  # squares along x and y


def grid(n_triangles):
    """V (n,3), F (m,3) of an nx x ny grid of squares over [0,1]^2 with a
    bump field z = 0.08 sin(3 pi x) sin(2 pi y)."""
    nx, ny = grid_shape(n_triangles)
    xs, ys = np.meshgrid(np.linspace(0, 1, nx + 1), np.linspace(0, ny / nx, ny + 1))
    z = 0.08 * np.sin(3 * np.pi * xs) * np.sin(2 * np.pi * ys)
    V = np.stack([xs.ravel(), ys.ravel(), z.ravel()], axis=1)
    idx = np.arange((nx + 1) * (ny + 1)).reshape(ny + 1, nx + 1)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()
    c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    F = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return V, F.astype(np.int64), (nx, ny)


def vid(nx, i, j):
    return j * (nx + 1) + i


def hexagon(nx, ci, cj, k):
    """Boundary of the k-ring of vertex (ci, cj) on this triangulation
    (diagonal from (i,j) to (i+1,j+1)), counter-clockwise, 6k vertices.
    The neighbours of (i,j) are (+1,0) (+1,+1) (0,+1) (-1,0) (-1,-1) (0,-1)."""
    steps = [(1, 0), (1, 1), (0, 1), (-1, 0), (-1, -1), (0, -1)]
    # start at corner (ci + k, cj), then walk k steps along each side direction
    side = [(0, 1), (-1, 0), (-1, -1), (0, -1), (1, 0), (1, 1)]
    i, j = ci + k, cj
    loop = []
    for di, dj in side:
        for _ in range(k):
            loop.append(vid(nx, i, j))
            i, j = i + di, j + dj
    assert (i, j) == (ci + k, cj) and len(steps) == 6
    return loop


def constraint_set(shape, board=6):
    nx, ny = shape
    cw, ch = nx // board, ny // board
    out = []
    for bj in range(board):
        for bi in range(board):
            i0, j0 = bi * cw, bj * ch
            if (bi + bj) % 2 == 0:  # a line along the row through the cell's middle
                j = j0 + ch // 2
                a, b = i0 + int(0.2 * cw), i0 + int(0.8 * cw)
                out.append({"type": "line", "vertices": [vid(nx, i, j) for i in range(a, b + 1)]})
            else:  # a circle around the cell's centre
                k = max(1, min(cw, ch) // 5)
                out.append({"type": "circle", "vertices": hexagon(nx, i0 + cw // 2, j0 + ch // 2, k)})
    return out


def write_off(path, V, F):
    with open(path + ".part", "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(f, V, fmt="%.9g")
        np.savetxt(f, np.concatenate([np.full((len(F), 1), 3), F], 1), fmt="%d")
    os.replace(path + ".part", path)


def make(name, n_triangles, out=OUT):
    """Writes (if missing) and returns the paths (mesh, plain case, constrained case)."""
    os.makedirs(out, exist_ok=True)
    mesh = os.path.join(out, f"grid_{name}.off")
    plain = os.path.join(out, f"grid_{name}.json")
    constrained = os.path.join(out, f"grid_{name}.constrained.json")
    if not (os.path.exists(mesh) and os.path.exists(plain) and os.path.exists(constrained)):
        V, F, shape = grid(n_triangles)
        write_off(mesh, V, F)
        json.dump({"seams": [], "constraints": []}, open(plain, "w"))
        json.dump({"seams": [], "constraints": constraint_set(shape)}, open(constrained, "w"))
    return mesh, plain, constrained


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default=",".join(SIZES))
    args = ap.parse_args()
    for name in args.sizes.split(","):
        print(*make(name, SIZES[name]))


if __name__ == "__main__":
    main()

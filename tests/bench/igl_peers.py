#!/usr/bin/env python3
"""libigl's ARAP and SLIM parametrisations as further peers (time, distortion).

    python3 -m pip install libigl      # for the pyenv python3, not /usr/bin/python3
    python3 tests/bench/igl_peers.py MESH.off CASE.json --out RESULT.json [--repeat 3]

The mesh is cut along the case's seams (igl.cut_mesh); only meshes that are
then one disk are unwrapped (libigl's ARAP and SLIM start from a harmonic
map with the boundary on a circle). Timed per method, median of --repeat:
  ARAP: harmonic start + igl.arap_precomputation + igl.arap_solve (100 iterations,
        as in libigl's tutorial 503);
  SLIM: harmonic start + igl.slim_precompute (symmetric Dirichlet) + 20
        igl.slim_solve iterations (tutorial 709 runs them one at a time).
Quality as in blender_side.py: flipped faces and area-weighted isometric
distortion ((s1 - 1)^2 + (s2 - 1)^2 with the UV area scaled to the 3D area).
"""
import argparse
import json
import os
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cgal_meshes import read_off  # noqa: E402


def distortion(V, F, uv):
    a, b, c = F[:, 0], F[:, 1], F[:, 2]
    e1, e2 = uv[b] - uv[a], uv[c] - uv[a]
    uv_area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    negative = int((uv_area <= 0).sum())
    flipped = min(negative, len(F) - negative)
    x1, x2 = V[b] - V[a], V[c] - V[a]
    l1 = np.linalg.norm(x1, axis=1)
    n = np.cross(x1, x2)
    area3 = 0.5 * np.linalg.norm(n, axis=1)
    keep = (l1 > 0) & (area3 > 0)
    ex = x1[keep] / l1[keep, None]
    ey = np.cross(n[keep] / (2 * area3[keep])[:, None], ex)
    X = np.stack([np.stack([l1[keep], np.zeros(keep.sum())], 1),
                  np.stack([(x2[keep] * ex).sum(1), (x2[keep] * ey).sum(1)], 1)], 2)
    U = np.stack([e1[keep], e2[keep]], 2)
    s = np.linalg.svd(U @ np.linalg.inv(X), compute_uv=False)
    w = area3[keep]
    scale = np.sqrt(w.sum() / max(abs(uv_area).sum(), 1e-300))
    s1, s2 = s[:, 0] * scale, s[:, 1] * scale
    return {"flipped": flipped, "isometric": float((w * ((s1 - 1) ** 2 + (s2 - 1) ** 2)).sum() / w.sum())}


def boundary_loop_count(F):
    directed = {(int(a), int(b)) for f in F for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    nxt = {a: b for a, b in directed if (b, a) not in directed}
    seen, loops = set(), 0
    for s in nxt:
        if s in seen:
            continue
        loops += 1
        v = s
        while v not in seen:
            seen.add(v)
            v = nxt[v]
    return loops


def main():
    import igl

    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("case")
    ap.add_argument("--out", required=True)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    V, F = read_off(args.mesh)
    if any(len(f) != 3 for f in F):
        raise SystemExit("triangles only")
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    seams = {tuple(sorted(e)) for e in json.load(open(args.case)).get("seams", [])}
    if seams:
        C = np.array([[tuple(sorted((f[k], f[(k + 1) % 3]))) in seams for k in range(3)] for f in F.tolist()])
        V, F, _ = igl.cut_mesh(V, F, C)
    loops = boundary_loop_count(F)
    if loops != 1:
        raise SystemExit(f"not a disk after cutting ({loops} boundary loops)")
    bnd = np.asarray(igl.boundary_loop(F), dtype=np.int64)

    def start():
        bnd_uv = igl.map_vertices_to_circle(np.asfortranarray(V), bnd.astype(np.int32))
        return igl.harmonic(V, F, bnd, bnd_uv, 1)

    def arap():
        uv0 = start()
        data = igl.ARAPData()
        data.max_iter = 100
        data.with_dynamics = False
        igl.arap_precomputation(V, F, 2, np.zeros(0, dtype=np.int32), data)
        return igl.arap_solve(np.zeros((0, 2)), data, uv0)

    def slim():
        uv0 = start()
        data = igl.slim_precompute(np.asfortranarray(V), np.asfortranarray(F.astype(np.int32)), np.asfortranarray(uv0),
                                   igl.SYMMETRIC_DIRICHLET, np.zeros(0, dtype=np.int32), np.zeros((0, 2), order="F"), 0.0)
        return igl.slim_solve(data, 20)

    out = {"faces": len(F)}
    for name, fn in [("arap", arap), ("slim", slim)]:
        times, uv = [], None
        for _ in range(args.repeat):
            t = time.perf_counter()
            uv = np.asarray(fn())[:, :2]
            times.append(time.perf_counter() - t)
        out[name] = {"seconds": statistics.median(times), "runs": times, **distortion(V, F, uv)}
    json.dump(out, open(args.out, "w"), indent=1)
    print(json.dumps(out))


if __name__ == "__main__":
    main()

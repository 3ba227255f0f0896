#!/usr/bin/python3
"""A realistic constraint set on a real mesh: dozens of lines and circles.

    /usr/bin/python3 tests/bench/constraint_sets.py NAME [NAME ...] [--cuv build/bin/cuv]

For a mesh selected by cgal_meshes.py (build/bench/selected.json) writes
build/bench/constrained/NAME.json (and NAME.info.json, a one-line summary):
the case's seams plus
  - lines: shortest edge paths of about 12% of the bounding-box diagonal
    between random vertices (Dijkstra on edge lengths);
  - circles: the boundary loop of the 3-ring of a random vertex (kept only
    when that loop is simple and bounds a disk);
about one of each per 1000 faces, at most 20 of each. Chains share no
vertex, are not adjacent to each other, and keep off the mesh boundary and
the seams, and every circle vertex has at least two triangles on each side
of its loop (a single triangle fixes that side's angle), so that marking their edges sharp in Blender gives back exactly
these chains (the add-on splits sharp edges into chains at branch vertices:
open -> line, closed -> circle). A line never turns inside one triangle
(a corner no rotation can straighten: the two edges are replaced by the
third).

Each set is checked with the CLI: a constraint the solver rejects (named in
its error message) is dropped and the check repeated, so every written set
unwraps. Deterministic (seeded by the mesh name).
"""
import argparse
import heapq
import json
import os
import re
import subprocess
import sys
import tempfile
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cgal_meshes import read_off  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "build", "bench")
OUT = os.path.join(BENCH, "constrained")


class Mesh:
    def __init__(self, V, F):
        self.V, self.F = V, F
        self.adj = [dict() for _ in range(len(V))]  # v -> {w: length}
        self.faces_of = [[] for _ in range(len(V))]
        count = {}
        for fi, f in enumerate(F):
            for a, b in zip(f, f[1:] + f[:1]):
                l = float(np.linalg.norm(V[a] - V[b]))
                self.adj[a][b] = l
                self.adj[b][a] = l
                k = (min(a, b), max(a, b))
                count[k] = count.get(k, 0) + 1
            for v in f:
                self.faces_of[v].append(fi)
        self.boundary = set()
        for (a, b), c in count.items():
            if c == 1:
                self.boundary.update((a, b))
        used = [v for v in range(len(V)) if self.adj[v]]
        lo, hi = V[used].min(0), V[used].max(0)
        self.diagonal = float(np.linalg.norm(hi - lo))
        self.used = np.array(used)


def dijkstra_path(mesh, a, blocked, length):
    """From a, the first vertex reached at distance >= length and the path
    to it, avoiding blocked vertices; None if none is reachable."""
    dist, prev = {a: 0.0}, {a: -1}
    heap = [(0.0, a)]
    while heap:
        d, v = heapq.heappop(heap)
        if d > dist[v]:
            continue
        if d >= length:
            path = [v]
            while prev[path[-1]] != -1:
                path.append(prev[path[-1]])
            return path[::-1]
        for w, l in mesh.adj[v].items():
            if w in blocked:
                continue
            nd = d + l
            if nd < dist.get(w, float("inf")):
                dist[w], prev[w] = nd, v
                heapq.heappush(heap, (nd, w))
    return None


def straighten(mesh, path):
    """Drop a vertex where the chain turns inside one triangle (a, v, b)."""
    changed = True
    while changed and len(path) > 2:
        changed = False
        for k in range(1, len(path) - 1):
            a, v, b = path[k - 1], path[k], path[k + 1]
            if any(set(mesh.F[f]) == {a, v, b} for f in mesh.faces_of[v]):
                del path[k]
                changed = True
                break
    return path


def ring_loop(mesh, c, k, blocked):
    """The boundary loop of the faces around vertex c within k - 1 rings, as
    an ordered vertex list, or None unless it is one simple loop bounding a
    disk that avoids blocked vertices."""
    hop = {c: 0}
    frontier = [c]
    for r in range(1, k + 1):
        nxt = []
        for v in frontier:
            for w in mesh.adj[v]:
                if w not in hop:
                    hop[w] = r
                    nxt.append(w)
        frontier = nxt
    inner = [v for v, h in hop.items() if h < k]
    faces = {f for v in inner for f in mesh.faces_of[v]}
    edges = {}
    for f in faces:
        fv = mesh.F[f]
        for a, b in zip(fv, fv[1:] + fv[:1]):
            key = (min(a, b), max(a, b))
            edges[key] = edges.get(key, 0) + 1
    nxt = {}
    for f in faces:
        fv = mesh.F[f]
        for a, b in zip(fv, fv[1:] + fv[:1]):
            if edges[(min(a, b), max(a, b))] == 1:
                if a in nxt:
                    return None  # a vertex with two boundary edges leaving: not simple
                nxt[a] = b
    if not nxt:
        return None
    start = next(iter(nxt))
    loop, v = [start], nxt[start]
    while v != start:
        if v not in nxt or len(loop) > len(nxt):
            return None
        loop.append(v)
        v = nxt[v]
    if len(loop) != len(nxt) or len(loop) < 6:
        return None
    verts = {v for f in faces for v in mesh.F[f]}
    if len(verts) - len(edges) + len(faces) != 1:  # Euler characteristic of a disk
        return None
    if any(v in blocked or v in mesh.boundary for v in loop):
        return None
    # Room to bend on both sides: a loop vertex with one triangle on a side
    # has that side's angle fixed, and the circle's angle cannot hold.
    for v in loop:
        inside = sum(1 for f in mesh.faces_of[v] if f in faces)
        if inside < 2 or len(mesh.faces_of[v]) - inside < 2:
            return None
    return loop


def generate(mesh, seams, n_lines, n_circles, seed):
    rng = np.random.default_rng(seed)
    blocked = set(mesh.boundary)
    for a, b in seams:
        blocked.update((a, b))
    lines, circles = [], []

    def block_chain(chain):
        for v in chain:
            blocked.add(v)
            blocked.update(mesh.adj[v])  # keep the next chain one vertex away

    tries = 0
    while (len(lines) < n_lines or len(circles) < n_circles) and tries < 40 * (n_lines + n_circles):
        tries += 1
        v = int(rng.choice(mesh.used))
        if v in blocked:
            continue
        if len(circles) < n_circles and (len(lines) >= n_lines or tries % 2):
            loop = ring_loop(mesh, v, 3, blocked)
            if loop:
                circles.append(loop)
                block_chain(loop)
                # the inside too: no other chain in the disk
                for f in {f for u in ring_interior(mesh, v, 3) for f in mesh.faces_of[u]}:
                    blocked.update(mesh.F[f])
        elif len(lines) < n_lines:
            path = dijkstra_path(mesh, v, blocked - {v}, 0.12 * mesh.diagonal)
            if path and len(path) >= 4:
                path = straighten(mesh, path)
                if len(path) >= 3:
                    lines.append(path)
                    block_chain(path)
    return lines, circles


def ring_interior(mesh, c, k):
    hop = {c: 0}
    frontier = [c]
    for r in range(1, k):
        nxt = []
        for v in frontier:
            for w in mesh.adj[v]:
                if w not in hop:
                    hop[w] = r
                    nxt.append(w)
        frontier = nxt
    return list(hop)


def check_with_cli(cuv, mesh_path, case, max_drops=30):
    """Drops the constraints the CLI names in its errors until it unwraps."""
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(max_drops):
            path = os.path.join(tmp, "case.json")
            json.dump(case, open(path, "w"))
            p = subprocess.run([cuv, "unwrap", mesh_path, "--constraints", path, "-o",
                                os.path.join(tmp, "o.obj"), "--report", os.path.join(tmp, "r.json")],
                               capture_output=True, text=True)
            if p.returncode == 0:
                return case, json.load(open(os.path.join(tmp, "r.json")))
            m = re.search(r"constraints? ([0-9, ]+)", p.stderr)
            if not m:
                raise RuntimeError(f"{mesh_path}: {p.stderr.strip()}")
            bad = {int(x) for x in m.group(1).replace(" ", "").split(",") if x}
            case["constraints"] = [c for i, c in enumerate(case["constraints"]) if i not in bad]
    raise RuntimeError(f"{mesh_path}: still failing after {max_drops} drops")


def make(name, cuv, force=False):
    """Writes (if missing) and returns build/bench/constrained/NAME.json."""
    os.makedirs(OUT, exist_ok=True)
    out = os.path.join(OUT, name + ".json")
    if os.path.exists(out) and not force:
        return out
    selected = {s["name"]: s for s in json.load(open(os.path.join(BENCH, "selected.json")))}
    s = selected[name]
    mesh_path = os.path.join(ROOT, s["mesh"])
    V, F = read_off(mesh_path)
    base = json.load(open(os.path.join(ROOT, s["case"])))
    mesh = Mesh(np.asarray(V, float), F)
    n = int(min(20, max(3, len(F) // 1000)))
    lines, circles = generate(mesh, base.get("seams", []), n, n, zlib.crc32(name.encode()))
    case = {"seams": base.get("seams", []),
            "constraints": [{"type": "line", "vertices": l} for l in lines] +
                           [{"type": "circle", "vertices": c} for c in circles]}
    case, report = check_with_cli(cuv, mesh_path, case)
    note = (f"{sum(c['type'] == 'line' for c in case['constraints'])} lines, "
                    f"{sum(c['type'] == 'circle' for c in case['constraints'])} circles "
                    f"(generated {len(lines)} + {len(circles)}); cuv: {report['iterations']} iterations, "
                    f"{len(report['flipped_faces'])} flipped")
    json.dump(case, open(out, "w"))
    json.dump({"note": note}, open(out[:-5] + ".info.json", "w"))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("names", nargs="+")
    ap.add_argument("--cuv", default=os.path.join(ROOT, "build", "bin", "cuv"))
    ap.add_argument("--force", action="store_true")
    args = ap.parse_args()
    for name in args.names:
        path = make(name, args.cuv, args.force)
        print(name, json.load(open(path[:-5] + ".info.json"))["note"])


if __name__ == "__main__":
    main()

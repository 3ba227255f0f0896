#!/usr/bin/python3
"""Real meshes from CGAL's example data as unwrap cases.

Extracts data/meshes/*.off from /usr/share/doc/libcgal-dev/data.tar.gz into
build/bench/meshes/ (idempotent), classifies every mesh's topology, prints a
table, and for the selected ones (single component, manifold, genus 0, at
most --max-faces faces) writes build/bench/cases/NAME.json:
  disk / holed (genus 0, >= 1 boundary loop): no seams;
  closed (genus 0, no boundary): one seam path cutting it into a disk, the
    shortest edge path (Dijkstra on edge lengths) between the two ends of a
    double-sweep approximate geodesic diameter.
The list of selected cases goes to build/bench/selected.json.

Meshes that /work/shared/tools/uvcheck.py cannot read as they are (COFF
colours, ...) are rewritten as plain OFF (same vertex and face order) into
build/bench/clean/NAME.off, and that copy is the case's mesh.

usage: cgal_meshes.py [--max-faces 80000] [--quiet]
"""
import argparse
import heapq
import json
import os
import sys
import tarfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "build", "bench")
TARBALL = "/usr/share/doc/libcgal-dev/data.tar.gz"
UVCHECK_DIR = "/work/shared/tools"


def extract(dest):
    """Extract data/meshes/*.off into dest, skipping files already there."""
    os.makedirs(dest, exist_ok=True)
    names = []
    with tarfile.open(TARBALL) as tar:
        for m in tar.getmembers():
            d, base = os.path.split(m.name)
            if not (m.isfile() and d == "data/meshes" and base.endswith(".off")):
                continue
            names.append(base)
            out = os.path.join(dest, base)
            if os.path.exists(out) and os.path.getsize(out) == m.size:
                continue
            with tar.extractfile(m) as src, open(out + ".part", "wb") as dst:
                dst.write(src.read())
            os.replace(out + ".part", out)
    return sorted(names)


def read_off(path):
    """OFF / COFF / NOFF ... : first three numbers of each vertex line, the
    index list of each face line (trailing colours ignored). Falls back to a
    plain token stream if the file does not keep one element per line."""
    lines = []
    with open(path, errors="replace") as f:
        for line in f:
            line = line.split("#")[0].split()
            if line:
                lines.append(line)
    head = lines[0]
    if not head[0].upper().endswith("OFF"):
        raise ValueError("no OFF header")
    counts, body = head[1:], lines[1:]
    if not counts:
        counts, body = body[0], body[1:]
    nv, nf = int(counts[0]), int(counts[1])
    try:
        V = np.array([[float(x) for x in ln[:3]] for ln in body[:nv]])
        F = [[int(x) for x in ln[1:1 + int(ln[0])]] for ln in body[nv:nv + nf]]
        if V.shape != (nv, 3) or len(F) != nf or any(len(f) != int(ln[0]) for f, ln in zip(F, body[nv:])):
            raise ValueError
    except (ValueError, IndexError):  # not line-structured: plain token stream
        toks = [t for ln in body for t in ln]
        V = np.array(toks[:3 * nv], float).reshape(nv, 3)
        i, F = 3 * nv, []
        for _ in range(nf):
            n = int(toks[i])
            F.append([int(t) for t in toks[i + 1:i + 1 + n]])
            i += 1 + n
    return V, F


def uvcheck_reads_same(path, V, F):
    sys.path.insert(0, UVCHECK_DIR)
    import uvcheck  # noqa: E402  (the checker's own reader)
    try:
        V2, F2 = uvcheck.read_mesh(path)
    except Exception:
        return False
    return V2.shape == V.shape and np.array_equal(V2, V) and [list(f) for f in F2] == F


def write_off(path, V, F):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for x, y, z in V:
            f.write(f"{x!r} {y!r} {z!r}\n")
        for fv in F:
            f.write(f"{len(fv)} {' '.join(map(str, fv))}\n")


class DSU:
    def __init__(self, n):
        self.p = list(range(n))

    def find(self, x):
        p = self.p
        while p[x] != x:
            p[x] = p[p[x]]
            x = p[x]
        return x

    def union(self, a, b):
        a, b = self.find(a), self.find(b)
        if a != b:
            self.p[a] = b


def topology(V, F):
    """Counts and manifold checks. Vertices not used by any face are ignored
    in the Euler characteristic (and counted as 'unused')."""
    t = {"V": len(V), "F": len(F), "max_face_size": max(map(len, F)),
         "triangles_only": all(len(f) == 3 for f in F)}
    t["bad_faces"] = sum(1 for f in F if len(set(f)) != len(f) or len(f) < 3
                         or min(f) < 0 or max(f) >= len(V))
    used = sorted({v for f in F for v in f})
    t["unused_vertices"] = len(V) - len(used)
    edges = {}  # (lo, hi) -> list of (face, forward?)
    for fi, f in enumerate(F):
        for a, b in zip(f, f[1:] + f[:1]):
            edges.setdefault((min(a, b), max(a, b)), []).append((fi, a < b))
    t["E"] = len(edges)
    t["nonmanifold_edges"] = sum(1 for fs in edges.values() if len(fs) > 2)
    t["misoriented_edges"] = sum(1 for fs in edges.values() if len(fs) == 2 and fs[0][1] == fs[1][1])
    # bow-ties: the faces around a vertex must form one fan (corners joined
    # across the vertex's manifold edges)
    corner = {}
    for fi, f in enumerate(F):
        for v in f:
            corner[(fi, v)] = len(corner)
    d = DSU(len(corner))
    for (a, b), fs in edges.items():
        if len(fs) == 2:
            (f0, _), (f1, _) = fs
            d.union(corner[(f0, a)], corner[(f1, a)])
            d.union(corner[(f0, b)], corner[(f1, b)])
    fans = {}
    for (fi, v), c in corner.items():
        fans.setdefault(v, set()).add(d.find(c))
    t["bowtie_vertices"] = sum(1 for s in fans.values() if len(s) > 1)
    t["manifold"] = not (t["bad_faces"] or t["nonmanifold_edges"] or t["misoriented_edges"]
                         or t["bowtie_vertices"])
    # components (faces joined through shared vertices)
    d = DSU(len(V))
    for f in F:
        for v in f[1:]:
            d.union(f[0], v)
    t["components"] = len({d.find(v) for v in used})
    # boundary loops = components of the boundary-edge graph
    bnd = [e for e, fs in edges.items() if len(fs) == 1]
    d = DSU(len(V))
    for a, b in bnd:
        d.union(a, b)
    t["boundary_loops"] = len({d.find(a) for a, _ in bnd})
    t["euler"] = len(used) - len(edges) + len(F)
    g2 = 2 * t["components"] - t["euler"] - t["boundary_loops"]
    t["genus"] = g2 / 2 if g2 % 2 else g2 // 2  # per component if single
    # degenerate (zero-area) triangles of the fan triangulation
    areas = []
    for f in F:
        for k in range(1, len(f) - 1):
            areas.append(np.linalg.norm(np.cross(V[f[k]] - V[f[0]], V[f[k + 1]] - V[f[0]])))
    areas = np.array(areas)
    t["zero_area_tris"] = int((areas <= 1e-12 * max(areas.max(), 1e-300)).sum()) if len(areas) else 0
    return t


def classify(t, max_faces):
    if not t["manifold"]:
        return "non-manifold", False
    if t["components"] != 1:
        return f"{t['components']} components", False
    if t["genus"] != 0:
        return f"genus {t['genus']}", False
    kind = {0: "closed", 1: "disk"}.get(t["boundary_loops"], "holed")
    return kind, t["F"] <= max_faces


def dijkstra(adj, src):
    dist = {src: 0.0}
    prev = {src: -1}
    heap = [(0.0, src)]
    while heap:
        dv, v = heapq.heappop(heap)
        if dv > dist[v]:
            continue
        for w, l in adj[v]:
            nd = dv + l
            if nd < dist.get(w, float("inf")):
                dist[w], prev[w] = nd, v
                heapq.heappush(heap, (nd, w))
    return dist, prev


def seam_path(V, F):
    """Double sweep: farthest vertex a from a start vertex, farthest b from a;
    the shortest a-b edge path, as a list of [u, v] edges."""
    adj = {}
    for f in F:
        for a, b in zip(f, f[1:] + f[:1]):
            l = float(np.linalg.norm(V[a] - V[b]))
            adj.setdefault(a, set()).add((b, l))
            adj.setdefault(b, set()).add((a, l))
    start = min(adj, key=lambda v: tuple(V[v]))  # lexicographically lowest corner
    dist, _ = dijkstra(adj, start)
    a = max(dist, key=dist.get)
    dist, prev = dijkstra(adj, a)
    b = max(dist, key=dist.get)
    path = [b]
    while prev[path[-1]] != -1:
        path.append(prev[path[-1]])
    path.reverse()
    return [[u, v] for u, v in zip(path, path[1:])], dist[b]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-faces", type=int, default=80000)
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args()

    mesh_dir = os.path.join(BENCH, "meshes")
    case_dir = os.path.join(BENCH, "cases")
    clean_dir = os.path.join(BENCH, "clean")
    os.makedirs(case_dir, exist_ok=True)
    names = extract(mesh_dir)

    hdr = f"{'mesh':32} {'V':>6} {'F':>6} {'poly':>4} {'man':>3} {'cc':>3} {'bnd':>3} {'chi':>4} {'g':>3} {'0area':>5}  class / note"
    if not args.quiet:
        print(hdr)
        print("-" * len(hdr))
    selected = []
    for base in names:
        name = base[:-4]
        path = os.path.join(mesh_dir, base)
        try:
            V, F = read_off(path)
            t = topology(V, F)
        except Exception as e:  # unreadable file: report, go on
            if not args.quiet:
                print(f"{name:32} unreadable: {e}")
            continue
        kind, sel = classify(t, args.max_faces)
        note = kind
        if not t["manifold"]:
            why = [k for k in ("bad_faces", "nonmanifold_edges", "misoriented_edges", "bowtie_vertices") if t[k]]
            note += " (" + ", ".join(f"{k}={t[k]}" for k in why) + ")"
        if t["unused_vertices"]:
            note += f", {t['unused_vertices']} unused verts"
        if kind in ("closed", "disk", "holed") and not sel:
            note += ", too large"
        mesh_path = path
        if sel:
            if not uvcheck_reads_same(path, V, F):
                os.makedirs(clean_dir, exist_ok=True)
                mesh_path = os.path.join(clean_dir, base)
                write_off(mesh_path, V, F)
                note += ", rewritten as plain OFF"
            seams, seam_len = ([], 0.0) if kind != "closed" else seam_path(V, F)
            case = {"seams": seams, "constraints": [], "options": {}}
            case_path = os.path.join(case_dir, name + ".json")
            with open(case_path, "w") as f:
                json.dump(case, f)
            selected.append({"name": name, "mesh": os.path.relpath(mesh_path, ROOT),
                             "case": os.path.relpath(case_path, ROOT), "class": kind,
                             "seams": len(seams), "seam_length": seam_len, **t})
            note = "* " + note
        if not args.quiet:
            print(f"{name:32} {t['V']:6} {t['F']:6} {'' if t['triangles_only'] else t['max_face_size']:>4} "
                  f"{'y' if t['manifold'] else 'n':>3} {t['components']:3} {t['boundary_loops']:3} "
                  f"{t['euler']:4} {t['genus']:>3} {t['zero_area_tris']:5}  {note}")
    with open(os.path.join(BENCH, "selected.json"), "w") as f:
        json.dump(selected, f, indent=1)
    print(f"\n{len(selected)} selected (*): "
          + ", ".join(f"{k} {sum(s['class'] == k for s in selected)}" for k in ("disk", "holed", "closed"))
          + f"; cases in {os.path.relpath(case_dir, ROOT)}/, list in build/bench/selected.json")


if __name__ == "__main__":
    main()

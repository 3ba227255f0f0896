#!/usr/bin/python3
"""Constraint sets on real meshes (CGAL data, selected by cgal_meshes.py):
two lines across the surface (the first one along the u axis), a 90-degree
angle between them, and a circle on a hole loop where the mesh has one.
Writes build/bench/constraint_cases/NAME.json (seams kept from the plain
case). Then runs the cuv CLI and Blender's Angle Based unwrap on each, and
uvcheck.py on both outputs (Blender knows no constraints: its residuals
show what an after-the-fact straightening would have to fix).

usage: constraint_cases.py [--only NAME,...] [--all]
  --all  every disk and holed mesh of at least 150 faces
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cgal_meshes import dijkstra, read_off  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "build", "bench")
OUTDIR = os.path.join(BENCH, "constraint_cases")
UVCHECK = "/work/shared/tools/uvcheck.py"
CUV = os.environ.get("CUV_BIN", os.path.join(ROOT, "build", "bin", "cuv"))
BLENDER_SCRIPT = os.path.join(ROOT, "tests", "bench", "blender_unwrap.py")
MESHES = ["nefertiti", "three_peaks", "mushroom", "lion-head", "mannequin-devil",
          "head", "holes", "mech-holes-shark", "lion", "pig"]


def adjacency(V, F):
    adj, faces_of = {}, {}
    for fi, f in enumerate(F):
        for a, b in zip(f, f[1:] + f[:1]):
            l = float(np.linalg.norm(V[a] - V[b]))
            adj.setdefault(a, set()).add((b, l))
            adj.setdefault(b, set()).add((a, l))
        for v in f:
            faces_of.setdefault(v, set()).add(fi)
    return adj, faces_of


def shortest_path(adj, a, b):
    _, prev = dijkstra(adj, a)
    path = [b]
    while prev[path[-1]] != -1:
        path.append(prev[path[-1]])
    return path[::-1]


def without_single_triangle_corners(path, F, faces_of):
    """Where the chain turns inside one triangle (a, v, b) no rotation can
    straighten it: go straight from a to b instead (that is an edge)."""
    changed = True
    while changed:
        changed = False
        for k in range(1, len(path) - 1):
            a, v, b = path[k - 1], path[k], path[k + 1]
            if any(set(F[f]) == {a, v, b} for f in faces_of[v]):
                del path[k]
                changed = True
                break
    return path


def nearest_vertex(V, used, p):
    d = np.linalg.norm(V[used] - p, axis=1)
    return int(used[int(np.argmin(d))])


def boundary_loops(F):
    count, nxt = {}, {}
    for f in F:
        for a, b in zip(f, f[1:] + f[:1]):
            count[frozenset((a, b))] = count.get(frozenset((a, b)), 0) + 1
    for f in F:
        for a, b in zip(f, f[1:] + f[:1]):
            if count[frozenset((a, b))] == 1:
                nxt[a] = b
    loops, seen = [], set()
    for s in nxt:
        if s in seen:
            continue
        loop, v = [], s
        while v not in seen:
            seen.add(v)
            loop.append(v)
            v = nxt[v]
        loops.append(loop)
    return loops


def make_case(name, V, F, base_case):
    adj, faces_of = adjacency(V, F)
    used = np.array(sorted(adj))
    X = V[used]
    c = X.mean(0)
    _, s, vt = np.linalg.svd(X - c, full_matrices=False)
    spread = s / np.sqrt(len(X))
    d1, d2 = vt[0] * spread[0], vt[1] * spread[1]
    # two lines that do not cross: one along the main axis, one across it beside
    a1, b1 = nearest_vertex(V, used, c - 0.8 * d1 - 0.5 * d2), nearest_vertex(V, used, c + 0.8 * d1 - 0.5 * d2)
    a2, b2 = nearest_vertex(V, used, c + 0.6 * d1 - 0.1 * d2), nearest_vertex(V, used, c + 0.6 * d1 + 1.2 * d2)
    line1 = without_single_triangle_corners(shortest_path(adj, a1, b1), F, faces_of)
    line2 = without_single_triangle_corners(shortest_path(adj, a2, b2), F, faces_of)
    shared = [k for k, v in enumerate(line2) if v in set(line1)]
    if shared:  # rare: keep them apart, line 2 stops before it meets line 1
        line2 = line2[:max(shared[0], 2)] if shared[0] >= 2 else line2[shared[-1] + 1:]
    constraints = [
        {"type": "line", "vertices": line1, "axis": "u"},
        {"type": "line", "vertices": line2},
        {"type": "angle", "edges": [line1[:2], line2[:2]], "degrees": 90},
    ]
    loops = boundary_loops(F)
    if len(loops) > 1:  # a hole whose every vertex has room to bend (no ear)
        outer = max(loops, key=lambda l: sum(np.linalg.norm(V[l[i]] - V[l[i - 1]]) for i in range(len(l))))
        holes = [l for l in loops if l is not outer and len(l) >= 5 and all(len(faces_of[v]) >= 2 for v in l)
                 and not (set(l) & (set(line1) | set(line2)))]
        if holes:
            constraints.append({"type": "circle", "vertices": min(holes, key=len)})
    case = dict(base_case)
    case["constraints"] = constraints
    return case


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=1200)
    return p.returncode, (p.stderr + p.stdout).strip().splitlines()


def uvcheck(mesh, case, obj):
    code, out = run(["/usr/bin/python3", UVCHECK, mesh, case, obj, "--json"])
    return json.loads(out[-1]) if code == 0 else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", default="")
    ap.add_argument("--all", action="store_true")
    ap.add_argument("--cuv-only", action="store_true",
                    help="reuse the written cases and Blender's earlier output (no Blender run); time the CLI")
    args = ap.parse_args()
    selected = {s["name"]: s for s in json.load(open(os.path.join(BENCH, "selected.json")))}
    names = args.only.split(",") if args.only else [n for n in MESHES if n in selected]
    if args.all:
        names = [n for n, s in selected.items() if s["class"] in ("disk", "holed") and s["F"] >= 150]
    os.makedirs(OUTDIR, exist_ok=True)
    rows = []
    for name in names:
        s = selected[name]
        mesh = os.path.join(ROOT, s["mesh"])
        clean = os.path.join(BENCH, "clean", name + ".off")
        if os.path.exists(clean):
            mesh = clean
        V, F = read_off(mesh)
        V = np.asarray(V, float)
        case_path = os.path.join(OUTDIR, name + ".json")
        if args.cuv_only and os.path.exists(case_path):
            case = json.load(open(case_path))
        else:
            case = make_case(name, V, F, json.load(open(os.path.join(ROOT, s["case"]))))
            json.dump(case, open(case_path, "w"))
        row = {"mesh": name, "faces": len(F), "constraints": [c["type"] for c in case["constraints"]]}
        cuv_obj, abf_obj = os.path.join(OUTDIR, name + ".cuv.obj"), os.path.join(OUTDIR, name + ".abf.obj")
        report = os.path.join(OUTDIR, name + ".cuv.report.json")
        t0 = time.time()
        code, out = run([CUV, "unwrap", mesh, "--constraints", case_path, "-o", cuv_obj, "--report", report])
        row["cuv_seconds"] = time.time() - t0
        row["cuv"] = uvcheck(mesh, case_path, cuv_obj) if code == 0 else {"error": out[-1] if out else code}
        if code == 0:
            rep = json.load(open(report))
            row["cuv_iterations"] = rep["iterations"]
            row["cuv_stages"] = [(i.get("stage"), i.get("refine_iterations")) for i in rep.get("islands", [])
                                 if i.get("stage") != "reweighting"]
        if args.cuv_only:
            row["abf"] = uvcheck(mesh, case_path, abf_obj) if os.path.exists(abf_obj) else None
            rows.append(row)
            print_row(row)
            continue
        code, out = run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "-P", BLENDER_SCRIPT,
                         "--", mesh, case_path, abf_obj, "--method", "ANGLE_BASED", "--repeat", "1"])
        row["abf"] = uvcheck(mesh, case_path, abf_obj) if code == 0 else {"error": out[-1] if out else code}
        rows.append(row)
        print_row(row)
    with open(os.path.join(BENCH, "constraint_cases_cuv.md" if args.cuv_only else "constraint_cases.md"), "w") as f:
        f.write(table(rows))
    print(table(rows))


def summary(r):
    if r is None or "error" in r:
        return ["FAIL: %s" % (r or {}).get("error", "uvcheck"), "", "", ""]
    worst = max([c["residual"] for c in r["constraints"]], default=0.0)
    return ["%d" % r["flipped"], "%.1e" % worst, "%.3g" % r["isometric_energy"], "%d" % r["cut_non_seam_edges"]]


def print_row(row):
    print(row["mesh"], row["faces"], row["constraints"], "cuv:", summary(row["cuv"]), "abf:", summary(row["abf"]),
          "%.2fs" % row.get("cuv_seconds", 0), row.get("cuv_stages", ""), flush=True)


def table(rows):
    out = ["| mesh | faces | constraints | cuv flipped | cuv worst residual | cuv isometric | cuv cut | cuv iterations "
           "| ABF flipped | ABF worst residual | ABF isometric | ABF cut |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append("| %s | %d | %s | %s | %s | %s |" % (
            r["mesh"], r["faces"], " ".join(r["constraints"]), " | ".join(summary(r["cuv"])),
            r.get("cuv_iterations", ""), " | ".join(summary(r["abf"]))))
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    main()

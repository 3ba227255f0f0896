#!/usr/bin/env python3
"""Writes the bad-input catalogue: meshes/*.obj|off|ply, cases/*.json and
catalogue.json, the one list of cases and expected behaviours that the C++
tests (library and CLI, tests/cpp/test_bad_input_catalogue.cpp) and the
Python module tests (tests/python/test_bad_input_module.py) both run. The
meshes double as the fuzzers' seed corpus (tests/fuzz/).

Deterministic: running it again rewrites the same bytes. Usage:
    python3 tests/bad_input/make_catalogue.py

Each case: the mesh file, an optional case file (seams, constraints,
options), and either
  "expect": "error"  with "message", the exact text the library and the
                     module raise and the CLI prints after "cuv: error: "
                     ({mesh} and {case} stand for the files' paths), or
  "expect": "unwrap" with the checks made from the UVs alone: every UV
                     finite, no flipped face, the corners of a vertex agree
                     across every non-seam edge, "islands" islands and, with
                     "isometric", every edge keeps its 3D length.
"cli_only": the case only exists for files (a polygon mesh, a file that is
not JSON, ...). "reliability" is the row of ../shared/docs/reliability.md
and "blender" what Blender 3.4.1's own unwrap did there.
"""

import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def fmt(x):
    if isinstance(x, str):
        return x
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(float(x)) if x != int(x) or abs(x) >= 1e16 else str(int(x))


def grid(n, height=None, size=1.0):
    """(n+1)^2 vertices on [0, size]^2, 2 n^2 counter-clockwise triangles."""
    verts = []
    for r in range(n + 1):
        for s in range(n + 1):
            x, y = size * s / n, size * r / n
            verts.append([x, y, height(s / n, r / n) if height else 0.0])
    tris = []
    w = n + 1
    for r in range(n):
        for s in range(n):
            a = r * w + s
            tris += [[a, a + 1, a + w + 1], [a, a + w + 1, a + w]]
    return verts, tris


def bump(x, y):
    rho2 = ((x - 0.5) ** 2 + (y - 0.5) ** 2) / 0.09
    return 0.3 * (1 - rho2) ** 3 if rho2 < 1 else 0.0


def irregular(n, scale=1.0, offset=(0.0, 0.0, 0.0)):
    """A planar grid with deterministic jitter, tilted into a general plane."""
    verts, tris = grid(n)
    for r in range(1, n):
        for s in range(1, n):
            i = r * (n + 1) + s
            verts[i][0] += 0.3 / n * math.sin(12.9898 * i)
            verts[i][1] += 0.3 / n * math.cos(78.233 * i)
    c, s_ = math.cos(0.7), math.sin(0.7)
    out = []
    for x, y, z in verts:
        p = [x, c * y - s_ * z, s_ * y + c * z]
        out.append([scale * p[k] + offset[k] for k in range(3)])
    return out, tris


def tube(rings, sectors, radius=0.5, length=1.0):
    verts = []
    for r in range(rings + 1):
        for s in range(sectors):
            phi = 2 * math.pi * s / sectors
            verts.append([radius * math.cos(phi), radius * math.sin(phi), length * r / rings])
    tris = []
    for r in range(rings):
        for s in range(sectors):
            a, b = r * sectors + s, r * sectors + (s + 1) % sectors
            c, d = b + sectors, a + sectors
            tris += [[a, b, c], [a, c, d]]
    return verts, tris


def uv_sphere(rings, sectors):
    verts = [[0.0, 0.0, 1.0]]
    for i in range(1, rings):
        t = math.pi * i / rings
        for j in range(sectors):
            p = 2 * math.pi * j / sectors
            verts.append([math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)])
    verts.append([0.0, 0.0, -1.0])
    south = len(verts) - 1
    ring = lambda i, j: 1 + (i - 1) * sectors + j % sectors
    tris = []
    for j in range(sectors):
        tris.append([0, ring(1, j), ring(1, j + 1)])
    for i in range(1, rings - 1):
        for j in range(sectors):
            a, b, c, d = ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)
            tris += [[a, b, c], [a, c, d]]
    for j in range(sectors):
        tris.append([south, ring(rings - 1, j + 1), ring(rings - 1, j)])
    meridian = [[0, ring(1, 0)]] + [[ring(i, 0), ring(i + 1, 0)] for i in range(1, rings - 1)] + [
        [ring(rings - 1, 0), south]]
    return verts, tris, meridian


def torus(rings, sectors, R=1.0, r=0.35):
    verts = []
    for i in range(rings):
        u = 2 * math.pi * i / rings
        for j in range(sectors):
            v = 2 * math.pi * j / sectors
            verts.append([(R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u), r * math.sin(v)])
    idx = lambda i, j: (i % rings) * sectors + j % sectors
    tris = []
    for i in range(rings):
        for j in range(sectors):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            tris += [[a, b, c], [a, c, d]]
    return verts, tris, idx


def moebius(n=24, width=0.3):
    verts = []
    for i in range(n):
        t = 2 * math.pi * i / n
        for side in (-1, 1):
            w = side * width * 0.5
            verts.append([(1 + w * math.cos(t / 2)) * math.cos(t), (1 + w * math.cos(t / 2)) * math.sin(t),
                          w * math.sin(t / 2)])
    tris = []
    for i in range(n):
        a, b = 2 * i, 2 * i + 1
        if i + 1 < n:
            c, d = 2 * (i + 1), 2 * (i + 1) + 1
        else:
            c, d = 1, 0  # the half twist: the strip comes back upside down
        tris += [[a, c, d], [a, d, b]]
    return verts, tris


def write_obj(name, verts, faces, lines=()):
    path = os.path.join(HERE, "meshes", name)
    with open(path, "w") as f:
        for v in verts:
            f.write("v %s %s %s\n" % tuple(fmt(x) for x in v))
        for l in lines:
            f.write("l %s\n" % " ".join(str(i + 1) for i in l))
        for face in faces:
            f.write("f %s\n" % " ".join(i if isinstance(i, str) else str(i + 1) for i in face))
    return "meshes/" + name


def write_off(name, verts, faces):
    path = os.path.join(HERE, "meshes", name)
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(verts), len(faces)))
        for v in verts:
            f.write("%s %s %s\n" % tuple(fmt(x) for x in v))
        for face in faces:
            f.write("%d %s\n" % (len(face), " ".join(str(i) for i in face)))
    return "meshes/" + name


def write_ply(name, verts, faces):
    path = os.path.join(HERE, "meshes", name)
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\ncomment bad-input catalogue\nelement vertex %d\n" % len(verts))
        f.write("property double x\nproperty double y\nproperty double z\n")
        f.write("element face %d\nproperty list uchar int vertex_indices\nend_header\n" % len(faces))
        for v in verts:
            f.write("%s %s %s\n" % tuple(fmt(x) for x in v))
        for face in faces:
            f.write("%d %s\n" % (len(face), " ".join(str(i) for i in face)))
    return "meshes/" + name


def write_case(name, document=None, text=None):
    path = os.path.join(HERE, "cases", name)
    with open(path, "w") as f:
        f.write(text if text is not None else json.dumps(document, indent=1) + "\n")
    return "cases/" + name


CASES = []


def case(id_, title, mesh, expect, message=None, case_file=None, reliability="", blender="", **extra):
    entry = {"id": id_, "title": title, "mesh": mesh, "expect": expect}
    if case_file:
        entry["case"] = case_file
    if message is not None:
        entry["message"] = message
    entry.update(extra)
    entry["reliability"] = reliability
    entry["blender"] = blender
    CASES.append(entry)


def main():
    os.makedirs(os.path.join(HERE, "meshes"), exist_ok=True)
    os.makedirs(os.path.join(HERE, "cases"), exist_ok=True)
    N = 16  # the bumpy grid of the constraint cases: vertex (s, r) is r * 17 + s
    vid = lambda s, r: r * (N + 1) + s

    # ---- empty and loose -------------------------------------------------------
    case("BI-01a", "empty file", write_obj("empty.obj", [], []), "error",
         "{mesh}: the file has no faces", cli_only=True, reliability="BI-01, row 29",
         blender="poll() failed, context is incorrect")
    v, _ = grid(1)
    case("BI-01b", "only loose vertices and edges, no face", write_obj("loose_only.obj", v, [], lines=[[0, 1], [1, 2]]),
         "error", "{mesh}: the file has no faces", cli_only=True, reliability="BI-01, row 29",
         blender="poll() failed, context is incorrect")
    case("BI-01c", "empty arrays (module) / no triangles", write_off("no_faces.off", v, []), "error",
         "{mesh}: the file has no faces", cli_only=True, reliability="BI-01", blender="CANCELLED, no message")
    v, t = grid(3)
    v = v + [[5.0, 5.0, 5.0], [6.0, 5.0, 5.0], [float("nan"), 0.0, 0.0]]
    case("BI-16", "loose vertices (one of them NaN) and loose edges beside faces",
         write_obj("loose_parts.obj", v, t, lines=[[16, 17], [0, 16]]), "unwrap", islands=1, isometric=True,
         reliability="BI-16, row 30", blender="FINISHED, loose parts ignored")

    # ---- non-finite and extreme coordinates ----------------------------------------
    v, t = grid(4)
    v[7][1] = float("nan")
    case("BI-02a", "NaN coordinate", write_obj("nan_coordinate.obj", v, t), "error",
         "vertex 7 has a non-finite coordinate", reliability="BI-02, row 18",
         blender="FINISHED, no message; NaN read as 0, wrong UVs")
    v, t = grid(4)
    v[3][2] = float("inf")
    v[12][0] = float("-inf")
    case("BI-02b", "+inf and -inf coordinates (PLY)", write_ply("inf_coordinates.ply", v, t), "error",
         "2 vertices have non-finite coordinates: 3, 12", reliability="BI-02, row 19",
         blender="FINISHED, no message; wrong UVs")
    v, t = grid(2)
    for p in v[:3]:
        p[:] = [float("nan")] * 3
    case("BI-02c", "a triangle of all-NaN vertices (OFF)", write_off("all_nan_triangle.off", v, t), "error",
         "3 vertices have non-finite coordinates: 0, 1, 2", reliability="BI-02, row 20", blender="a sliver UV")
    v, t = grid(2)
    v[4][0] = 1e200
    case("BI-03a", "coordinate 1e200", write_obj("huge_coordinate.obj", v, t), "error",
         "vertex 4 has a coordinate larger than 1e+100 in magnitude; scale the mesh down", reliability="BI-03",
         blender="(not measured; NaN from 1e11)")
    v, t = irregular(8, scale=1e12)
    case("BI-03b", "irregular planar grid 1e12 across (PLY, doubles)", write_ply("scale_1e12.ply", v, t), "unwrap",
         islands=1, isometric=True, reliability="BI-03, row 23", blender="NaN UVs from 1e11, collapsed from 1e7")
    v, t = irregular(8, scale=1.0, offset=(1e12, -1e12, 1e12))
    case("BI-03c", "unit grid translated by 1e12 (OFF, doubles)", write_off("offset_1e12.off", v, t), "unwrap",
         islands=1, isometric=True, reliability="BI-03, row 24", blender="16/16 degenerate (float32 merged the vertices)")
    v, t = irregular(8, scale=1e-12)
    case("BI-04a", "irregular planar grid 1e-12 across", write_obj("scale_1e-12.obj", v, t), "unwrap", islands=1,
         isometric=True, reliability="BI-04, row 25", blender="ok to 1e-16, degenerate below")
    v1, t1 = irregular(6, scale=1e12)
    v2, t2 = irregular(6, scale=1e-12, offset=(3.0, 0.0, 0.0))
    n1 = len(v1)
    case("BI-04b", "two islands, one 1e12 and one 1e-12 across", write_obj("mixed_scales_two_islands.obj", v1 + v2,
         t1 + [[a + n1, b + n1, c + n1] for a, b, c in t2]), "unwrap", islands=2, isometric=True,
         reliability="BI-04, row 26", blender="11/16 degenerate (row 26, one mesh)")
    v, t = grid(4, size=1.0)
    for p in v:  # columns alternately 1e3 and 1e-3 wide: edge lengths 1e-3 .. 1e3 in one island
        s = round(p[0] * 4)
        p[0] = sum(1e3 if k % 2 == 0 else 1e-3 for k in range(s))
    case("BI-04c", "one island with edge lengths from 1e-3 to 1e3", write_obj("mixed_scales_one_island.obj", v, t),
         "unwrap", islands=1, isometric=True, reliability="BI-04, row 26", blender="11/16 degenerate")

    # ---- degenerate faces ---------------------------------------------------------
    v, t = grid(4)
    v[6] = [0.375, 0.25, 0.0]  # vertex 6 on the segment 5 - 7 ... and face 8 = (5, 6, 11) keeps its area
    v[6] = [(v[5][0] + v[11][0]) / 2, (v[5][1] + v[11][1]) / 2, 0.0]
    case("BI-05a", "zero-area triangle (a corner on the opposite edge)", write_obj("zero_area.obj", v, t), "error",
         "1 face(s) have zero area (collinear or coincident corners): 8; remove them or merge their vertices",
         reliability="BI-05, rows 3-5", blender="FINISHED, an invented sliver UV")
    case("BI-05b", "single collinear triangle", write_obj("collinear_triangle.obj", [[0, 0, 0], [1, 1, 1], [2, 2, 2]],
         [[0, 1, 2]]), "error",
         "1 face(s) have zero area (collinear or coincident corners): 0; remove them or merge their vertices",
         reliability="BI-05, row 3", blender="FINISHED, bbox 0.0044 x 1 sliver")
    v, t = grid(4)
    # a needle of relative height 1e-9: vertex 25 almost on the border edge 2 - 3
    v.append([0.625, 1e-9 * 0.25, 0.0])
    t.remove([2, 3, 8])
    t += [[2, 3, 25], [25, 3, 8], [2, 25, 8]]
    case("BI-05c", "needle triangle, height 1e-9 of its length, planar", write_obj("needle_planar.obj", v, t),
         "unwrap", islands=1, isometric=True, reliability="BI-05, row 6", blender="FINISHED, ok")
    v, t = grid(16, height=bump)
    a, b, u = vid(8, 8), vid(9, 8), vid(9, 9)
    k = len(v)
    v.append([(v[a][0] + v[b][0]) / 2, 0.5 + 1e-9 * 0.0625, (v[a][2] + v[b][2]) / 2])
    t.remove([a, b, u])
    t += [[a, b, k], [k, b, u], [a, k, u]]
    case("BI-05d", "needle triangle (relative height 1e-9) inside a curved bump", write_obj("needle_curved.obj", v, t),
         "unwrap", islands=1, reliability="BI-05, row 6", blender="FINISHED, ok")
    v, t = grid(4)
    v.append(list(v[6]))  # vertex 25 coincides with vertex 6
    case("BI-06a", "zero-length edge (a face on two coincident vertices)",
         write_obj("zero_length_edge.obj", v, [[6, 7, 25]] + t), "error",
         "1 face(s) have zero area (collinear or coincident corners): 0; remove them or merge their vertices",
         reliability="BI-06, row 7", blender="FINISHED, ok")
    v, t = grid(4)
    n0 = len(v)
    v += [list(v[vid4]) for vid4 in (2, 7, 12, 17, 22)]  # column x = 0.5 duplicated, unmerged
    dup = {2: n0, 7: n0 + 1, 12: n0 + 2, 17: n0 + 3, 22: n0 + 4}
    t = [[dup.get(i, i) if any(v[j][0] > 0.5 for j in f) else i for i in f] for f in t]
    case("BI-06b", "coincident unmerged vertices along a column (an implicit seam)",
         write_obj("coincident_column.obj", v, t), "unwrap", islands=2, isometric=True,
         reliability="BI-06, row 8", blender="FINISHED, 2 islands, silent")
    v, t = grid(2)
    v = [[0.5, 0.5, 0.5] for _ in v]
    case("BI-07", "all vertices coincident", write_obj("all_coincident.obj", v, t), "error",
         "8 face(s) have zero area (collinear or coincident corners): 0, 1, 2, 3, 4, 5, 6, 7; remove them or merge "
         "their vertices", reliability="BI-07, row 9", blender="arbitrary shapes / near-zero areas")

    # ---- topology -----------------------------------------------------------------
    case("BI-08a", "non-manifold edge: three triangles on one edge",
         write_obj("nonmanifold_three.obj", [[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0], [0.5, 0, 1]],
                   [[0, 1, 2], [1, 0, 3], [0, 1, 4]]), "error",
         "non-manifold edge (0, 1) is shared by 3 faces: 0, 1, 2", reliability="BI-08, row 10",
         blender="2 of 3 faces stacked (overlap 0.5), silent")
    v, t = grid(4)
    n0 = len(v)
    v += [[0.25, 0.25, 1.0], [0.5, 0.5, 1.0]]
    t += [[6, 12, n0], [12, 6, n0 + 1]]
    case("BI-08b", "non-manifold edge: two fins on a grid edge", write_obj("nonmanifold_fins.obj", v, t), "error",
         "non-manifold edge (6, 12) is shared by 4 faces: 10, 11, 32, 33", reliability="BI-08, row 11",
         blender="FINISHED, the fins split off")
    case("BI-09a", "bow-tie vertex: two triangles sharing one vertex",
         write_obj("bowtie.obj", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]], [[0, 1, 2], [0, 3, 4]]),
         "unwrap", islands=2, isometric=True, reliability="BI-09, row 12", blender="FINISHED, vertex split")
    v1, t1 = grid(3)
    v2 = [[p[0] + 1.0, p[1] + 1.0, 0.3 * p[0]] for p in v1]
    t2 = [[a + 16, b + 16, c + 16] for a, b, c in t1]
    v2[0] = None  # grid 2's corner 0 is grid 1's corner 15
    verts = v1 + [p if p is not None else [0, 0, 0] for p in v2]
    t2 = [[15 if i == 16 else i for i in f] for f in t2]
    case("BI-09b", "two grids sharing one corner vertex", write_obj("two_grids_one_vertex.obj", verts, t1 + t2),
         "unwrap", islands=2, reliability="BI-09, row 13", blender="FINISHED, 2 islands")
    # a strip bent into a ring whose two ends touch at one vertex only: one island, pinched
    ring = []
    n = 12
    for i in range(n + 1):
        a = 2 * math.pi * i / n
        ring.append([math.cos(a), math.sin(a), 0.0])
        ring.append([1.3 * math.cos(a), 1.3 * math.sin(a), 0.2])
    faces = []
    for i in range(n):
        a, b, c, d = 2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1
        faces += [[a, b, c], [a, c, d]]
    faces = [[0 if x == 2 * n else x for x in f] for f in faces]  # inner ends welded, outer ends apart
    case("BI-09c", "a ring strip pinched at one vertex (bow-tie inside one island)",
         write_obj("pinched_ring.obj", ring, faces), "unwrap", islands=1, isometric=True,
         reliability="BI-09", blender="handled")
    v, t = grid(4)
    t[5] = [t[5][0], t[5][2], t[5][1]]
    case("BI-13a", "one face wound the other way", write_obj("one_reversed_face.obj", v, t), "error",
         "faces 2 and 5 are oriented inconsistently across edge (2, 7); flip face 5 (recalculate normals)",
         reliability="BI-13", blender="FINISHED, flipped UV, silent")
    v, t = grid(4)
    t = [f if i % 2 == 0 else [f[0], f[2], f[1]] for i, f in enumerate(t)]
    case("BI-13b", "every other face wound the other way", write_obj("alternating_winding.obj", v, t), "error",
         "faces 0 and 3 are oriented inconsistently across edge (1, 6); flip 16 of the 32 faces in their part: 1, 3, "
         "5, 7, 9, 11, 13, 15, 17, 19 and 6 more (recalculate normals)", reliability="BI-13, row 34",
         blender="FINISHED, 8 of 16 flipped, silent")
    v, t = moebius()
    mob = write_obj("moebius.obj", v, t)
    case("BI-14a", "Moebius strip", mob, "error",
         "faces 24 and 27 cannot be oriented consistently across edge (26, 27): the surface around them is "
         "non-orientable (a Moebius band); mark a seam that cuts across it", reliability="BI-14, row 35",
         blender="FINISHED, 14 of 24 flipped, silent")
    case("BI-14b", "Moebius strip cut by a seam across it, at the edge where its windings meet", mob, "unwrap",
         case_file=write_case("moebius_seam.json", {"seams": [[0, 1]]}), islands=1,
         reliability="BI-14", blender="(n/a)")
    v, t, meridian = uv_sphere(8, 12)
    sphere = write_obj("sphere.obj", v, t)
    case("BI-15a", "closed sphere, no seams", sphere, "error",
         "island 0 (168 faces, e.g. face 0) has no boundary: mark seams to cut the closed surface open",
         reliability="BI-15, rows 14-16", blender="warning, stale / per-face / NaN UVs, FINISHED")
    a, b = meridian[3]
    case("BI-15b", "closed sphere with one seam edge that cuts nothing", sphere, "error",
         f"island 0 (168 faces, e.g. face 0) has no boundary (seam 0 ({a}, {b}) opens nothing: a single seam "
         "edge with no seam or border at either end; a cut needs a path of at least two edges): mark seams to "
         "cut the closed surface open",
         case_file=write_case("sphere_one_seam_edge.json", {"seams": [meridian[3]]}),
         reliability="BI-15", blender="thousands of collapsed faces (issue 6)")
    case("BI-15c", "closed sphere cut pole to pole by a meridian seam", sphere, "unwrap",
         case_file=write_case("sphere_meridian.json", {"seams": meridian}), islands=1,
         reliability="BI-15, row 17", blender="FINISHED, ok")
    v, t, idx = torus(12, 8)
    tor = write_obj("torus.obj", v, t)
    case("BI-15d", "closed torus, no seams", tor, "error",
         "island 0 (192 faces, e.g. face 0) has no boundary: mark seams to cut the closed surface open",
         reliability="BI-15", blender="warning, FINISHED")
    case("BI-15f", "torus with a hole, no seams (a handle)", write_obj("torus_hole.obj", v, t[1:]), "error",
         "island 0 (191 faces, e.g. face 0) has 1 handle(s) and cannot lie flat: mark seams that cut through each "
         "handle", reliability="BI-15", blender="(not measured)")
    cut = [[idx(0, j), idx(0, j + 1)] for j in range(8)] + [[idx(i, 0), idx(i + 1, 0)] for i in range(12)]
    case("BI-15g", "torus cut by a meridian and a longitude loop (a disk)", tor, "unwrap",
         case_file=write_case("torus_two_loops.json", {"seams": cut}), islands=1,
         reliability="BI-15", blender="(not measured)")
    case("BI-10a", "triangle repeating a vertex (OFF keeps it as written)",
         write_off("repeated_vertex.off", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 2]]),
         "error", "face 1 repeats vertex 2", reliability="BI-10, row 21", blender="FINISHED, no message")
    case("BI-10b", "OBJ face repeating a vertex (OpenMesh would drop it)",
         write_obj("repeated_vertex.obj", [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2, 0, 3]]), "error",
         "{mesh}: face 0 (line 5) repeats a vertex: 0 appears twice", cli_only=True,
         reliability="BI-10, row 22", blender="UV collapsed to a line, silent")
    case("BI-10c", "face index out of range (OFF)",
         write_off("index_out_of_range.off", [[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[0, 1, 2], [0, 2, 7]]), "error",
         "{mesh}: face 1 refers to vertex 7, but the file has 3 vertices (indices are 0-based)", cli_only=True,
         reliability="BI-10", blender="(n/a: Blender meshes cannot hold one)")
    case("BI-10e", "OBJ face reference \"/146\" (aborted inside OpenMesh's reader; found by fuzzing)",
         write_obj("bad_reference.obj", [[0, 0, 0], [1, 0, 0], [1, 1, 0]], [["/1", 2, 3]]), "error",
         "{mesh}: face 0 (line 4) has the unreadable vertex reference \"/1\"", cli_only=True, reliability="BI-10",
         blender="(n/a)")
    case("BI-10d", "a face with 2 vertices (PLY)", write_ply("two_vertex_face.ply", [[0, 0, 0], [1, 0, 0], [1, 1, 0]],
         [[0, 1, 2], [0, 2]]), "error", "{mesh}: face 1 has 2 vertices", cli_only=True, reliability="BI-10",
         blender="(n/a)")
    v, t = grid(3)
    case("BI-12a", "duplicate face", write_obj("duplicate_face.obj", v, t + [t[4]]), "error",
         "faces 4 and 18 use the same three vertices (a duplicate face); delete one", reliability="BI-12, row 36",
         blender="FINISHED, 3 islands")
    case("BI-12b", "duplicate reversed face", write_obj("duplicate_reversed_face.obj", v, t + [t[4][::-1]]), "error",
         "faces 4 and 18 use the same three vertices (a duplicate face); delete one", reliability="BI-12, row 36",
         blender="FINISHED, 3 islands")

    # ---- islands and seams ----------------------------------------------------------
    case("BI-S1", "a single triangle", write_obj("single_triangle.obj", [[0, 0, 0], [2, 0, 0.5], [0.3, 1.7, -0.2]],
         [[0, 1, 2]]), "unwrap", islands=1, isometric=True, reliability="row 2", blender="FINISHED, ok")
    verts, tris = [], []
    for i in range(200):
        x, y = i % 20, i // 20
        base = len(verts)
        verts += [[x, y, 0.1 * i], [x + 0.8, y, 0.1 * i], [x + 0.1, y + 0.7, 0.1 * i + 0.2]]
        tris.append([base, base + 1, base + 2])
    case("BI-17", "200 separate triangles", write_obj("many_islands.obj", verts, tris), "unwrap", islands=200,
         isometric=True, reliability="BI-17, row 41", blender="ok, packing O(N^2)")
    v, t = grid(6, height=bump)
    g6 = write_obj("bumpy_grid_6.obj", v, t)
    case("BI-S2", "a seam edge inside the surface that cuts nothing", g6, "unwrap",
         case_file=write_case("seam_cuts_nothing.json", {"seams": [[vid4, vid4 + 1] for vid4 in (24,)]}), islands=1,
         reliability="-", blender="(not measured)")
    case("BI-S3", "a seam slit from the border into the surface", g6, "unwrap",
         case_file=write_case("seam_slit.json", {"seams": [[3, 10], [10, 17], [17, 24]]}), islands=1,
         reliability="-", blender="(not measured)")
    case("BI-S4", "a seam that is not an edge", g6, "error", "seam 0 (0, 48) is not an edge of the mesh",
         case_file=write_case("seam_not_an_edge.json", {"seams": [[0, 48]]}), reliability="-", blender="(n/a)")
    case("BI-S5", "a seam on a loose edge", write_obj("loose_edge_seam.obj", *grid(2), lines=[[0, 8]]), "error",
         "seam 0 (0, 8) is not an edge of the mesh",
         case_file=write_case("loose_edge_seam.json", {"seams": [[0, 8]]}), reliability="BI-16", blender="ignored")

    # ---- polygons (the CLI's triangulation) -------------------------------------------
    star = []
    for i in range(10):
        r = 1.0 if i % 2 == 0 else 0.4
        a = 2 * math.pi * i / 10
        star.append([r * math.cos(a), r * math.sin(a), 0.0])
    case("BI-18a", "concave 10-vertex star n-gon", write_obj("star.obj", star, [list(range(10))]), "unwrap",
         cli_only=True, islands=1, isometric=True, reliability="BI-18, row 31", blender="FINISHED, simple polygon")
    case("BI-18b", "self-intersecting (figure-8) quad",
         write_obj("figure8_quad.obj", [[0, 0, 0], [1, 1, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2, 3]]), "unwrap",
         cli_only=True, islands=1, reliability="BI-18, row 32", blender="FINISHED, a convex quad")
    case("BI-18c", "lopsided self-overlapping pentagon",
         write_obj("self_overlapping_pentagon.obj", [[0, 0, 0], [2, 0, 0], [0.5, 1, 0], [1.5, 1, 0], [0.2, -0.5, 0]],
                   [[0, 1, 2, 3, 4]]), "unwrap", cli_only=True, islands=1, reliability="BI-18",
         blender="(not measured)")
    gon = [[math.cos(2 * math.pi * i / 1000), math.sin(2 * math.pi * i / 1000), 0.0] for i in range(1000)]
    case("BI-18d", "a 1000-gon", write_obj("ngon_1000.obj", gon, [list(range(1000))]), "unwrap", cli_only=True,
         islands=1, isometric=True, reliability="BI-18, row 33", blender="FINISHED, 5 ms")

    # ---- constraints (CLI and module paths; the library's own tests are in test_constraints.cpp) ----
    v, t = grid(N, height=bump)
    g16 = write_obj("bumpy_grid.obj", v, t)
    row = lambda r, s0, s1: [vid(s, r) for s in range(s0, s1 + 1)]

    def cc(id_, title, constraints, message, extra=None, text=None, **kw):
        doc = {"constraints": constraints}
        if extra:
            doc.update(extra)
        name = id_.lower().replace("-", "_") + ".json"
        case(id_, title, kw.pop("mesh", g16), "error", message,
             case_file=write_case(name, doc, text), reliability=kw.pop("reliability", "BC"), blender="(no constraints)",
             **kw)

    cc("BC-m1", "unknown constraint type", [{"type": "spline", "vertices": [1, 2]}],
       "constraint 0: unknown type \"spline\" (expected line, circle, angle, shape, region, pin)")
    cc("BC-m2", "unknown key in a constraint", [{"type": "line", "vertexes": [1, 2]}],
       "constraint 0: unknown key \"vertexes\"")
    cc("BC-m3", "wrong type: vertices as a string", [{"type": "line", "vertices": "1 2 3"}],
       "constraint 0: \"vertices\" must be an array of indices")
    cc("BC-m4", "wrong type: a float index", [{"type": "line", "vertices": [1, 2.5]}],
       "constraint 0: \"vertices\" must be an integer index")
    cc("BC-m5", "wrong type: degrees as a string",
       [{"type": "angle", "edges": [[vid(2, 2), vid(3, 2)], [vid(12, 10), vid(12, 11)]], "degrees": "90"}],
       "constraint 0: \"degrees\" must be a finite number")
    cc("BC-m6", "axis that is not u or v", [{"type": "line", "vertices": row(3, 1, 5), "axis": "w"}],
       "constraint 0: \"axis\" must be \"u\" or \"v\"")
    cc("BC-m6b", "a sense without an axis", [{"type": "line", "vertices": row(3, 1, 5), "sense": 1}],
       "constraint 0: \"sense\" needs an \"axis\"")
    cc("BC-m6c", "a sense that is not 1 or -1", [{"type": "line", "vertices": row(3, 1, 5), "axis": "u", "sense": 0}],
       "constraint 0: \"sense\" must be 1 or -1")
    cc("BC-m7", "missing key", [{"type": "pin", "vertex": 3}], "constraint 0: missing \"uv\"")
    cc("BC-m8", "a constraint that is not an object", [[1, 2, 3]],
       "constraint 0: must be an object with a \"type\"")
    cc("BC-03a", "vertex out of range", [{"type": "line", "vertices": [0, 999]}],
       "constraint 0 (line): vertex 999 is out of range 0..288", reliability="BC-04")
    cc("BC-03b", "line of one vertex", [{"type": "line", "vertices": [5]}],
       "constraint 0 (line): a line needs at least 2 vertices", reliability="BC-03")
    cc("BC-03c", "chain not along mesh edges", [{"type": "line", "vertices": [vid(0, 0), vid(5, 5)]}],
       "constraint 0 (line): vertices 0 and 90 are not joined by a mesh edge", reliability="BC-03")
    cc("BC-03d", "circle loop not closed by an edge", [{"type": "circle", "vertices": row(4, 2, 8)}],
       "constraint 0 (circle): vertices 76 and 70 (closing the loop) are not joined by a mesh edge",
       reliability="BC-03")
    cc("BC-03e", "circle with 2 vertices", [{"type": "circle", "vertices": [vid(0, 0), vid(1, 0)]}],
       "constraint 0 (circle): a circle needs at least 3 vertices", reliability="BC-03")
    cc("BC-03f", "chain through a vertex twice", [{"type": "line", "vertices": [vid(3, 3), vid(4, 3), vid(3, 3)]}],
       "constraint 0 (line): vertex 54 appears twice in the chain", reliability="BC-03")
    cc("BC-03g", "angle on a pair that is not an edge",
       [{"type": "angle", "edges": [[0, 100], [vid(12, 10), vid(12, 11)]], "degrees": 90}],
       "constraint 0 (angle): (0, 100) is not a mesh edge", reliability="BC-03")
    v, t = grid(1)
    v.append([3.0, 3.0, 3.0])
    cc("BC-04a", "pin on a loose vertex", [{"type": "pin", "vertex": 4, "uv": [0, 0]}],
       "constraint 0 (pin): vertex 4 belongs to no face", mesh=write_obj("square_with_loose_vertex.obj", v, t),
       reliability="BC-04")
    cc("BC-04b", "region face out of range", [{"type": "region", "faces": [0, 5000]}],
       "constraint 0 (region): face 5000 is out of range 0..511", reliability="BC-04")
    cc("BC-04c", "chain crossing a seam", [{"type": "line", "vertices": [vid(1, 2), vid(2, 2), vid(3, 2)]}],
       "constraint 0 (line): the chain crosses a seam at vertex 36; split it there",
       extra={"seams": [[vid(2, r), vid(2, r + 1)] for r in range(N)]}, reliability="BC-04")
    cc("BC-01a", "two edges of one triangle made parallel",
       [{"type": "angle", "edges": [[vid(0, 0), vid(1, 0)], [vid(1, 0), vid(1, 1)]], "degrees": 0}],
       "constraint 0 (angle): the angle between two edges of the single triangle 0 cannot change: no free rotation "
       "is left there (it misses by 90.000000 degrees); refine the mesh or relax it", reliability="BC-01")
    cc("BC-01b", "non-developable region", [{"type": "line", "vertices": row(1, 1, 4)},
                                            {"type": "region", "faces": list(range(2 * N * N))}],
       "constraint 1 (region): the region is not developable: vertex 56 has angle defect -0.000061 rad, so it cannot "
       "keep its shape", reliability="BC-01")
    cc("BC-01c", "angles that cannot all hold",
       [{"type": "angle", "edges": [[vid(2, 2), vid(3, 2)], [vid(12, 10), vid(12, 11)]], "degrees": 90},
        {"type": "angle", "edges": [[vid(12, 10), vid(12, 11)], [vid(6, 13), vid(7, 14)]], "degrees": 90},
        {"type": "angle", "edges": [[vid(2, 2), vid(3, 2)], [vid(6, 13), vid(7, 14)]], "degrees": 45}],
       "constraints 0, 1, 2 conflict: their angles cannot all hold together", reliability="BC-01")
    cc("BC-01d", "two lines along u that are perpendicular",
       [{"type": "line", "vertices": row(8, 1, 15), "axis": "u"},
        {"type": "line", "vertices": [vid(3, r) for r in range(2, 15)], "axis": "u"}],
       "constraints 0, 1 conflict: their angles cannot all hold together", reliability="BC-01")
    cc("BC-01e", "one vertex pinned to two places",
       [{"type": "pin", "vertex": 0, "uv": [0, 0]}, {"type": "pin", "vertex": 0, "uv": [1, 0]},
        {"type": "pin", "vertex": 16, "uv": [1, 0]}],
       "constraints 0, 1: vertex 0 is pinned to two different places", reliability="BC-01")

    # ---- the constraint file itself (CLI only) ---------------------------------------------
    case("BC-f1", "constraint file that is not JSON", g16, "error",
         "constraint file {case}: not valid JSON: parse error at line 1, column 18: syntax error while parsing "
         "array - unexpected end of input; expected ']'",
         case_file=write_case("not_json.json", text='{"seams": [[0, 1]'), cli_only=True, reliability="BC",
         blender="(n/a)")
    case("BC-f2", "unknown top-level key", g16, "error",
         "constraint file {case}: unknown key \"seems\" (expected seams, constraints, options)",
         case_file=write_case("unknown_key.json", {"seems": [[0, 1]]}), cli_only=True, reliability="BC",
         blender="(n/a)")
    case("BC-f3", "seams of the wrong type", g16, "error",
         "constraint file {case}: \"seams[0]\" must be a pair of integer vertex indices [a, b]",
         case_file=write_case("seams_wrong_type.json", {"seams": [[0, "1"]]}), cli_only=True, reliability="BC",
         blender="(n/a)")
    case("BC-f4", "options of the wrong type", g16, "error",
         "constraint file {case}: \"options.max_iterations\" must be a non-negative integer",
         case_file=write_case("options_wrong_type.json", {"options": {"max_iterations": -3}}), cli_only=True,
         reliability="BC", blender="(n/a)")
    case("BC-f5", "top level is an array", g16, "error",
         "constraint file {case}: the top level must be an object with \"seams\", \"constraints\", \"options\"",
         case_file=write_case("top_level_array.json", text="[1, 2, 3]\n"), cli_only=True, reliability="BC",
         blender="(n/a)")
    case("BC-02", "the same line twice (redundant, consistent)", g16, "unwrap",
         case_file=write_case("duplicate_line.json", {"constraints": [{"type": "line", "vertices": row(8, 1, 15)},
                                                                      {"type": "line", "vertices": row(8, 1, 15)}]}),
         islands=1, reliability="BC-02", blender="(no constraints)")

    with open(os.path.join(HERE, "catalogue.json"), "w") as f:
        json.dump({"about": __doc__.strip().splitlines()[0], "cases": CASES}, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()

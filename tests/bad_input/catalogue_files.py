"""The bad-input catalogue's files, read the same way by the module tests
(tests/python) and the operator tests (tests/blender): the case list and the
catalogue's own simple mesh files (OBJ v/f/l, ASCII OFF, ASCII PLY)."""

from __future__ import annotations

import json
import os

CATALOGUE = os.path.dirname(os.path.abspath(__file__))


def load_cases() -> list[dict]:
    with open(os.path.join(CATALOGUE, "catalogue.json"), encoding="utf-8") as handle:
        return json.load(handle)["cases"]


def read_mesh(path: str):
    """:return: (vertices, faces, loose edges) as lists, 0-based."""
    verts, faces, edges = [], [], []
    with open(path, encoding="utf-8") as handle:
        lines = handle.read().split("\n")
    if path.endswith(".obj"):
        for line in lines:
            p = line.split()
            if p and p[0] == "v":
                verts.append([float(x) for x in p[1:4]])
            elif p and p[0] == "f":
                faces.append([int(c.split("/")[0]) - 1 for c in p[1:]])
            elif p and p[0] == "l":
                ids = [int(c) - 1 for c in p[1:]]
                edges.extend(zip(ids, ids[1:]))
    elif path.endswith(".off"):
        nv, nf = (int(x) for x in lines[1].split()[:2])
        verts = [[float(x) for x in lines[2 + i].split()[:3]] for i in range(nv)]
        faces = [[int(x) for x in lines[2 + nv + i].split()[1:]] for i in range(nf)]
    else:
        end = lines.index("end_header")
        nv = int(next(l for l in lines if l.startswith("element vertex")).split()[2])
        nf = int(next(l for l in lines if l.startswith("element face")).split()[2])
        verts = [[float(x) for x in lines[end + 1 + i].split()[:3]] for i in range(nv)]
        faces = [[int(x) for x in lines[end + 1 + nv + i].split()[1:]] for i in range(nf)]
    return verts, faces, edges

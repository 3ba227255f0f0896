# SPDX-License-Identifier: GPL-2.0-or-later
"""Solver messages in Blender's terms (no bpy).

``cuv_native`` names elements by their index in the arrays the add-on passed:
triangles, vertex copies (``cut.py``), constraint positions. The artist knows
polygons, Blender vertices and edges, and the tags they made, so every such
name is rewritten and the elements collected for selecting:

=======================================  =====================================
solver                                   artist
=======================================  =====================================
``face 17``, ``faces 3 and 5``           ``face 8`` (the polygon), ``faces 1 and 2``
``2 face(s) have zero area: 4, 9``       ``faces 2, 4 have zero area``
``vertex 40``, ``vertices 4 and 9``      the Blender vertices
``edge (4, 9)``, ``(4, 9)``              ``edge 57 (vertices 12-13)``
``island 0 (12 faces, e.g. face 3)``     ``an island of 6 faces (e.g. face 2)``
``constraint 3 (line)``                  ``sharp chain through vertices 12..40 (line)``
``constraints 1, 3``                     the two origins, joined by "and"
=======================================  =====================================
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass, field

import numpy as np

_NUMBER_LIST = r"\d+(?:(?:, | and )\d+)*"
_PATTERN = re.compile(
    "|".join(
        [
            r"(?P<island>island \d+ \((?P<island_size>\d+) faces, e\.g\. face (?P<island_face>\d+)\))",
            rf"(?P<constraints>constraints? (?P<constraint_list>{_NUMBER_LIST})(?: \((?P<type>\w+)\))?)",
            r"(?P<zero>\d+ face\(s\) have zero area: (?P<zero_list>[\d, ]+(?:, \.\.\.)?))",
            rf"(?P<faces>faces?(?::)? (?P<face_list>{_NUMBER_LIST}))",
            r"(?P<seam>seam \d+ \((?P<seam_a>\d+), (?P<seam_b>\d+)\))",
            r"(?P<edge>(?:edge )?\((?P<edge_a>\d+), (?P<edge_b>\d+)\))",
            r"(?P<vertices>vertices (?P<vertex_a>\d+) and (?P<vertex_b>\d+))",
            r"(?P<vertex>vertex (?P<vertex_one>\d+))",
        ]
    )
)


@dataclass
class Selection:
    """Blender elements a message names (indices into the mesh)."""

    faces: set[int] = field(default_factory=set)
    edges: set[int] = field(default_factory=set)
    vertices: set[int] = field(default_factory=set)

    def __bool__(self) -> bool:
        return bool(self.faces or self.edges or self.vertices)

    def add_origin(self, origin) -> None:
        self.faces.update(np.asarray(origin.faces, dtype=np.int64).tolist())
        self.edges.update(np.asarray(origin.edges, dtype=np.int64).tolist())
        self.vertices.update(np.asarray(origin.vertices, dtype=np.int64).tolist())


def _numbers(text: str) -> list[int]:
    return [int(x) for x in re.findall(r"\d+", text)]


def _join(items: list[str]) -> str:
    if len(items) <= 2:
        return " and ".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _plural(count: int, word: str) -> str:
    return f"{count} {word}" if count == 1 else f"{count} {word}s"


class Translator:
    """Rewrites solver messages for one solve.

    :arg snapshot: the ``mesh_data.MeshSnapshot`` that was solved.
    :arg cut: the ``cut.Cut`` of its triangles.
    :arg origins: one ``tags.Origin`` per constraint passed.
    """

    def __init__(self, snapshot, cut, origins):
        self.snapshot = snapshot
        self.cut = cut
        self.origins = origins

    @functools.cached_property
    def edge_index(self) -> dict[int, int]:
        """Blender edge by key; built only when an error names an edge (0.15 s at 300k faces)."""
        return self.snapshot.edge_key_index()

    # --- element names ---------------------------------------------------------

    def polygon(self, triangle: int, selection: Selection) -> int | None:
        if 0 <= triangle < len(self.snapshot.tri_polygons):
            polygon = int(self.snapshot.tri_polygons[triangle])
            selection.faces.add(polygon)
            return polygon
        return None

    def vertex(self, copy: int, selection: Selection) -> int | None:
        if 0 <= copy < len(self.cut.copy_vertex):
            vertex = int(self.cut.copy_vertex[copy])
            selection.vertices.add(vertex)
            return vertex
        return None

    def faces_text(self, triangles: list[int], selection: Selection) -> str:
        polygons = []
        for t in triangles:
            p = self.polygon(t, selection)
            if p is None:
                return None
            if p not in polygons:
                polygons.append(p)
        word = "face" if len(polygons) == 1 else "faces"
        return f"{word} " + _join([str(p) for p in polygons])

    def edge_text(self, a: int, b: int, selection: Selection) -> str | None:
        va, vb = self.vertex(a, selection), self.vertex(b, selection)
        if va is None or vb is None:
            return None
        n = len(self.snapshot.positions)
        edge = self.edge_index.get(min(va, vb) * n + max(va, vb))
        if edge is None:
            return f"vertices {va} and {vb}"
        selection.edges.add(edge)
        return f"edge {edge} (vertices {va}-{vb})"

    def island_text(self, size: int, triangle: int, selection: Selection) -> str | None:
        polygon = self.polygon(triangle, selection)
        if polygon is None:
            return None
        island = self.cut.island_of_triangle[triangle]
        polygons = np.unique(self.snapshot.tri_polygons[self.cut.island_of_triangle == island])
        selection.faces.update(polygons.tolist())
        return f"the island of {_plural(len(polygons), 'face')} around face {polygon}"

    def constraints_text(self, indices: list[int], selection: Selection) -> str | None:
        if not all(0 <= i < len(self.origins) for i in indices):
            return None
        for i in indices:
            selection.add_origin(self.origins[i])
        return _join([self.origins[i].name() for i in indices])

    # --- whole messages --------------------------------------------------------

    def constraint_indices(self, message: str) -> list[int]:
        """Every constraint the message names, by its index."""
        found = []
        for match in _PATTERN.finditer(message.partition(" is out of range ")[0]):
            if match.group("constraints"):
                found += _numbers(match.group("constraint_list"))
        return found

    def translate(self, message: str) -> tuple[str, Selection]:
        """The message with every index in Blender's terms, and what it names."""
        selection = Selection()

        def replace(match: re.Match) -> str:
            kind = match.lastgroup
            g = match.groupdict()
            text = None
            if g["island"]:
                text = self.island_text(int(g["island_size"]), int(g["island_face"]), selection)
            elif g["constraints"]:
                text = self.constraints_text(_numbers(g["constraint_list"]), selection)
            elif g["zero"]:
                faces = self.faces_text(_numbers(g["zero_list"]), selection)
                if faces is not None:
                    more = ", ..." if g["zero_list"].endswith("...") else ""
                    text = f"{faces}{more} have zero area"
            elif g["faces"]:
                text = self.faces_text(_numbers(g["face_list"]), selection)
            elif g["seam"]:
                text = self.edge_text(int(g["seam_a"]), int(g["seam_b"]), selection)
                text = text and f"seam {text}"
            elif g["edge"]:
                text = self.edge_text(int(g["edge_a"]), int(g["edge_b"]), selection)
            elif g["vertices"]:
                a = self.vertex(int(g["vertex_a"]), selection)
                b = self.vertex(int(g["vertex_b"]), selection)
                if a is not None and b is not None:
                    text = f"vertices {a} and {b}"
            elif g["vertex"]:
                v = self.vertex(int(g["vertex_one"]), selection)
                text = None if v is None else f"vertex {v}"
            del kind
            return match.group(0) if text is None else text

        # "is out of range 0..N" belongs to the solver's own arrays: leave it.
        head, sep, tail = message.partition(" is out of range ")
        translated = _PATTERN.sub(replace, head) + sep + tail
        return translated, selection

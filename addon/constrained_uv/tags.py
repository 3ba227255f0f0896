# SPDX-License-Identifier: GPL-2.0-or-later
"""Artist tags -> the solver's constraint dicts (numpy only, no bpy).

The tag mapping (each part switchable in the operator's options):

- seams cut islands (done in ``cut.py``);
- marked-sharp edges form chains, split at branch vertices: an open chain
  becomes a ``line``, a closed loop a ``circle`` (or both ``shape`` when the
  operator says so); where no line or circle can follow them, the lines
  split at corners of one triangle, two lines with the same ends make one
  loop, and loops of three edges and lines of one edge stay free
  (``_sharp_line_corners``, ``_sharp_pairs_as_loops``,
  ``_straight_anyway``); those that still cannot hold are left free by the
  unwrap, with a note (``Origin.from_default``, solve.py);
- the per-edge attribute ``cuv_constraint`` (the Mark Line / Circle / Keep
  Shape / Clear operators) overrides the sharp default edge by edge;
- each face group (face map in 3.x, boolean face attribute in 4.x+) becomes
  a ``region``, split per island; the face attribute ``cuv_region`` (Mark
  Keep Shape Region) overrides face groups face by face;
- angle constraints stored with the mesh become ``angle`` constraints;
- pinned UVs become ``pin`` constraints.

Every constraint keeps an :class:`Origin`: how to name it to the artist and
which Blender edges, faces and vertices to select when it is at fault.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from . import cut as cutting


class EdgeTag(enum.IntEnum):
    """Values of the ``cuv_constraint`` edge attribute."""

    DEFAULT = 0  # follow the tag mapping (sharp -> line / circle)
    LINE = 1
    LINE_U = 2
    LINE_V = 3
    CIRCLE = 4
    SHAPE = 5
    NONE = 6  # explicitly free, even when marked sharp


# Chain classes (edges of one class form chains): the explicit tags plus
# the two sharp defaults.
SHARP_AUTO = 100  # open -> line, closed -> circle
SHARP_SHAPE = 101

CLASS_SOURCE = {
    SHARP_AUTO: "sharp",
    SHARP_SHAPE: "sharp",
    EdgeTag.LINE: "marked line",
    EdgeTag.LINE_U: "marked line (U)",
    EdgeTag.LINE_V: "marked line (V)",
    EdgeTag.CIRCLE: "marked circle",
    EdgeTag.SHAPE: "marked keep-shape",
}

ANGLE_KIND_DEGREES = {"PARALLEL": 0.0, "PERPENDICULAR": 90.0}


class TagError(ValueError):
    """Tags that cannot become constraints; ``origin`` says which elements."""

    def __init__(self, message: str, origin: Origin | None = None):
        super().__init__(message)
        self.origin = origin


@dataclass
class Origin:
    """Where a constraint came from, in Blender's terms."""

    label: str  # "sharp chain through vertices 12..40"
    type: str  # the constraint type
    edges: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    faces: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    vertices: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    # made by the sharp-edge default, not asked for by a mark: the unwrap
    # may leave it free when it cannot hold (solve.py)
    from_default: bool = False

    def name(self) -> str:
        return f"{self.label} ({self.type})"


@dataclass
class TagOptions:
    """The tag-mapping part of the operator's options."""

    sharp_edges: str = "AUTO"  # AUTO (lines and circles), SHAPE, IGNORE
    face_groups: bool = True  # face maps / boolean face attributes -> regions
    use_marked: bool = True  # the cuv_constraint / cuv_region attributes
    use_angles: bool = True
    align_to_axes: bool = False  # lines without an axis get the nearest of U / V
    use_pins: bool = True


@dataclass
class ChainInfo:
    """A tagged chain at the Blender level (before cutting), for the sidebar."""

    vertices: list[int]  # Blender vertices in order (a loop does not repeat its first)
    edges: list[int]  # Blender edge indices
    closed: bool
    chain_class: int  # SHARP_AUTO, SHARP_SHAPE or an EdgeTag

    def label(self) -> str:
        source = CLASS_SOURCE[self.chain_class]
        return chain_label(source, self.vertices, self.closed, len(self.edges))


@dataclass
class ConstraintSet:
    """The constraints of one mesh, with their origins and what a second pass needs."""

    constraints: list[dict] = field(default_factory=list)
    origins: list[Origin] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    free_axis_lines: list[int] = field(default_factory=list)  # lines whose axis pass 1 picks
    aligned: list[int] = field(default_factory=list)  # lines whose axis pass 1 picked (decided)
    angles: list[tuple[int, float]] = field(default_factory=list)  # (constraint, degrees)
    island_scale: dict[int, float] = field(default_factory=dict)  # pinned island -> UV scale

    def add(self, constraint: dict, origin: Origin) -> int:
        self.constraints.append(constraint)
        self.origins.append(origin)
        return len(self.constraints) - 1

    @property
    def needs_first_pass(self) -> bool:
        return bool(self.free_axis_lines or self.angles)

    def without(self, indices) -> ConstraintSet:
        """This set with the constraints at ``indices`` taken out (the others renumbered)."""
        gone = set(indices)
        number = np.cumsum([i not in gone for i in range(len(self.constraints))]) - 1
        kept = [i for i in range(len(self.constraints)) if i not in gone]
        return ConstraintSet(
            constraints=[self.constraints[i] for i in kept],
            origins=[self.origins[i] for i in kept],
            notes=list(self.notes),
            free_axis_lines=[int(number[i]) for i in self.free_axis_lines if i not in gone],
            aligned=[int(number[i]) for i in self.aligned if i not in gone],
            angles=[(int(number[i]), d) for i, d in self.angles if i not in gone],
            island_scale=dict(self.island_scale),
        )

    def off_axes(self, indices) -> ConstraintSet:
        """This set with those of the aligned lines at ``indices`` straight
        but along no axis, as in the first pass."""
        off = set(indices) & set(self.aligned)
        return ConstraintSet(
            constraints=[
                {k: v for k, v in c.items() if k not in ("axis", "sense")} if i in off else c
                for i, c in enumerate(self.constraints)
            ],
            origins=list(self.origins),
            notes=list(self.notes),
            free_axis_lines=list(self.free_axis_lines),
            aligned=[i for i in self.aligned if i not in off],
            angles=list(self.angles),
            island_scale=dict(self.island_scale),
        )


def chain_label(source: str, vertices: list[int], closed: bool, n_edges: int) -> str:
    if closed:
        return f"{source} loop of {n_edges} edges through vertex {min(vertices)}"
    if vertices[0] == vertices[-1]:
        return f"{source} loop of {n_edges} edges through vertex {vertices[0]}, cut open by a seam"
    return f"{source} chain through vertices {vertices[0]}..{vertices[-1]}"


# --- edge classes and Blender-level chains -------------------------------------


def edge_classes(snapshot, options: TagOptions) -> np.ndarray:
    """(E,) chain class of every Blender edge, 0 for untagged edges."""
    classes = np.zeros(len(snapshot.edge_vertices), dtype=np.int64)
    if options.sharp_edges == "AUTO":
        classes[snapshot.edge_sharp] = SHARP_AUTO
    elif options.sharp_edges == "SHAPE":
        classes[snapshot.edge_sharp] = SHARP_SHAPE
    if options.use_marked:
        explicit = snapshot.edge_constraint
        known = (explicit > EdgeTag.DEFAULT) & (explicit <= EdgeTag.NONE)
        classes[known] = explicit[known]
        classes[explicit == EdgeTag.NONE] = 0
    return classes


def blender_chains(snapshot, options: TagOptions, keep=None, walk=None):
    """Tagged chains of Blender edges, split at branch vertices and class changes.

    :arg keep: None (every tagged edge), or a function from (k,) tagged edge
       ids to the (k,) bool mask of those to consider.
    :arg walk: ``cuv_native.split_chains`` or None (``cut.split_chain_groups``).
    """
    classes = edge_classes(snapshot, options)
    edges = np.flatnonzero(classes > 0)
    if keep is not None:
        edges = edges[keep(edges)]
    chains = []
    (split,) = cutting.split_chain_groups(snapshot.edge_vertices[edges], [0, len(edges)], classes[edges], walk)
    for chain in split:
        chains.append(
            ChainInfo(
                vertices=chain.nodes,
                edges=[int(edges[e]) for e in chain.edges],
                closed=chain.closed,
                chain_class=chain.kind,
            )
        )
    return chains


def region_groups(snapshot, options: TagOptions) -> list[tuple[str, np.ndarray]]:
    """(label, polygons) of every region: face groups, then marked regions."""
    groups = []
    explicit = snapshot.face_region if options.use_marked else None
    if options.face_groups:
        for group in snapshot.face_groups:
            polygons = group.polygons
            if explicit is not None:
                polygons = polygons[explicit[polygons] == 0]
            if len(polygons):
                groups.append((group.label, polygons))
    if explicit is not None:
        for region in np.unique(explicit[explicit > 0]).tolist():
            groups.append((f"marked region {region}", np.flatnonzero(explicit == region)))
    return groups


# --- constraint building -----------------------------------------------------------


def build(snapshot, cut: cutting.Cut, options: TagOptions) -> ConstraintSet:
    """The constraints for the included triangles of ``snapshot``.

    :raises TagError: for tags that cannot hold (a marked line that is a loop, ...).
    """
    out = ConstraintSet()
    n = len(snapshot.positions)

    def in_triangles(edges):  # the tagged edges only: all of them took 0.08 s at 300k faces
        return cutting.in_sorted(cutting.edge_keys(snapshot.edge_vertices[edges], n), cut.sorted_side_key)

    _add_chains(out, snapshot, cut, options, in_triangles)
    _add_regions(out, snapshot, cut, options)
    if options.use_angles:
        _add_angles(out, snapshot, cut)
    if options.use_pins:
        _add_pins(out, snapshot, cut)
    return out


def _add_chains(out, snapshot, cut, options, in_triangles) -> None:
    pieces = _chain_pieces(snapshot, cut, options, in_triangles)
    for piece in _sharp_pairs_as_loops(pieces, cut, out.notes):
        if _straight_anyway(piece):
            continue
        vertices = cut.copy_vertex[piece.side.nodes].astype(np.int64)
        edges = np.array(piece.side.edges, dtype=np.int64)
        default = piece.chain_class in (SHARP_AUTO, SHARP_SHAPE)
        origin = Origin(piece.label, "", edges=edges, vertices=vertices, from_default=default)
        _add_chain(out, piece.chain_class, piece.side, origin, options)


def _straight_anyway(piece) -> bool:
    """A sharp-default line of one edge, left free: one edge is straight in
    any map, but as a line it would fix its direction to step 1's (on femur
    six such edges between four vertices squeezed their triangles to a
    point; b9_mesh had 4400), and aligned to U / V it would turn its faces
    (b9_mesh's, aligned, conflicted by the hundred). A marked one stays."""
    side = piece.side
    return piece.chain_class == SHARP_AUTO and not side.closed and len(side.nodes) == 2


@dataclass
class _Piece:
    """One constraint's chain over copies; its edges are Blender edge ids."""

    chain_class: int
    side: cutting.Chain
    label: str
    junctions: tuple[int, ...] = ()  # a loop of two sharp lines: the node positions where they meet


def _chain_pieces(snapshot, cut, options, in_triangles) -> list[_Piece]:
    """Every side of every tagged chain, sharp lines split at their corners."""
    chains = blender_chains(snapshot, options, in_triangles, cut.chain_walk)
    all_sides = cutting.chain_sides_of(cut, [snapshot.edge_vertices[c.edges] for c in chains])
    corners = _sharp_line_corners(cut, chains, all_sides)
    out = []
    for c, (chain, sides) in enumerate(zip(chains, all_sides)):
        source = CLASS_SOURCE[chain.chain_class]
        for number, side in enumerate(sides):
            pieces = cutting.split_at(side, corners[c, number]) if (c, number) in corners else [side]
            for part, piece in enumerate(pieces):
                vertices = cut.copy_vertex[piece.nodes].tolist()
                label = chain_label(source, vertices, piece.closed, len(piece.edges))
                if len(sides) > 1:
                    label += f", side {number + 1} of {len(sides)}"
                if len(pieces) > 1:
                    label += f", part {part + 1} of {len(pieces)}"
                edges = [chain.edges[e] for e in piece.edges]  # Blender's
                side_of_piece = cutting.Chain(piece.nodes, edges, piece.closed)
                out.append(_Piece(chain.chain_class, side_of_piece, label))
    return out


def _sharp_pairs_as_loops(pieces: list[_Piece], cut, notes: list[str]) -> list[_Piece]:
    """Two sharp lines between the same two UV vertices would lie on each
    other: the pair becomes one loop, and so a circle (a hole's rim that two
    sharp edges meet is two chains; as lines the holes of cheese and
    elephant were refused). Where a single triangle holds both chains at an
    end, that corner keeps any circle off too (its angle is the triangle's),
    and the pair is left free, with a note. A third line between the two
    vertices stays a line.
    """
    out: list[_Piece] = []
    open_by_ends: dict[frozenset, int] = {}
    for piece in pieces:
        nodes = piece.side.nodes
        if piece.chain_class == SHARP_AUTO and not piece.side.closed and nodes[0] != nodes[-1]:
            ends = frozenset((nodes[0], nodes[-1]))
            first = open_by_ends.pop(ends, None)
            if first is not None:
                out[first] = _joined(out[first], piece)
                continue
            open_by_ends[ends] = len(out)
        out.append(piece)
    loops = [p for p in out if p.junctions]
    cornered = {
        id(loop)
        for loop, at in zip(loops, cutting.single_triangle_nodes(cut, [p.side for p in loops]))
        if set(at) & set(loop.junctions)
    }
    for piece in out:
        if id(piece) in cornered:
            notes.append(
                f"{piece.label}: two sharp chains between the same two vertices, with a corner "
                "of one triangle where they meet; no line or circle holds there, left free"
            )
    return [piece for piece in out if id(piece) not in cornered]


def _joined(a: _Piece, b: _Piece) -> _Piece:
    """The loop of ``a`` (s to t) and then ``b`` back from t to s."""
    nodes, edges = b.side.nodes, b.side.edges
    if nodes[0] == a.side.nodes[0]:
        nodes, edges = nodes[::-1], edges[::-1]
    loop = cutting.Chain(a.side.nodes + nodes[1:-1], a.side.edges + edges, True)
    label = f"{a.label} and {b.label}, one loop"
    return _Piece(a.chain_class, loop, label, junctions=(0, len(a.side.nodes) - 1))


def _sharp_line_corners(cut, chains, all_sides) -> dict[tuple[int, int], list[int]]:
    """{(chain, side): node positions} where a sharp chain's line splits.

    A sharp open chain becomes lines that meet at its corners: the nodes
    where a single triangle holds both of its edges
    (``cutting.single_triangle_nodes``), and the tips where it turns back
    along a seam that ends in the surface. A line cannot bend there: with
    Smart UV Project's seams and the edges sharper than 30 degrees marked
    sharp, 13 of 35 CGAL meshes each had such a line, and the unwrap was
    refused. Marked lines stay whole: the artist asked for one straight
    line, and the solver names the vertex.
    """
    wanted = [
        (c, number)
        for c, (chain, sides) in enumerate(zip(chains, all_sides))
        if chain.chain_class == SHARP_AUTO
        for number, side in enumerate(sides)
        if not side.closed and len(side.nodes) >= 3
    ]
    sides = [all_sides[c][number] for c, number in wanted]
    found = cutting.single_triangle_nodes(cut, sides)
    tips = cutting.turning_back_nodes(cut, sides)
    corners = {}
    for key, positions, turning in zip(wanted, found, tips):
        positions = sorted(set(positions) | set(turning))
        if positions:
            corners[key] = positions
    return corners


def _add_chain(out, chain_class, side, origin, options) -> None:
    nodes = [int(v) for v in side.nodes]
    axis = {EdgeTag.LINE_U: "u", EdgeTag.LINE_V: "v"}.get(chain_class)
    if chain_class in (SHARP_AUTO, EdgeTag.LINE, EdgeTag.LINE_U, EdgeTag.LINE_V):
        if side.closed:
            if chain_class == SHARP_AUTO:
                if len(nodes) <= 3:
                    return  # (any three points lie on a circle; as a row it would fix their triangle)
                origin.type = "circle"
                out.add({"type": "circle", "vertices": nodes}, origin)
                return
            origin.type = "line"
            raise TagError(
                f"{origin.name()} is a closed loop: a straight line needs two ends", origin
            )
        origin.type = "line"
        constraint = {"type": "line", "vertices": nodes}
        if axis:
            constraint["axis"] = axis
        index = out.add(constraint, origin)
        if not axis and options.align_to_axes:
            out.free_axis_lines.append(index)
    elif chain_class == EdgeTag.CIRCLE:
        origin.type = "circle"
        if not side.closed or len(nodes) < 3:
            out.notes.append(f"{origin.name()} is not a closed loop (a seam cuts it?): left free")
            return
        out.add({"type": "circle", "vertices": nodes}, origin)
    else:  # SHARP_SHAPE, EdgeTag.SHAPE
        origin.type = "shape"
        if side.closed:
            if len(nodes) < 3:
                return
            nodes = nodes + nodes[:1]
        out.add({"type": "shape", "vertices": nodes}, origin)


def _add_regions(out, snapshot, cut, options) -> None:
    polygon_of_triangle = snapshot.tri_polygons
    for label, polygons in region_groups(snapshot, options):
        triangles = np.flatnonzero(np.isin(polygon_of_triangle, polygons))
        if len(triangles) == 0:
            continue  # not among the faces unwrapped
        islands = np.unique(cut.island_of_triangle[triangles])
        for part, island in enumerate(islands.tolist()):
            mine = triangles[cut.island_of_triangle[triangles] == island]
            text = label if len(islands) == 1 else f"{label}, part {part + 1} of {len(islands)}"
            origin = Origin(text, "region", faces=np.unique(polygon_of_triangle[mine]))
            out.add({"type": "region", "faces": mine.tolist()}, origin)


def _copy_edge(cut, a: int, b: int) -> np.ndarray:
    """(s, 2) copies of the directed Blender edge a -> b, one row per side."""
    rows = cut.copy_edges(min(a, b) * cut.n_vertices + max(a, b))
    return rows if a < b else rows[:, ::-1]


def _add_angles(out, snapshot, cut) -> None:
    if not snapshot.angles:
        return  # (the edge index costs 0.15 s at 300k faces)
    key_index = snapshot.edge_key_index()
    n = cut.n_vertices
    for angle in snapshot.angles:
        (a, b), (c, d) = angle["edge_a"], angle["edge_b"]
        kind = angle["kind"]
        degrees = ANGLE_KIND_DEGREES.get(kind, angle["degrees"])
        edges = [key_index.get(min(p, q) * n + max(p, q)) for p, q in ((a, b), (c, d))]
        label = f"angle constraint {angle['index']} ({kind.lower()}, {degrees:g} degrees)"
        if None in edges:
            origin = Origin(label, "angle", vertices=np.array([a, b, c, d], dtype=np.int64))
            raise TagError(
                f"{origin.name()}: its edges {a}-{b} / {c}-{d} are gone (the mesh was edited); "
                "remove it in the sidebar",
                origin,
            )
        origin = Origin(
            f"{label} between edges {edges[0]} and {edges[1]}",
            "angle",
            edges=np.array(edges, dtype=np.int64),
        )
        first, second = _copy_edge(cut, a, b), _copy_edge(cut, c, d)
        if len(first) == 0 or len(second) == 0:
            continue  # not among the faces unwrapped
        pair = next(
            (
                (p, q)
                for p in first.tolist()
                for q in second.tolist()
                if cut.island_of_copy[p[0]] == cut.island_of_copy[q[0]]
            ),
            None,
        )
        if pair is None:
            raise TagError(f"{origin.name()}: the two edges lie in different islands", origin)
        index = out.add({"type": "angle", "edges": [pair[0], pair[1]], "degrees": degrees}, origin)
        out.angles.append((index, degrees))


def _add_pins(out, snapshot, cut) -> None:
    if snapshot.loop_uv is None:
        return
    corner_loops = snapshot.tri_loops.reshape(-1)
    pinned = np.flatnonzero(snapshot.loop_pin[corner_loops])
    if len(pinned) == 0:
        return
    copies, first = np.unique(cut.copy_of_corner[pinned], return_index=True)
    uv = snapshot.loop_uv[corner_loops[pinned[first]]].astype(np.float64)
    islands = cut.island_of_copy[copies]
    for island in np.unique(islands).tolist():
        mine = islands == island
        scale = island_uv_scale(snapshot, cut, island, copies[mine], uv[mine])
        out.island_scale[island] = scale
        for copy, (u, v) in zip(copies[mine].tolist(), uv[mine].tolist()):
            vertex = int(cut.copy_vertex[copy])
            origin = Origin(
                f"pinned UV at vertex {vertex}", "pin", vertices=np.array([vertex], dtype=np.int64)
            )
            out.add({"type": "pin", "vertex": copy, "uv": [u / scale, v / scale]}, origin)


def island_uv_scale(snapshot, cut, island: int, copies: np.ndarray, uv: np.ndarray) -> float:
    """UV units per 3D unit for a pinned island, so that its pins stay put.

    The island keeps the texel density its faces have in the UV layer now
    (UV area / 3D area); without a usable area (fresh layer), the pins'
    spread over their 3D distance; with a single pin and no area, the
    island's 3D size maps to 1. (Two pins or more fix the scale in the
    solver, which fits the map to them: then this only sets its units.)
    """
    triangles = np.flatnonzero(cut.island_of_triangle == island)
    corners = snapshot.positions[snapshot.tri_vertices[triangles]]
    area_3d = (
        0.5
        * np.linalg.norm(
            np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1
        ).sum()
    )
    tri_uv = snapshot.loop_uv[snapshot.tri_loops[triangles]].astype(np.float64)
    e1, e2 = tri_uv[:, 1] - tri_uv[:, 0], tri_uv[:, 2] - tri_uv[:, 0]
    area_uv = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum()
    if area_3d > 0 and area_uv > 1e-12 * max(area_3d, 1e-30) and math.isfinite(area_uv):
        return math.sqrt(area_uv / area_3d)
    points = snapshot.positions[cut.copy_vertex[copies]]
    spread_3d = np.linalg.norm(points - points[0], axis=1)
    spread_uv = np.linalg.norm(uv - uv[0], axis=1)
    usable = spread_3d > 0
    if usable.any() and spread_uv[usable].max() > 0:
        return float((spread_uv[usable] / spread_3d[usable]).max())
    extent = np.ptp(corners.reshape(-1, 3), axis=0).max()
    return 1.0 / extent if extent > 0 else 1.0


# --- the second pass: axes and angle senses from a first solve -----------------------


def _directed_angle(p: np.ndarray, q: np.ndarray) -> float:
    """Counter-clockwise angle (degrees) from direction p to direction q."""
    return math.degrees(math.atan2(p[0] * q[1] - p[1] * q[0], p[0] * q[0] + p[1] * q[1]))


def _circular_distance(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


def decided(cset: ConstraintSet, constraints: list[dict]) -> ConstraintSet:
    """``cset`` with ``second_pass``'s choices: its ``constraints``, and no
    axis or sense left to choose."""
    return ConstraintSet(
        constraints=constraints,
        origins=list(cset.origins),
        notes=list(cset.notes),
        aligned=list(cset.free_axis_lines),
        island_scale=dict(cset.island_scale),
    )


def second_pass(
    cset: ConstraintSet, cut: cutting.Cut, copy_uv: np.ndarray, positions
) -> list[dict]:
    """The constraints for the final solve, decided from a first solve's UVs.

    - Lines without an axis (Align to Axes): per island, the longest such
      line takes the axis nearest to its direction, the others the axis
      nearest to theirs relative to it (when lines with a fixed axis or two
      pins fix the island's rotation, each takes its absolute nearest).
    - Every line along an axis also takes the sense it ran in (``sense``,
      the same relative to that longest line): without one the solver
      takes each line's turn onto its axis modulo 180 degrees, the nearest
      along a path of faces, and a line that curves in 3D (an arc of
      cheese's holes) was laid back along a parallel one, crushing the
      faces between them.
    - Angles: lines have no direction, so "90 degrees" may be +90 or -90
      and "parallel" 0 or 180: each takes the sense nearest to the first
      solve, but never one whose edges leave a vertex they share in one
      direction (``_folds``).

    :arg copy_uv: (c, 2) UV of each copy in the first solve.
    """
    constraints = [dict(c) for c in cset.constraints]

    def direction(vertices):
        return copy_uv[vertices[-1]] - copy_uv[vertices[0]]

    rotation_fixed: set[int] = set()
    pins_per_island: dict[int, int] = {}
    for c in cset.constraints:
        if c["type"] == "line" and "axis" in c:
            rotation_fixed.add(int(cut.island_of_copy[c["vertices"][0]]))
        if c["type"] == "pin":
            island = int(cut.island_of_copy[c["vertex"]])
            pins_per_island[island] = pins_per_island.get(island, 0) + 1
    rotation_fixed |= {i for i, count in pins_per_island.items() if count >= 2}

    by_island: dict[int, list[int]] = {}
    for index in cset.free_axis_lines:
        island = int(cut.island_of_copy[constraints[index]["vertices"][0]])
        by_island.setdefault(island, []).append(index)
    for island, lines in by_island.items():
        reference = 0.0
        if island not in rotation_fixed:

            def length(index):
                v = constraints[index]["vertices"]
                return float(np.linalg.norm(np.diff(positions[v], axis=0), axis=1).sum())

            longest = max(lines, key=length)
            phi = math.degrees(math.atan2(*direction(constraints[longest]["vertices"])[::-1]))
            reference = phi - 90.0 * round(phi / 90.0)  # its tilt off the nearest axis
        for index in lines:
            d = direction(constraints[index]["vertices"])
            phi = math.radians(math.degrees(math.atan2(d[1], d[0])) - reference)
            along_u, along_v = math.cos(phi), math.sin(phi)
            axis = "u" if abs(along_u) >= abs(along_v) else "v"
            constraints[index]["axis"] = axis
            constraints[index]["sense"] = 1 if (along_u if axis == "u" else along_v) >= 0 else -1
    for c in constraints:  # (the marked U / V lines: the way the first solve ran them)
        if c["type"] == "line" and "axis" in c and "sense" not in c:
            d = direction(c["vertices"])
            c["sense"] = 1 if d[0 if c["axis"] == "u" else 1] >= 0 else -1

    for index, degrees in cset.angles:
        (a, b), (c, d) = constraints[index]["edges"]
        measured = _directed_angle(copy_uv[b] - copy_uv[a], copy_uv[d] - copy_uv[c])
        candidates = [degrees, -degrees, 180.0 - degrees, degrees - 180.0]
        candidates = [x for x in candidates if not _folds((a, b), (c, d), x)] or candidates
        constraints[index]["degrees"] = min(
            candidates, key=lambda x: _circular_distance(x, measured)
        )
    return constraints


def _folds(first, second, degrees: float) -> bool:
    """True when edges meeting at a vertex would leave it in one direction:
    the faces between them fold (a "parallel" between two chains that meet
    there runs one on from the other instead)."""
    shared = set(first) & set(second)
    if len(shared) != 1 or set(first) == set(second):
        return False
    v = shared.pop()
    away = degrees + (180.0 if first[1] == v else 0.0) + (180.0 if second[1] == v else 0.0)
    return _circular_distance(away, 0.0) < 1e-9

# SPDX-License-Identifier: GPL-2.0-or-later
"""Cutting the triangles along seams, in the add-on (numpy and the native
module's corner gluing, no bpy).

The add-on hands the solver a mesh that is already cut: every Blender vertex
becomes one *copy* per fan sector that seams separate (a UV vertex, in
Blender's terms), and the solver gets no seam list. Then each side of a seam
is its own edge sequence, so a tagged chain along a seam becomes one
constraint per side, a loop that a seam cuts open becomes an open chain, and
a pin (stored per loop) belongs to exactly one copy. Islands are the
connected components of the copies.

Corners are numbered ``3 * t + k`` (corner ``k`` of triangle ``t``); side
``3 * t + k`` of a triangle runs from its corner ``k`` to corner ``k + 1``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np


def components(n: int, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Connected components of the graph on ``n`` nodes with edges ``a[i] - b[i]``.

    Union by minimum label with pointer jumping, vectorised.

    :return: (n,) int64 component label, 0..k-1 in order of each component's
       smallest node.
    """
    parent = np.arange(n, dtype=np.int64)
    a = np.asarray(a, dtype=np.int64)
    b = np.asarray(b, dtype=np.int64)
    while len(a):
        pa, pb = parent[a], parent[b]
        open_ = pa != pb
        if not open_.any():
            break
        a, b, pa, pb = a[open_], b[open_], pa[open_], pb[open_]
        # hang each higher root under a lower one; where a root meets several
        # (the last write wins) the others stay open for the next round.
        # Several times faster than np.minimum.at (numpy < 1.25), same labels.
        parent[np.maximum(pa, pb)] = np.minimum(pa, pb)
        while True:  # every node points at its root again
            jumped = parent[parent]
            if np.array_equal(jumped, parent):
                break
            parent = jumped
    # Each root is its component's smallest node (roots only ever hang under
    # smaller ones): numbering the roots in order labels the components.
    root_label = np.cumsum(parent == np.arange(n, dtype=np.int64)) - 1
    return root_label[parent]


@dataclass
class Cut:
    """The triangles of a mesh cut along its seams.

    ``m`` triangles, ``c`` copies (solver vertices), ``n`` Blender vertices.
    """

    copy_of_corner: np.ndarray  # (3m,) copy of each corner
    copy_vertex: np.ndarray  # (c,) Blender vertex of each copy
    triangles: np.ndarray  # (m, 3) int32, copies: the solver's triangles
    island_of_triangle: np.ndarray  # (m,) island label (connected components)
    island_of_copy: np.ndarray  # (c,)
    side_key: np.ndarray  # (3m,) Blender edge key low * n + high of each triangle side
    side_copies: np.ndarray  # (3m, 2) copies at the low and the high vertex of each side
    n_vertices: int  # Blender vertex count (for keys)
    side_order: np.ndarray  # sides sorted by key (for copy_edges)
    sorted_side_key: np.ndarray  # side_key[side_order]
    border_copy: np.ndarray  # (c,) bool: the copy ends a side no other side is joined to
    chain_walk: object = None  # ``cuv_native.split_chains`` (None: split_chains' own walk)

    @property
    def n_islands(self) -> int:
        return int(self.island_of_triangle.max()) + 1 if len(self.island_of_triangle) else 0

    def copy_edges(self, key: int) -> np.ndarray:
        """(s, 2) the distinct copy pairs (at low, at high vertex) of one Blender edge."""
        return self.copy_edges_of(np.array([key]))[0]

    def copy_edges_of(self, keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``copy_edges`` of many Blender edges in one go (a Python loop of
        them took 0.05 s of lion's 28 chains): the (s, 2) pairs, each key's
        in turn and sorted, and (s,) the index into ``keys`` of each pair."""
        keys = np.asarray(keys, dtype=np.int64)
        lo = np.searchsorted(self.sorted_side_key, keys, side="left")
        counts = np.searchsorted(self.sorted_side_key, keys, side="right") - lo
        owner = np.repeat(np.arange(len(keys)), counts)
        first = np.repeat(np.cumsum(counts) - counts, counts)  # each pair's key's first slot
        position = np.repeat(lo, counts) + np.arange(int(counts.sum())) - first
        rows = self.side_copies[self.side_order[position]]
        table = np.unique(np.column_stack([owner, rows]), axis=0)  # by key, then copies
        return table[:, 1:].astype(self.side_copies.dtype), table[:, 0]


def in_sorted(values: np.ndarray, sorted_keys: np.ndarray) -> np.ndarray:
    """``np.isin(values, sorted_keys)`` for keys already sorted (a binary
    search each, no sort of both arrays together)."""
    values = np.asarray(values)
    if len(sorted_keys) == 0:
        return np.zeros(values.shape, dtype=bool)
    position = np.minimum(np.searchsorted(sorted_keys, values), len(sorted_keys) - 1)
    return sorted_keys[position] == values


def edge_keys(vertex_pairs: np.ndarray, n_vertices: int) -> np.ndarray:
    """Keys ``low * n + high`` of (k, 2) vertex pairs."""
    pairs = np.asarray(vertex_pairs, dtype=np.int64).reshape(-1, 2)
    return pairs.min(axis=1) * n_vertices + pairs.max(axis=1)


def cut_along_seams(
    tri_vertices: np.ndarray, n_vertices: int, seam_pairs: np.ndarray, corner_cut, chain_walk=None
) -> Cut:
    """Split vertices into copies along seams; islands = components.

    Triangle sides shared by two triangles join the triangles' corners at
    both ends unless the edge is a seam. Sides shared by more than two
    triangles join them all (the solver then names the non-manifold edge),
    and so do inconsistently oriented neighbours (the solver names those too).

    :arg tri_vertices: (m, 3) Blender vertex indices.
    :arg seam_pairs: (k, 2) vertex pairs of the seam edges.
    :arg corner_cut: ``cuv_native.cut_corners``, which glues the corners (an
       edge table and a union-find in linear time: numpy's sort of the sides
       and two union-finds took 0.07 s of a 75k-face unwrap, this 0.02 s).
    :arg chain_walk: ``cuv_native.split_chains``, kept for ``split_chain_groups``.
    """
    tri = np.asarray(tri_vertices, dtype=np.int64).reshape(-1, 3)
    m = len(tri)
    glued = corner_cut(tri, n_vertices, np.asarray(seam_pairs, dtype=np.int64).reshape(-1, 2))
    copy_of_corner = glued["copy_of_corner"]
    island_of_triangle = glued["island_of_triangle"]
    order = glued["side_order"]
    joined_side = glued["joined_side"]

    flat = tri.reshape(-1)
    side_start = np.arange(3 * m, dtype=np.int64)
    side_end = 3 * (side_start // 3) + (side_start % 3 + 1) % 3
    va, vb = flat[side_start], flat[side_end]
    key = np.minimum(va, vb) * n_vertices + np.maximum(va, vb)

    n_copies = int(copy_of_corner.max()) + 1 if m else 0
    copy_vertex = np.zeros(n_copies, dtype=np.int64)
    copy_vertex[copy_of_corner] = flat
    island_of_copy = np.zeros(n_copies, dtype=np.int64)
    island_of_copy[copy_of_corner] = np.repeat(island_of_triangle, 3)

    border_copy = np.zeros(n_copies, dtype=bool)
    border_copy[copy_of_corner[side_start[~joined_side]]] = True
    border_copy[copy_of_corner[side_end[~joined_side]]] = True

    low_is_start = va <= vb
    copy_start, copy_end = copy_of_corner[side_start], copy_of_corner[side_end]
    side_copies = np.stack(
        [
            np.where(low_is_start, copy_start, copy_end),
            np.where(low_is_start, copy_end, copy_start),
        ],
        axis=1,
    )
    return Cut(
        copy_of_corner=copy_of_corner,
        copy_vertex=copy_vertex,
        triangles=copy_of_corner.reshape(-1, 3).astype(np.int32),
        island_of_triangle=island_of_triangle,
        island_of_copy=island_of_copy,
        side_key=key,
        side_copies=side_copies,
        n_vertices=n_vertices,
        side_order=order,
        sorted_side_key=key[order],
        border_copy=border_copy,
        chain_walk=chain_walk,
    )


# --- chains ------------------------------------------------------------------------


@dataclass
class Chain:
    """An ordered path (or loop) of edges in a graph."""

    nodes: list[int]  # vertices along the path; a loop does not repeat its first
    edges: list[int]  # edge ids, edges[i] joins nodes[i] and nodes[i + 1] (mod len for loops)
    closed: bool
    kind: int = 0  # the class the chain was split by


def split_chains(pairs: np.ndarray, kinds: np.ndarray | None = None) -> list[Chain]:
    """Split a graph of edges into maximal chains.

    Chains end at branch and end vertices (degree other than 2) and where the
    edge class changes; what is left are closed loops.

    :arg pairs: (k, 2) vertex pairs of the edges (edge id = row).
    :arg kinds: (k,) class of each edge (None: all one class).
    """
    # plain lists: the walk below reads them one element at a time
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2).tolist()
    kinds = [0] * len(pairs) if kinds is None else np.asarray(kinds).tolist()
    incident: dict[int, list[int]] = {}
    for edge, (a, b) in enumerate(pairs):
        incident.setdefault(a, []).append(edge)
        incident.setdefault(b, []).append(edge)
    # each vertex a chain passes through, with its two edges: found once, not
    # at every step of a walk
    through = {
        vertex: edges
        for vertex, edges in incident.items()
        if len(edges) == 2 and kinds[edges[0]] == kinds[edges[1]]
    }

    used = [False] * len(pairs)
    chains: list[Chain] = []

    def walk(start: int, edge: int) -> Chain:
        nodes, edges = [start], []
        at = start
        while True:
            used[edge] = True
            edges.append(edge)
            a, b = pairs[edge]
            at = b if a == at else a
            if at == start:
                return Chain(nodes, edges, True, kinds[edge])
            nodes.append(at)
            two = through.get(at)
            if two is None:
                return Chain(nodes, edges, False, kinds[edge])
            edge = two[1] if two[0] == edge else two[0]

    for vertex in sorted(incident):
        if vertex in through:
            continue
        for edge in incident[vertex]:
            if not used[edge]:
                chains.append(walk(vertex, edge))
    for edge in range(len(pairs)):
        if not used[edge]:
            chains.append(walk(min(pairs[edge]), edge))
    return chains


def split_chain_groups(pairs, bounds, kinds=None, walk=None) -> list[list[Chain]]:
    """``split_chains`` of each group of edges ``pairs[bounds[g]:bounds[g + 1]]``
    on its own, edge ids counted from the group's first. ``walk``:
    ``cuv_native.split_chains``, the same walk in C++, or None: the walk
    here. (With it and ``_node_triples``, ``tags.build`` of cheese's 1898
    sharp constraints took 0.12-0.15 s, against 0.19-0.21 s.)
    """
    bounds = [int(b) for b in bounds]
    if walk is None:
        return [
            split_chains(pairs[lo:hi], None if kinds is None else kinds[lo:hi])
            for lo, hi in zip(bounds, bounds[1:])
        ]
    found = walk(np.asarray(pairs, dtype=np.int64).reshape(-1, 2),
                 None if kinds is None else np.asarray(kinds, dtype=np.int64), np.asarray(bounds, dtype=np.int64))
    nodes, node_start = found["nodes"].tolist(), found["node_start"].tolist()
    edges, edge_start = found["edges"].tolist(), found["edge_start"].tolist()
    closed, kind, group_start = found["closed"].tolist(), found["kind"].tolist(), found["group_start"].tolist()
    out = []
    for g, lo in enumerate(bounds[:-1]):
        out.append([
            Chain(nodes[node_start[c]:node_start[c + 1]], [e - lo for e in edges[edge_start[c]:edge_start[c + 1]]],
                  closed[c], kind[c])
            for c in range(group_start[g], group_start[g + 1])
        ])
    return out


def chain_sides_of(cut: Cut, chains: list[np.ndarray]) -> list[list[Chain]]:
    """The sides of Blender-level chains in the cut mesh.

    Each Blender edge of a chain has one copy per side (two along a seam);
    the copies form paths and loops of their own, split where a seam meets
    the chain from one side. The chains' copy edges are found in one go (a
    ``copy_edges_of`` each cost mostly numpy's set-up for a few rows: with
    the walk above, ``tags.build`` for lion-head's 32 chains 3.5 -> 1.7 ms,
    for the 40 of bunny00 5.4 -> 3.2 ms).

    :arg chains: per chain, the (k, 2) Blender vertex pairs of its edges.
    :return: per chain, its sides: chains over copies, whose ``edges`` are
       row indices into that chain's vertex pairs.
    """
    chains = [np.asarray(p, dtype=np.int64).reshape(-1, 2) for p in chains]
    if not chains:
        return []
    lengths = np.array([len(p) for p in chains])
    keys = edge_keys(np.concatenate(chains), cut.n_vertices)
    pairs, owners = cut.copy_edges_of(keys)  # by key, so by chain
    first_key = np.cumsum(lengths) - lengths
    bounds = np.searchsorted(owners, np.r_[first_key, len(keys)])
    out = split_chain_groups(pairs, bounds, walk=cut.chain_walk)
    for c, (start, sides) in enumerate(zip(first_key.tolist(), out)):
        local = (owners[bounds[c]:bounds[c + 1]] - start).tolist()  # rows of this chain's vertex_pairs
        for side in sides:
            side.edges = [local[e] for e in side.edges]
    return out


def _node_triples(sides: list[Chain]):
    """Each side's nodes with their neighbours, all sides in one go (one
    numpy set-up per side cost cheese's 1800 sides 0.03 s): the (t, 3)
    triples (previous, node, next), and the side and node position of each.
    Every inner node of an open side, every node of a closed one
    (cyclically); sides of fewer than 3 nodes have none."""
    lengths = np.array([len(s.nodes) for s in sides], dtype=np.int64)
    closed = np.array([s.closed for s in sides], dtype=bool)
    flat = np.fromiter(itertools.chain.from_iterable(s.nodes for s in sides), dtype=np.int64, count=int(lengths.sum()))
    start = np.cumsum(lengths) - lengths
    count = np.where(lengths >= 3, np.where(closed, lengths, lengths - 2), 0)
    side = np.repeat(np.arange(len(sides)), count)
    position = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count) + (~closed[side])
    at, n = start[side], lengths[side]
    triples = np.column_stack([flat[at + (position - 1) % n], flat[at + position], flat[at + (position + 1) % n]])
    return triples, side, position, closed


def _per_side(n_sides: int, side: np.ndarray, position: np.ndarray) -> list[list[int]]:
    """The positions, as a list for each of ``n_sides`` sides."""
    out: list[list[int]] = [[] for _ in range(n_sides)]
    for s, p in zip(side.tolist(), position.tolist()):
        out[s].append(p)
    return out


def single_triangle_nodes(cut: Cut, sides: list[Chain]) -> list[list[int]]:
    """Per side (a chain over copies), the positions ``k`` of its nodes
    where one triangle holds both of the side's edges there, the triangle of
    ``nodes[k - 1], nodes[k], nodes[k + 1]`` (the inner nodes of an open
    side; every node of a closed one, cyclically).

    On that triangle's side the UV angle at the node is the triangle's own:
    step 1 turns each triangle as a whole, so no rotation can open it to the
    180 degrees a straight line needs (the solver's "inside the single
    triangle" error), and a circle must take that angle there.
    """
    triples, side, position, _ = _node_triples(sides)
    if len(triples) == 0:
        return [[] for _ in sides]
    on_side = np.zeros(len(cut.copy_vertex), dtype=bool)
    on_side[triples.reshape(-1)] = True  # (every node of a side with a triple)
    t = cut.triangles
    candidates = np.sort(t[on_side[t[:, 0]] & on_side[t[:, 1]] & on_side[t[:, 2]]], axis=1)
    known = set(map(tuple, candidates.tolist()))
    hit = np.fromiter((key in known for key in map(tuple, np.sort(triples, axis=1).tolist())), dtype=bool,
                      count=len(triples))
    return _per_side(len(sides), side[hit], position[hit])


def turning_back_nodes(cut: Cut, sides: list[Chain]) -> list[list[int]]:
    """Per side, the inner node positions of an open side where it turns
    back along the same Blender edge: the tip of a seam that ends inside the
    surface, which the side runs up on one bank and down on the other."""
    triples, side, position, closed = _node_triples(sides)
    vertex = cut.copy_vertex
    hit = ~closed[side] & (vertex[triples[:, 0]] == vertex[triples[:, 2]])
    return _per_side(len(sides), side[hit], position[hit])


def split_at(side: Chain, positions: list[int]) -> list[Chain]:
    """An open chain cut into consecutive pieces at the given inner node positions."""
    bounds = [0, *positions, len(side.nodes) - 1]
    return [
        Chain(side.nodes[a : b + 1], side.edges[a:b], False, side.kind)
        for a, b in zip(bounds, bounds[1:])
    ]

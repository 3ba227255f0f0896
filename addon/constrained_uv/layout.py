# SPDX-License-Identifier: GPL-2.0-or-later
"""Placing solved islands in the UV square (numpy only, no bpy).

The solver returns every island in 3D units around its own origin, so
islands overlap one another. :func:`shelf_layout` puts them side by side in
rows (no rotation, one common scale, so texel density stays uniform across
islands and objects) and scales the whole layout into the 0..1 square.
Blender's packer may then pack them tighter; starting from separated islands
also keeps it from merging two islands that happen to share a UV position.
"""

from __future__ import annotations

from typing import Callable

import numpy as np


def _complex(uv: np.ndarray) -> np.ndarray:
    """(m, 3) complex view u + iv of (m, 3, 2) corner UVs (float64; no copy
    when they already are, C-ordered). numpy reduces, broadcasts and
    strides over the short last axis slowly: on lion's 30k faces a
    rotation took 1.9 ms that way and 0.06 ms as a complex product, the
    bounding box 2.4 ms and 0.12 ms."""
    return np.ascontiguousarray(uv, dtype=np.float64).view(np.complex128)[..., 0]


def _real(z: np.ndarray) -> np.ndarray:
    """(m, 3, 2) float64 corner UVs from their (m, 3) complex form."""
    return np.ascontiguousarray(z).view(np.float64).reshape(*z.shape, 2)


def signed_areas(uv: np.ndarray) -> np.ndarray:
    """Signed area of each UV triangle; positive when counter-clockwise.

    :arg uv: (m, 3, 2) corner UVs.
    :rtype: (m,) float64
    """
    uv = np.asarray(uv, dtype=np.float64)
    e1 = uv[:, 1] - uv[:, 0]
    e2 = uv[:, 2] - uv[:, 0]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def island_bounds(uv: np.ndarray, island_of_face: np.ndarray, n_islands: int):
    """Bounding box of each island.

    :arg uv: (m, 3, 2) corner UVs.
    :arg island_of_face: (m,) island index of each triangle, in 0..n_islands-1.
    :return: (lower, upper), each (n_islands, 2); islands without faces get
       an empty box at the origin.
    """
    lower = np.zeros((n_islands, 2))
    upper = np.zeros((n_islands, 2))
    if len(island_of_face) == 0:
        return lower, upper
    z = _complex(uv)
    parts = (z.real, z.imag)  # (m, 3) each
    if n_islands == 1:
        return np.array([[p.min() for p in parts]]), np.array([[p.max() for p in parts]])
    order = np.argsort(island_of_face, kind="stable")
    islands = island_of_face[order]
    starts = np.flatnonzero(np.r_[True, islands[1:] != islands[:-1]])
    present = islands[starts]
    for axis, p in enumerate(parts):  # corner by corner, then island by island
        low = np.minimum(np.minimum(p[:, 0], p[:, 1]), p[:, 2])[order]
        high = np.maximum(np.maximum(p[:, 0], p[:, 1]), p[:, 2])[order]
        lower[present, axis] = np.minimum.reduceat(low, starts)
        upper[present, axis] = np.maximum.reduceat(high, starts)
    return lower, upper


def outline_points(
    uv: np.ndarray, copy_of_corner: np.ndarray, island_of_copy: np.ndarray, outline: np.ndarray,
    n_islands: int,
) -> list[np.ndarray]:
    """Each island's UV points that its convex hull can pass through.

    :arg uv: (m, 3, 2) corner UVs.
    :arg copy_of_corner: (3m,) copy (solver vertex) of each corner.
    :arg island_of_copy: (c,) island of each copy.
    :arg outline: (c,) bool, the copies to take: an island's border copies
       suffice where no face is flipped (an interior vertex of a locally
       injective map lies inside its one-ring, so never on the hull).
    :return: per island, a (k, 2) array of its outline copies' UVs, each copy once.
    """
    corner_uv = np.asarray(uv, dtype=np.float64).reshape(-1, 2)
    corners = np.flatnonzero(outline[copy_of_corner])
    copies, first = np.unique(copy_of_corner[corners], return_index=True)
    corner = corners[first]
    order = np.argsort(island_of_copy[copies], kind="stable")
    islands = island_of_copy[copies][order]
    bounds = np.searchsorted(islands, np.arange(n_islands + 1))
    points = corner_uv[corner[order]]
    return [points[bounds[i] : bounds[i + 1]] for i in range(n_islands)]


def packer_rotations(
    points: list[np.ndarray], fit_angle: Callable[[list], float], turn: np.ndarray | None = None
) -> np.ndarray:
    """Per island, the rotation (radians, counter-clockwise) that Blender's
    packer before 3.5 gives it with ``rotate=True``: the angle ``fit_angle``
    (``mathutils.geometry.box_fit_2d``: the smallest box around the convex
    hull) and a quarter turn more if the island then lies wider than tall.

    :arg points: per island, its outline UVs (:func:`outline_points`).
    :arg turn: (n_islands,) bool, the islands to rotate (None: all); others get 0.
    """
    angles = np.zeros(len(points))
    for i, xy in enumerate(points):
        if len(xy) < 3 or (turn is not None and not turn[i]):
            continue
        angle = float(fit_angle(xy.tolist()))
        c, s = np.cos(angle), np.sin(angle)
        turned = xy @ np.array([[c, s], [-s, c]])
        width, height = turned.max(axis=0) - turned.min(axis=0)
        angles[i] = angle + (0.5 * np.pi if height < width else 0.0)
    return angles


def rotate_islands(uv: np.ndarray, island_of_face: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Corner UVs with each island rotated about the origin by its angle.

    :arg uv: (m, 3, 2); :arg island_of_face: (m,); :arg angles: per island.
    """
    turn = np.exp(1j * np.asarray(angles, dtype=np.float64))
    z = _complex(uv)
    return _real(z * turn[0] if len(turn) == 1 else z * turn[island_of_face][:, None])


def shelf_layout(
    uvs: list[np.ndarray],
    islands_of_faces: list[np.ndarray],
    island_counts: list[int],
    margin: float = 0.001,
    keep: list[np.ndarray | None] | None = None,
) -> list[np.ndarray]:
    """Lay the islands of several solves out in rows and fit them into 0..1.

    Islands keep their shape and orientation; one uniform scale applies to
    all of them, chosen so that the layout's longer side spans
    ``1 - 2 * margin``. Islands are at least ``margin`` apart (and never
    touch, even with margin 0).

    :arg uvs: per solve, (m, 3, 2) float64 corner UVs in 3D units.
    :arg islands_of_faces: per solve, (m,) island index of each triangle.
    :arg island_counts: per solve, the number of islands.
    :arg margin: space around and between islands, in UV units (0..0.5).
    :arg keep: per solve, None or an (n_islands,) bool mask of islands that
       stay where they are (pinned islands, already in UV units); they take
       no part in the layout.
    :return: per solve, the (m, 3, 2) float64 corner UVs in the unit square.
    :raises ValueError: when the islands have no extent at all.
    """
    margin = min(max(float(margin), 0.0), 0.49)
    if keep is None:
        keep = [None] * len(uvs)
    keep = [
        np.zeros(count, dtype=bool) if k is None else np.asarray(k, dtype=bool)
        for k, count in zip(keep, island_counts)
    ]
    lowers, uppers = [], []
    for uv, island_of_face, count in zip(uvs, islands_of_faces, island_counts):
        lower, upper = island_bounds(uv, island_of_face, count)
        lowers.append(lower)
        uppers.append(upper)
    if not lowers:
        return []
    kept_all = np.concatenate(keep)
    if kept_all.all():
        return [np.array(uv, dtype=np.float64) for uv in uvs]
    lower = np.concatenate(lowers)
    size = np.concatenate(uppers) - lower
    size[kept_all] = 0.0
    if len(size) == 0 or size.max() <= 0.0 or not np.isfinite(size).all():
        raise ValueError("the solved islands have no extent")

    n_placed = int((~kept_all).sum())
    side = np.sqrt(max((size[:, 0] * size[:, 1]).sum(), size.max() ** 2 / n_placed))
    gap = max(margin, 1e-3) * side
    row_width = max(size[:, 0].max(), np.sqrt(((size + gap) ** 2).sum()))

    place = np.zeros_like(lower)
    x = y = row_height = 0.0
    for k in np.argsort(-size[:, 1], kind="stable"):
        if kept_all[k]:
            continue
        if x > 0.0 and x + size[k, 0] > row_width:
            y += row_height + gap
            x = row_height = 0.0
        place[k] = (x, y)
        x += size[k, 0] + gap
        row_height = max(row_height, size[k, 1])
    extent = (place + size)[~kept_all].max()
    scale = (1.0 - 2.0 * margin) / extent

    result = []
    first = 0
    shifts = (place - lower) @ np.array([1, 1j])  # per island, as u + iv
    for uv, island_of_face, count, kept in zip(uvs, islands_of_faces, island_counts, keep):
        shift = shifts[first : first + count]
        z = _complex(uv)
        z = z + (shift[0] if count == 1 else shift[island_of_face][:, None])
        placed = _real(z * scale + margin * (1 + 1j))
        if kept.any():
            stays = kept[island_of_face]
            placed[stays] = uv[stays]
        result.append(placed)
        first += count
    return result

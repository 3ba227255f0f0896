"""IslandCache through the module: the islands of one mesh solved by an
earlier unwrap are handed out again where their input is the same, and the
result is what a solve without the cache gives."""

import cuv_native
import numpy as np
import pytest


def two_grids(n=8):
    """Two bumpy grids side by side (two islands), a line along a row of each:
    (vertices, triangles, seams, [line on the first, line on the second])."""
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    z = 0.3 * np.exp(-8 * ((x - 0.5) ** 2 + (y - 0.5) ** 2))
    one = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    vertices = np.concatenate([one, one + [2.0, 0, 0]])
    triangles = np.concatenate([tris, tris + len(one)]).astype(np.int32)
    row = idx[n // 2, 1:-1]
    lines = [{"type": "line", "vertices": row.tolist()},
             {"type": "line", "vertices": (row + len(one)).tolist()}]
    return vertices, triangles, np.zeros((0, 2), dtype=np.int32), lines


def vertex_uvs(triangles, uv, count):
    at = np.full((count, 2), np.nan)
    at[triangles.ravel()] = np.asarray(uv).reshape(-1, 2)
    return at


def test_an_island_whose_line_stayed_is_not_solved_again():
    v, t, s, lines = two_grids()
    cache = cuv_native.IslandCache()
    cuv_native.unwrap(v, t, s, lines, cache=cache)
    assert len(cache) == 2 and cache.reused == 0

    again = cuv_native.unwrap(v, t, s, lines[1:], cache=cache)
    assert cache.reused == 1
    fresh = cuv_native.unwrap(v, t, s, lines[1:])
    assert np.array_equal(np.asarray(again["uv"]), np.asarray(fresh["uv"]))

    # The kept island's line is still straight in the UVs handed out again.
    at = vertex_uvs(t, again["uv"], len(v))[lines[1]["vertices"]]
    chord = at[-1] - at[0]
    off = np.abs(chord[0] * (at[:, 1] - at[0, 1]) - chord[1] * (at[:, 0] - at[0, 0])) / (chord @ chord)
    assert off.max() < 1e-9


def test_other_options_are_solved_again():
    v, t, s, lines = two_grids()
    cache = cuv_native.IslandCache()
    cuv_native.unwrap(v, t, s, lines, cache=cache)
    cuv_native.unwrap(v, t, s, lines, {"max_iterations": 2}, cache=cache)
    assert cache.reused == 0
    cuv_native.unwrap(v, t, s, lines, cache=cache)
    assert cache.reused == 2


def test_the_cache_must_be_an_island_cache():
    v, t, s, lines = two_grids(2)
    with pytest.raises(cuv_native.InputError) as error:
        cuv_native.unwrap(v, t, s, cache={})
    assert str(error.value) == "cache must be a cuv_native.IslandCache or None"
    with pytest.raises(cuv_native.InputError) as error:
        cuv_native.IslandCache(budget_mb=0)
    assert str(error.value) == "budget_mb must be positive"

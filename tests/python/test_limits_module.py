"""What the module adds around a solve: cancelling it from another thread
(CancelToken, Cancelled), the memory limit (options["memory_limit_mb"],
MemoryLimitError) and the checks on index arrays (no silent truncation of
float indices, no wrap-around of int64 ones)."""

import re
import threading
import time

import cuv_native
import numpy as np
import pytest


def grid(n, bump=0.2):
    """(n+1)^2 vertices, 2 n^2 triangles, counter-clockwise seen from +z."""
    x, y = np.meshgrid(np.linspace(0, 1, n + 1), np.linspace(0, 1, n + 1))
    z = bump * np.sin(3 * x) * np.cos(2 * y)
    verts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    a, b, c, d = (
        idx[:-1, :-1].ravel(),
        idx[:-1, 1:].ravel(),
        idx[1:, 1:].ravel(),
        idx[1:, :-1].ravel(),
    )
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]).astype(np.int32)
    return verts, tris, np.zeros((0, 2), dtype=np.int32)


def input_error(*args, **kwargs):
    with pytest.raises(cuv_native.InputError) as error:
        cuv_native.unwrap(*args, **kwargs)
    return str(error.value)


# ---- cancel ---------------------------------------------------------------------------


def test_cancel_token_is_event_like():
    token = cuv_native.CancelToken()
    assert not token.is_set() and not token.cancelled
    token.set()
    assert token.is_set() and token.cancelled
    token.clear()
    assert not token.is_set()
    assert token.progress == (0, 0)


def test_an_unset_token_changes_nothing_and_reports_progress():
    v, t, s = grid(6)
    token = cuv_native.CancelToken()
    with_token = cuv_native.unwrap(v, t, s, [], {}, cancel=token)
    plain = cuv_native.unwrap(v, t, s)
    assert np.array_equal(with_token["uv"], plain["uv"])
    assert token.progress == (1, 1)


def test_a_set_token_cancels_before_any_work():
    v, t, s = grid(4)
    token = cuv_native.CancelToken()
    token.set()
    with pytest.raises(cuv_native.Cancelled):
        cuv_native.unwrap(v, t, s, cancel=token)
    assert not issubclass(cuv_native.Cancelled, (ValueError, RuntimeError))


def test_cancel_from_another_thread_during_a_big_solve():
    v, t, s = grid(400)  # 320k triangles: several seconds uncancelled
    token = cuv_native.CancelToken()
    timer = threading.Timer(0.2, token.set)
    result = None
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(cuv_native.Cancelled, match="cancelled"):
            result = cuv_native.unwrap(v, t, s, cancel=token)
    finally:
        timer.cancel()
    took = time.perf_counter() - start
    assert result is None
    assert took < 6.0, took
    # The same token, cleared, runs a small solve to the end.
    token.clear()
    small = grid(5)
    assert np.isfinite(cuv_native.unwrap(*small, cancel=token)["uv"]).all()


def test_cancel_must_be_a_token():
    v, t, s = grid(2)
    assert (
        input_error(v, t, s, cancel=threading.Event())
        == "cancel must be a cuv_native.CancelToken or None"
    )
    assert np.isfinite(cuv_native.unwrap(v, t, s, cancel=None)["uv"]).all()


# ---- memory limit ---------------------------------------------------------------------


def test_memory_limit_refuses_with_a_clear_message():
    v, t, s = grid(100)  # 20000 triangles
    with pytest.raises(cuv_native.MemoryLimitError) as error:
        cuv_native.unwrap(v, t, s, [], {"memory_limit_mb": 4})
    assert re.fullmatch(
        r"the mesh \(20000 faces\) needs about [0-9.]+ MB for its set-up, over the 4\.0 MB "
        r"memory limit: raise the limit or unwrap fewer faces at once",
        str(error.value),
    ), str(error.value)
    assert isinstance(error.value, MemoryError)
    assert isinstance(error.value, cuv_native.SolverError)
    assert np.isfinite(cuv_native.unwrap(v, t, s, [], {"memory_limit_mb": 0})["uv"]).all()
    assert np.isfinite(cuv_native.unwrap(v, t, s, [], {"memory_limit_mb": 4000.5})["uv"]).all()


def test_memory_limit_option_values():
    v, t, s = grid(2)
    for bad in (-1, float("nan"), float("inf"), True, "big"):
        assert (
            input_error(v, t, s, [], {"memory_limit_mb": bad})
            == 'unwrap(): "options.memory_limit_mb" must be a non-negative number (0: no limit)'
        )


# ---- index arrays ---------------------------------------------------------------------


def square():
    v = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=np.float64)
    return v, np.array([[0, 1, 2], [0, 2, 3]]), np.zeros((0, 2), dtype=np.int32)


def test_float_indices_are_refused_naming_the_face():
    v, t, s = square()
    bad = t.astype(np.float64)
    bad[1, 2] = 2.5
    assert input_error(v, bad, s) == "face 1 has index 2.5, not an integer"
    bad[1, 2] = np.nan
    assert input_error(v, bad, s) == "face 1 has index nan, not an integer"
    assert input_error(v, [[0, 1, 2], [0, 2, 3.5]], s) == "face 1 has index 3.5, not an integer"


def test_whole_float_indices_are_taken():
    v, t, s = square()
    r = cuv_native.unwrap(v, t.astype(np.float32), s)
    assert np.isfinite(r["uv"]).all() and r["uv"].shape == (2, 3, 2)


def test_boolean_indices_are_refused():
    v, t, s = square()
    assert (
        input_error(v, np.ones((2, 3), dtype=bool), s)
        == "face 0 has index True, not an integer (triangles holds booleans, not vertex indices)"
    )


def test_oversized_indices_do_not_wrap_around():
    v, t, s = square()
    big = t.astype(np.int64)
    big[1, 1] = 2**32 + 2  # int32 would wrap this to 2, a valid vertex
    assert input_error(v, big, s) == "face 1 has index 4294967298, out of range for a vertex index"
    big[1, 1] = -(2**40)
    assert (
        input_error(v, big, s) == "face 1 has index -1099511627776, out of range for a vertex index"
    )
    assert (
        input_error(v, t.astype(np.float64) * 1e10, s)
        == "face 0 has index 10000000000.0, out of range for a vertex index"
    )
    assert input_error(v, t.astype(np.uint64) + np.uint64(2**63), s).startswith("face 0 has index ")


def test_negative_and_too_large_indices_name_the_face():
    v, t, s = square()
    neg = t.copy()
    neg[1, 0] = -1
    assert input_error(v, neg, s) == "face 1 uses vertex -1, out of range 0..3"
    far = t.copy()
    far[0, 2] = 4
    assert input_error(v, far, s) == "face 0 uses vertex 4, out of range 0..3"


def test_seam_indices_get_the_same_checks():
    v, t, _ = square()
    assert input_error(v, t, np.array([[0, 2.5]])) == "seam 0 has index 2.5, not an integer"
    assert (
        input_error(v, t, np.array([[0, 2**33]]))
        == "seam 0 has index 8589934592, out of range for a vertex index"
    )
    assert input_error(v, t, np.array([[True, False]])).startswith("seam 0 has index True")


def test_non_numeric_index_arrays():
    v, _, s = square()
    assert input_error(v, np.array([["a", "b", "c"]]), s).startswith(
        "triangles must be an array of integer vertex indices, not dtype"
    )
    assert input_error(v, np.array([[1 + 2j, 0, 1]]), s).startswith(
        "triangles must be an array of integer vertex indices, not dtype"
    )

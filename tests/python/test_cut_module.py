"""cuv_native.cut_corners, the add-on's cut along seams: its numbering on a
small strip, and its refusals naming the argument and row."""

import numpy as np
import pytest

import cuv_native

# A strip of four triangles over vertices 0..5:  0-1-2 on top, 3-4-5 below.
STRIP = np.array([[0, 3, 1], [1, 3, 4], [1, 4, 2], [2, 4, 5]], dtype=np.int64)


def test_without_seams_every_vertex_is_one_copy_and_one_island():
    cut = cuv_native.cut_corners(STRIP, 6, np.zeros((0, 2), dtype=np.int64))
    # copies numbered by their first corner: vertex order of first use 0, 3, 1, 4, 2, 5
    assert cut["copy_of_corner"].tolist() == [0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5]
    assert cut["island_of_triangle"].tolist() == [0, 0, 0, 0]
    assert cut["joined_side"].dtype == bool


def test_a_seam_across_the_strip_splits_it_in_two():
    cut = cuv_native.cut_corners(STRIP, 6, np.array([[4, 1]]))
    assert cut["island_of_triangle"].tolist() == [0, 0, 1, 1]
    copies = cut["copy_of_corner"]
    assert copies[3] != copies[6]  # vertex 1 on either side of the seam
    assert copies[5] != copies[7]  # vertex 4 too
    # the seam's sides: 4 -> 1 (side 5, triangle 1's last) and 1 -> 4 (side 6)
    assert not cut["joined_side"][[5, 6]].any()
    assert cut["joined_side"][[1, 3, 7, 9]].all()  # edges 1-3 and 2-4
    assert len(set(copies.tolist())) == 8


def test_sides_are_ordered_by_edge_then_side():
    cut = cuv_native.cut_corners(STRIP, 6, np.zeros((0, 2), dtype=np.int64))
    start = STRIP.reshape(-1)
    end = STRIP[:, [1, 2, 0]].reshape(-1)
    key = np.minimum(start, end) * 6 + np.maximum(start, end)
    assert cut["side_order"].tolist() == np.argsort(key, kind="stable").tolist()


def test_bad_input_names_the_argument_and_row():
    none = np.zeros((0, 2), dtype=np.int64)
    with pytest.raises(cuv_native.InputError, match="triangles row 2 has index 6, not one of the 6 vertices"):
        cuv_native.cut_corners(np.vstack([STRIP[:2], [[1, 4, 6]]]), 6, none)
    with pytest.raises(cuv_native.InputError, match="seams row 0 has index -1"):
        cuv_native.cut_corners(STRIP, 6, np.array([[-1, 2]]))
    with pytest.raises(cuv_native.InputError, match=r"triangles must be an integer array of shape \(n, 3\)"):
        cuv_native.cut_corners(STRIP.astype(float), 6, none)
    with pytest.raises(cuv_native.InputError, match=r"seams must be an integer array of shape \(n, 2\)"):
        cuv_native.cut_corners(STRIP, 6, np.array([[1, 2, 3]]))

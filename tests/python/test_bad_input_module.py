"""The bad-input catalogue (tests/bad_input/catalogue.json) through the
Python module: the same exact messages as the library and the CLI (the C++
side is tests/cpp/test_bad_input_catalogue.cpp), and unwraps checked from
the UVs alone. Then what only the module sees: array shapes and dtypes,
non-finite numbers inside constraint dicts, option dicts."""

import json
import math
import os
import sys

import numpy as np
import pytest

import cuv_native

HERE = os.path.dirname(os.path.abspath(__file__))
CATALOGUE = os.path.join(os.path.dirname(HERE), "bad_input")
sys.path.insert(0, CATALOGUE)
import catalogue_files  # noqa: E402  (tests/bad_input: shared with the other suite)


load_cases = catalogue_files.load_cases
def read_mesh(path):
    verts, faces, _ = catalogue_files.read_mesh(path)
    return np.array(verts, dtype=np.float64).reshape(-1, 3), faces


def check_uvs(verts, tris, seams, uv, isometric):
    """'' or what is wrong, from the UVs alone."""
    problems = []
    if not np.isfinite(uv).all():
        return "a non-finite UV"
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    flipped = int(np.sum(~(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0] > 0)))
    if flipped:
        problems.append("%d flipped" % flipped)
    seam_set = {tuple(sorted(s)) for s in seams}
    uses = {}
    for t, tri in enumerate(tris):
        for k in range(3):
            uses.setdefault(tuple(sorted((tri[k], tri[(k + 1) % 3]))), []).append(t)
    extent = float(np.abs(uv).max())
    gap = 0.0
    for edge, faces in uses.items():
        if len(faces) != 2 or edge in seam_set:
            continue
        for v in edge:
            a = uv[faces[0], list(tris[faces[0]]).index(v)]
            b = uv[faces[1], list(tris[faces[1]]).index(v)]
            gap = max(gap, float(np.linalg.norm(a - b)))
    if not gap <= 1e-9 * extent:
        problems.append("corners disagree by %g" % gap)
    if isometric:
        worst = 0.0
        for t, tri in enumerate(tris):
            for k in range(3):
                l3 = np.linalg.norm(verts[tri[(k + 1) % 3]] - verts[tri[k]])
                l2 = np.linalg.norm(uv[t, (k + 1) % 3] - uv[t, k])
                worst = max(worst, abs(l2 / l3 - 1))
        if not worst < 1e-6:
            problems.append("edge lengths change by %g" % worst)
    return "; ".join(problems)


def case_id(case):
    return case["id"]


MODULE_CASES = [c for c in load_cases() if not c.get("cli_only")]


@pytest.mark.parametrize("case", MODULE_CASES, ids=case_id)
def test_catalogue_case(case):
    if "known_bug" in case:
        pytest.skip("known bug (disabled in C++ too): " + case["known_bug"])
    verts, faces = read_mesh(os.path.join(CATALOGUE, case["mesh"]))
    assert all(len(f) == 3 for f in faces), "module cases are triangle meshes"
    tris = np.array(faces, dtype=np.int32).reshape(-1, 3)
    document = {}
    if "case" in case:
        with open(os.path.join(CATALOGUE, case["case"])) as f:
            document = json.load(f)
    seams = np.array(document.get("seams", []), dtype=np.int32).reshape(-1, 2)
    constraints = document.get("constraints", [])
    options = document.get("options", {})
    if case["expect"] == "error":
        with pytest.raises(cuv_native.InputError) as error:
            cuv_native.unwrap(verts, tris, seams, constraints, options)
        assert str(error.value) == case["message"]
        assert isinstance(error.value, ValueError)
    else:
        result = cuv_native.unwrap(verts, tris, seams, constraints, options)
        uv = result["uv"]
        assert uv.shape == (len(tris), 3, 2)
        assert check_uvs(verts, tris, seams, uv, case.get("isometric", False)) == ""
        assert len(result["islands"]) == case["islands"]
        assert len(result["flipped_faces"]) == 0


# ---- what only the module sees -------------------------------------------------------

def square():
    verts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=np.float64)
    tris = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int32)
    return verts, tris, np.zeros((0, 2), dtype=np.int32)


def input_error(*args):
    with pytest.raises(cuv_native.InputError) as error:
        cuv_native.unwrap(*args)
    return str(error.value)


def test_empty_arrays_are_the_empty_mesh():
    assert input_error(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32), np.zeros((0, 2))) == "the mesh has no faces"
    assert input_error([], [], []) == "the mesh has no faces"


def test_array_shapes_name_the_argument():
    v, t, s = square()
    assert input_error(v[:, :2], t, s) == "vertices must have shape (n, 3)"
    assert input_error(v, t[:, :2], s) == "triangles must have shape (n, 3)"
    assert input_error(v, t, np.zeros((1, 3), dtype=np.int32)) == "seams must have shape (n, 2)"
    assert input_error("not an array", t, s) == "vertices must be a numeric array"


def grid(n=4):
    """(n + 1)^2 vertices on a low dome, each quad split along one diagonal."""
    s, r = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    x, y = s.ravel() / n, r.ravel() / n
    v = np.column_stack([x, y, 0.2 * (1 - (x - 0.5) ** 2 - (y - 0.5) ** 2)])
    quads = [(r * (n + 1) + s, r * (n + 1) + s + 1, (r + 1) * (n + 1) + s + 1, (r + 1) * (n + 1) + s)
             for r in range(n) for s in range(n)]
    t = np.array([tri for a, b, c, d in quads for tri in ((a, b, c), (a, c, d))], dtype=np.int32)
    return v, t, np.zeros((0, 2), dtype=np.int32)


def test_every_fault_one_call_found_comes_with_the_error():
    v, t, s = grid()
    open_row = {"type": "circle", "vertices": [0, 1, 2]}  # no edge closes it
    constraints = [open_row, {"type": "line", "vertices": [5, 6, 7]}, dict(open_row, vertices=[10, 11, 12])]
    with pytest.raises(cuv_native.InputError) as error:
        cuv_native.unwrap(v, t, s, constraints)
    assert str(error.value).startswith("constraint 0 (circle): vertices ")
    assert len(error.value.also) == 1 and error.value.also[0].startswith("constraint 2 (circle): vertices ")
    with pytest.raises(cuv_native.InputError) as error:
        cuv_native.unwrap(v, t, s, constraints[:1])
    assert error.value.also == []


def test_nan_and_inf_arrive_as_the_library_names_them():
    v, t, s = square()
    v[2, 0] = np.nan
    assert input_error(v, t, s) == "vertex 2 has a non-finite coordinate"
    v[2, 0], v[1, 2] = np.inf, -np.inf
    assert input_error(v, t, s) == "2 vertices have non-finite coordinates: 1, 2"


def test_other_dtypes_and_layouts_are_converted():
    v, t, s = square()
    big = np.asfortranarray(np.vstack([v, v + 5]))
    tris64 = np.array(t, dtype=np.int64)
    r = cuv_native.unwrap(big, tris64, s.astype(np.uint8))
    assert np.isfinite(r["uv"]).all()
    assert r["uv"].shape == (2, 3, 2)


def test_non_finite_numbers_in_constraint_dicts():
    v, t, s = square()
    assert input_error(v, t, s, [{"type": "pin", "vertex": 0, "uv": [math.nan, 0.0]}]) == \
        "constraint 0: \"uv\" must be two finite numbers"
    assert input_error(v, t, s, [{"type": "angle", "edges": [[0, 1], [1, 2]], "degrees": math.inf}]) == \
        "constraint 0: \"degrees\" must be a finite number"
    assert input_error(v, t, s, [{"type": "pin", "vertex": np.int64(0), "uv": np.array([np.nan, 1.0])}]) == \
        "constraint 0: \"uv\" must be two finite numbers"


def test_constraint_values_of_unknown_python_types():
    v, t, s = square()
    assert input_error(v, t, s, [{"type": "line", "vertices": [0, object()]}]) == \
        "constraints: cannot read a value of type object"
    assert input_error(v, t, s, [{"type": "line", "vertices": {0, 1}}]).startswith("constraints: cannot read")


def test_option_dicts():
    v, t, s = square()
    # the CLI's parser of the case file's "options", with its messages
    assert input_error(v, t, s, [], {"max_iter": 3}).startswith('unwrap(): unknown key "options.max_iter" (expected')
    assert input_error(v, t, s, [], {"max_iterations": -1}) == \
        'unwrap(): "options.max_iterations" must be a non-negative integer'
    assert input_error(v, t, s, [], {"flip_weight_increment": math.nan}) == \
        'unwrap(): "options.flip_weight_increment" must be a positive number'
    assert input_error(v, t, s, [], {"reweighting": "cubic"}) == \
        'unwrap(): "options.reweighting" must be "additive", "multiplicative" or "neighbourhood"'


def test_a_failed_call_leaves_the_arrays_alone():
    v, t, s = square()
    v[3, 1] = np.nan
    before = (v.copy(), t.copy())
    input_error(v, t, s)
    assert np.array_equal(v, before[0], equal_nan=True) and np.array_equal(t, before[1])


def test_no_nan_leaves_the_module_on_extreme_but_valid_scales():
    v, t, s = square()
    for scale in (1e-90, 1e-12, 1e12, 1e90):
        r = cuv_native.unwrap(v * scale + 3 * scale, t, s)
        uv = r["uv"]
        assert np.isfinite(uv).all(), scale
        e = np.linalg.norm(uv[0, 1] - uv[0, 0])
        assert abs(e / scale - 1) < 1e-9, scale

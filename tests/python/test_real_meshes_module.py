"""Real meshes that no one here wrote (Debian's libcgal-demo, installed by
scripts/setup.sh), unwrapped through the module and checked from the UVs.

man.off with one line over the foot's sole: of the faces the line leaves
flipped, a cluster of 1133 is one the local repair's untangling cannot move
at 2 rings (no face unflipped in 40 Newton steps) and repairs at 4. A solver
that gives up on such a cluster leaves those 1133 faces flipped (the
whole-island untangling fails too). With the benchmark's 20 lines and 20
circles and re-weighting held to 8 iterations, step 2 stops with
constrained edges turned back; a solver that hands that map on leaves
2777 faces flipped.

cylinder_locally_refined.off with the benchmark's lines and circles and two
pins away from where the map puts them: a repair that holds a circle's scale
at the value it began with, after an earlier patch changed it, bends that
circle.
"""

import json
import os

import cuv_native
import numpy as np
import pytest
from cgal_tarball import read_off_from_tarball

FIXTURES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures")


def signed_areas(uv):
    """Per face, from its three corner UVs (m, 3, 2)."""
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def unwrap_fixture(member, fixture):
    """The mesh from the tarball unwrapped with a fixture's seams (if any)
    and constraints: (triangles, constraints, result)."""
    verts, tris = read_off_from_tarball(member)
    with open(os.path.join(FIXTURES, fixture)) as f:
        case = json.load(f)
    seams = np.array(case.get("seams", []), dtype=np.int32).reshape(-1, 2)
    return tris, case["constraints"], cuv_native.unwrap(verts, tris, seams, case["constraints"])


def flip_free_uv(result, tris):
    """The result's UVs (m, 3, 2), checked finite with no face flipped or degenerate."""
    uv = result["uv"]
    assert np.isfinite(uv).all()
    areas = signed_areas(uv)
    assert (areas > 0).sum() == len(tris), "%d faces flipped or degenerate" % (areas <= 0).sum()
    return uv


def vertex_uvs(tris, uv, vertices):
    """The UV of each listed vertex (from any corner of it: a line stays off the seams)."""
    corner = {}
    for f, tri in enumerate(tris):
        for k, v in enumerate(tri):
            corner.setdefault(int(v), uv[f, k])
    return np.array([corner[v] for v in vertices])


def line_residual(points):
    """Largest distance from the best-fit line, over the chain's length."""
    centred = points - points.mean(axis=0)
    direction = np.linalg.svd(centred, full_matrices=False)[2][0]
    normal = np.array([-direction[1], direction[0]])
    length = np.linalg.norm(points[-1] - points[0])
    return np.abs(centred @ normal).max() / length


def circle_residual(points):
    """Largest distance from the best-fit circle (algebraic fit), over its radius."""
    A = np.column_stack([2 * points, np.ones(len(points))])
    b = (points ** 2).sum(axis=1)
    cx, cy, c = np.linalg.lstsq(A, b, rcond=None)[0]
    centre = np.array([cx, cy])
    radius = np.sqrt(c + centre @ centre)
    return np.abs(np.linalg.norm(points - centre, axis=1) - radius).max() / radius


def test_man_with_a_line_over_the_foot_is_flip_free():
    tris, constraints, result = unwrap_fixture("data/meshes/man.off", "man_foot_line.json")
    uv = flip_free_uv(result, tris)
    assert result["islands"][0]["stage"] == "local untangle"  # not the whole-island stage
    line = constraints[0]["vertices"]
    assert line_residual(vertex_uvs(tris, uv, line)) < 1e-9


def test_man_cut_open_without_constraints_is_flip_free():
    """The same seams, no constraint: step 2 and re-weighting leave about
    2000 faces flipped in two large clusters. One of their patches stops
    with its last 52 short faces spread over more than half of it; it goes
    on until at most 4 are short and finishes those on a sub-patch
    (untangle_patch, local_repair.cpp)."""
    verts, tris = read_off_from_tarball("data/meshes/man.off")
    with open(os.path.join(FIXTURES, "man_foot_line.json")) as f:
        case = json.load(f)
    seams = np.array(case["seams"], dtype=np.int32)
    result = cuv_native.unwrap(verts, tris, seams, [])
    flip_free_uv(result, tris)
    assert result["islands"][0]["stage"] == "local untangle"  # not the whole-island stage


def test_man_with_the_benchmark_constraints_stopped_at_8_iterations_is_flip_free():
    """Re-weighting reaches its limit of 8 with 11 scale multipliers <= 0.
    The local repair starts only from positive scales; before solves past
    the limit righted them (on those multipliers' weights alone,
    injectivity.h), the whole-island stage took over and left 2777 faces
    flipped."""
    verts, tris = read_off_from_tarball("data/meshes/man.off")
    with open(os.path.join(FIXTURES, "man_foot_line.json")) as f:
        seams = np.array(json.load(f)["seams"], dtype=np.int32)
    with open(os.path.join(FIXTURES, "man_benchmark_constraints.json")) as f:
        constraints = json.load(f)["constraints"]
    result = cuv_native.unwrap(verts, tris, seams, constraints, {"max_iterations": 8})
    uv = flip_free_uv(result, tris)
    assert result["islands"][0]["stage"] == "local untangle"
    for k, c in enumerate(constraints):
        points = vertex_uvs(tris, uv, c["vertices"])
        residual = line_residual(points) if c["type"] == "line" else circle_residual(points)
        assert residual < 1e-9, "constraint %d (%s): residual %g" % (k, c["type"], residual)


def test_cylinder_with_the_benchmark_constraints_and_two_pins_keeps_them_all():
    """The first solve leaves 237 faces flipped. One patch of the repair keeps
    every row of circle 26 and changes its scale; a later, grown patch keeps
    some of them and holds the scale. At the scale the repair began with,
    it moved its part of the circle back to the old size, and the circle
    came out 0.063 of its radius off."""
    tris, constraints, result = unwrap_fixture(
        "data/meshes/cylinder_locally_refined.off", "cylinder_benchmark_constraints_pinned.json")
    uv = flip_free_uv(result, tris)
    for k, c in enumerate(constraints):
        if c["type"] == "pin":
            residual = np.linalg.norm(vertex_uvs(tris, uv, [c["vertex"]])[0] - c["uv"])
        else:
            points = vertex_uvs(tris, uv, c["vertices"])
            residual = line_residual(points) if c["type"] == "line" else circle_residual(points)
        assert residual < 1e-9, "constraint %d (%s): residual %g" % (k, c["type"], residual)


def test_mannequin_with_three_lines_from_a_vertex_at_30_and_120_degrees_is_flip_free():
    """Three straight lines leave a saddle vertex, and the first two meet at
    30 degrees where the surface has 67. Re-weighting leaves 782 faces
    flipped and the local repair cannot mend them; the whole-island
    untangling can, but its count of inverted faces rises from 376 to 1075
    before it falls to none at step 119: stopped 40 steps after its last
    fewest, it left them all flipped."""
    tris, constraints, result = unwrap_fixture(
        "data/meshes/mannequin-devil.off", "mannequin_star_of_three_lines.json")
    uv = flip_free_uv(result, tris)
    for k, c in enumerate(constraints):
        if c["type"] == "line":
            residual = line_residual(vertex_uvs(tris, uv, c["vertices"]))
            assert residual < 1e-9, "line %d: residual %g" % (k, residual)
        else:
            (a, b), (p, q) = c["edges"]
            d1, d2 = np.diff(vertex_uvs(tris, uv, [a, b, p, q]).reshape(2, 2, 2), axis=1)[:, 0]
            turn = np.degrees(np.arctan2(d1[0] * d2[1] - d1[1] * d2[0], d1 @ d2)) % 360
            assert abs(turn - c["degrees"]) < 1e-6, "angle %d: %g degrees" % (k, turn)


def test_bear_bis_with_every_benchmark_line_along_u_keeps_the_fewest_flips():
    """The benchmark's 20 lines all held along u (and its 20 circles): no
    attempt comes out flip-free. Re-weighting leaves 2173 faces flipped, the
    whole-island untangling 3, and its map is kept, its constraints held."""
    tris, constraints, result = unwrap_fixture("data/meshes/bear_bis.off", "bear_bis_benchmark_lines_along_u.json")
    uv = result["uv"]
    assert np.isfinite(uv).all()
    flipped = int((signed_areas(uv) <= 0).sum())
    assert 0 < flipped <= 10, "%d faces flipped" % flipped
    for k, c in enumerate(constraints):
        points = vertex_uvs(tris, uv, c["vertices"])
        if c["type"] == "line":
            assert line_residual(points) < 1e-9, "line %d" % k
            assert np.ptp(points[:, 1]) < 1e-9 * np.ptp(points[:, 0]), "line %d is not along u" % k
        else:
            assert circle_residual(points) < 1e-9, "circle %d" % k

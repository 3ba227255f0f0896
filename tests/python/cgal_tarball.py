"""Triangle meshes of Debian's libcgal-demo (scripts/setup.sh installs it),
read straight from its tarball; shared by the module tests and the Blender
tests (no cuv_native, no bpy here)."""

import os
import tarfile

import numpy as np
import pytest

TARBALL = "/usr/share/doc/libcgal-dev/data.tar.gz"


def read_off_from_tarball(member: str):
    """(vertices (n, 3) float64, triangles (m, 3) int32) of a triangle mesh in
    the tarball; skips the test where the tarball is missing."""
    if not os.path.exists(TARBALL):
        pytest.skip(TARBALL + " is missing: scripts/setup.sh installs libcgal-demo")
    with tarfile.open(TARBALL) as tar:
        words = tar.extractfile(member).read().decode().split()
    assert words[0] == "OFF"
    n_vertices, n_faces = int(words[1]), int(words[2])
    at = 4
    verts = np.array(words[at : at + 3 * n_vertices], dtype=np.float64).reshape(-1, 3)
    at += 3 * n_vertices
    faces = np.array(words[at : at + 4 * n_faces], dtype=np.int64).reshape(-1, 4)
    assert (faces[:, 0] == 3).all(), "a triangle mesh"
    return verts, faces[:, 1:].astype(np.int32)

# SPDX-License-Identifier: GPL-2.0-or-later
"""batch.py in its own processes: one file, several files in parallel, failures."""

from __future__ import annotations

import json
import os

import bpy
import numpy as np
import pytest
from helpers import (
    BATCH,
    FIXTURES,
    line_residual,
    loop_uvs,
    mesh_arrays,
    run,
    script_command,
    uv_signed_areas,
    vertex_uvs,
)
from test_constraints import SHEET_COLUMN, SHEET_ROW, TOLERANCE

pytestmark = pytest.mark.usefixtures("solver")


def fixture(name):
    return os.path.join(FIXTURES, name)


def test_batch_one_file_every_tagged_object(tmp_path):
    output, report = tmp_path / "out.blend", tmp_path / "report.json"
    done = run(
        script_command(
            BATCH, fixture("two_objects.blend"), ["--output", str(output), "--report", str(report)]
        )
    )
    assert done.returncode == 0, done.stdout + done.stderr
    data = json.loads(report.read_text())
    assert data["ok"] and [o["object"] for o in data["objects"]] == ["Sheet", "Washer"]
    for entry in data["objects"]:
        assert entry["ok"] and entry["flipped_faces"] == [] and entry["faces"] == 192
        assert [c["satisfied"] for c in entry["constraints"]] == [True, True]
        assert all(c["residual"] < 1e-9 for c in entry["constraints"])
    assert "batch: " in done.stdout and "Washer: ok" in done.stdout

    bpy.ops.wm.open_mainfile(filepath=str(output), load_ui=False)
    ob = bpy.data.objects["Sheet"]
    arrays, uv = mesh_arrays(ob.data), loop_uvs(ob.data)
    assert (uv_signed_areas(arrays, uv) > 0).all()
    for chain in (SHEET_ROW, SHEET_COLUMN):
        assert line_residual(vertex_uvs(arrays, uv, chain)) < TOLERANCE
    assert uv.min() >= 0.0 and uv.max() <= 1.0


def test_batch_named_object_that_fails_exits_non_zero_and_saves_nothing(tmp_path):
    output, report = tmp_path / "out.blend", tmp_path / "report.json"
    done = run(
        script_command(
            BATCH,
            fixture("closed_cube.blend"),
            ["--objects", "Cube", "Nope", "--output", str(output), "--report", str(report)],
        )
    )
    assert done.returncode != 0
    data = json.loads(report.read_text())
    assert not data["ok"]
    errors = {o["object"]: o["error"] for o in data["objects"]}
    assert "no boundary" in errors["Cube"] and errors["Nope"] == "Nope: no such mesh object"
    assert not output.exists()


def test_batch_several_files_in_parallel(tmp_path):
    # A tagged closed cube: found by the tag scan, then refused by the solver.
    bpy.ops.wm.open_mainfile(filepath=fixture("closed_cube.blend"), load_ui=False)
    bpy.data.objects["Cube"].data.edges[0].use_edge_sharp = True
    bad = str(tmp_path / "bad_cube.blend")
    bpy.ops.wm.save_as_mainfile(filepath=bad, copy=True)

    out_dir = tmp_path / "out"
    inputs = [fixture("sharp_open.blend"), fixture("sharp_hole.blend"), bad]
    done = run(script_command(BATCH, None, ["--input", *inputs, "--output-dir", str(out_dir)]))
    assert done.returncode != 0, done.stdout + done.stderr
    assert "2 of 3 files unwrapped" in done.stdout
    for stem in ("sharp_open", "sharp_hole"):
        data = json.loads((out_dir / f"{stem}.json").read_text())
        assert data["ok"] and all(o["ok"] for o in data["objects"])
        assert (out_dir / f"{stem}.blend").is_file()
    data = json.loads((out_dir / "bad_cube.json").read_text())
    assert not data["ok"] and "no boundary" in data["objects"][0]["error"]
    assert not (out_dir / "bad_cube.blend").exists()

    bpy.ops.wm.open_mainfile(filepath=str(out_dir / "sharp_hole.blend"), load_ui=False)
    mesh = bpy.data.objects["Washer"].data
    assert np.isfinite(loop_uvs(mesh)).all()

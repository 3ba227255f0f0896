# SPDX-License-Identifier: GPL-2.0-or-later
"""Interactive unwraps: the solve on a worker thread, Esc cancels it (the
mesh and every UV layer byte-identical), and the memory limit.

Background Blender has no window, so the modal handler is driven with
stand-in events; the worker thread, the native solve and its cancel flag
are the real ones.
"""

from __future__ import annotations

import re
import time

import bpy
import numpy as np
import pytest
from helpers import (
    RecordingOperator,
    edit_faces,
    loop_uvs,
    mesh_arrays,
    object_mode,
    uv_signed_areas,
)
from test_catalogue import mesh_state

pytestmark = pytest.mark.usefixtures("solver")


class FakeEvent:
    def __init__(self, type: str, value: str = "NOTHING"):
        self.type, self.value = type, value


def grid_object(subdivisions: int) -> bpy.types.Object:
    object_mode()
    for other in list(bpy.data.objects):
        bpy.data.objects.remove(other)
    bpy.ops.mesh.primitive_grid_add(
        x_subdivisions=subdivisions, y_subdivisions=subdivisions, size=2
    )
    ob = bpy.context.active_object
    co = np.empty(3 * len(ob.data.vertices))
    ob.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    co[:, 2] = 0.2 * np.sin(3 * co[:, 0]) * np.cos(2 * co[:, 1])
    ob.data.vertices.foreach_set("co", co.ravel())
    ob.data.uv_layers.new(name="Second")
    return ob


def start_job(op):
    from constrained_uv import solve
    from constrained_uv.operators import UV_OT_constrained_unwrap

    job = solve.EditModeJob(bpy.context, UV_OT_constrained_unwrap.settings(op))
    assert not job.failed, job.plan.outcome.error
    job.start()
    op._job, op._timer = job, None
    return job


def test_esc_cancels_a_running_solve_and_leaves_the_mesh_alone():
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = grid_object(400)  # 160k quads: seconds of solving
    object_mode()
    before = mesh_state(ob.data)
    edit_faces(ob)
    op = RecordingOperator()
    job = start_job(op)
    time.sleep(0.3)
    assert job.running, "the solve ended before it could be cancelled"
    # Other events wait while the solve runs.
    assert UV_OT_constrained_unwrap.modal(op, bpy.context, FakeEvent("A", "PRESS")) == {
        "RUNNING_MODAL"
    }
    start = time.perf_counter()
    result = UV_OT_constrained_unwrap.modal(op, bpy.context, FakeEvent("ESC", "PRESS"))
    took = time.perf_counter() - start
    assert result == {"CANCELLED"}
    assert not job.running
    assert took < 10.0, took
    assert [message for _, message in op.reports] == [
        "Cancelled: the mesh and its UVs are unchanged"
    ]
    assert bpy.context.mode == "EDIT_MESH"
    object_mode()
    assert mesh_state(ob.data) == before


def test_the_modal_solve_finishes_on_a_timer_event():
    from constrained_uv.operators import UV_OT_constrained_unwrap

    ob = grid_object(12)
    edit_faces(ob)
    op = RecordingOperator()
    job = start_job(op)
    result = {"RUNNING_MODAL"}
    deadline = time.perf_counter() + 60
    while result == {"RUNNING_MODAL"} and time.perf_counter() < deadline:
        time.sleep(0.05)
        result = UV_OT_constrained_unwrap.modal(op, bpy.context, FakeEvent("TIMER"))
    assert result == {"FINISHED"}, op.reports
    assert not job.running
    assert re.match(r"Unwrapped \d+ faces in 1 islands, 0 flipped", op.reports[-1][1]), op.reports
    object_mode()
    arrays = mesh_arrays(ob.data)
    uv = loop_uvs(ob.data)
    assert (uv_signed_areas(arrays, uv) > 0).all()


def test_invoke_in_background_is_the_synchronous_execute():
    ob = grid_object(6)
    edit_faces(ob)
    assert bpy.ops.uv.constrained_unwrap("INVOKE_DEFAULT") == {"FINISHED"}
    object_mode()
    assert np.isfinite(loop_uvs(ob.data)).all()


def test_a_cancel_token_set_before_the_solve_writes_nothing():
    from constrained_uv import native, solve

    ob = grid_object(10)
    object_mode()
    before = mesh_state(ob.data)
    token = native.load().CancelToken()
    token.set()
    outcome = solve.unwrap_meshes([ob], solve.Settings(only_selected=False), cancel=token)
    assert outcome.cancelled and outcome.error == "Cancelled"
    assert mesh_state(ob.data) == before


def test_memory_limit_refuses_with_a_message_and_leaves_the_uvs():
    ob = grid_object(100)
    object_mode()
    before = mesh_state(ob.data)
    edit_faces(ob)
    with pytest.raises(RuntimeError, match=r"needs about .* over the 1\.0 MB memory limit: raise"):
        bpy.ops.uv.constrained_unwrap(memory_limit_gb=0.001)
    object_mode()
    assert mesh_state(ob.data) == before
    edit_faces(ob)
    assert bpy.ops.uv.constrained_unwrap(memory_limit_gb=0.0) == {"FINISHED"}


def test_the_default_memory_limit_is_three_quarters_of_the_ram():
    from constrained_uv import solve

    ram = solve.physical_memory_bytes()
    assert ram > 0
    assert abs(solve.default_memory_limit_gb() - 0.75 * ram / 1e9) <= 0.05
    default = bpy.ops.uv.constrained_unwrap.get_rna_type().properties["memory_limit_gb"].default
    assert abs(default - solve.default_memory_limit_gb()) < 1e-6
    assert solve.Settings().memory_limit_gb == solve.default_memory_limit_gb()
    assert solve.solver_options(solve.Settings(memory_limit_gb=2.0))["memory_limit_mb"] == 2000.0
    assert "memory_limit_mb" not in solve.solver_options(solve.Settings(memory_limit_gb=0.0))

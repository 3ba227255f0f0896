# SPDX-License-Identifier: GPL-2.0-or-later
"""scripts/package.sh's zip installs into a clean Blender user folder and runs.

Blender 3.4 installs it as a legacy add-on (Preferences > Add-ons > Install,
``preferences.addon_install``); Blender 4.2+ as an extension (Get Extensions >
Install from Disk, ``extensions.package_install_files``). Both in a fresh
process whose user folders are empty temporary directories, so neither the
checkout nor an installed copy can be what runs. The native libraries must
come from the add-on's own folder, as on a machine without the -dev packages.
"""

from __future__ import annotations

import os
import zipfile

import pytest
from helpers import FIXTURES, ROOT, code_command, run

pytestmark = pytest.mark.usefixtures("solver")

INSTALL_CODE = """
import os, sys
import addon_utils, bpy
zip_path, fixture, user = {zip_path!r}, {fixture!r}, {user!r}
if bpy.app.version >= (4, 2, 0):
    result = bpy.ops.extensions.package_install_files(
        filepath=zip_path, repo="user_default", enable_on_install=True)
    name = "bl_ext.user_default.constrained_uv"
else:
    result = bpy.ops.preferences.addon_install(filepath=zip_path)
    def fail(error):
        raise error
    addon_utils.enable("constrained_uv", default_set=True, handle_error=fail)
    name = "constrained_uv"
assert result == {{"FINISHED"}}, result
module = sys.modules[name]
assert module.__file__.startswith(user), module.__file__
bpy.ops.wm.open_mainfile(filepath=fixture, load_ui=False)
ob = bpy.data.objects["Sheet"]
bpy.context.view_layer.objects.active = ob
ob.select_set(True)
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
assert bpy.ops.uv.constrained_unwrap() == {{"FINISHED"}}
mapped = sorted({{line.split()[-1] for line in open("/proc/self/maps") if "/" in line}})
for path in mapped:
    if any(key in os.path.basename(path) for key in ("cholmod", "spqr", "OpenMesh", "cuv_native")):
        assert path.startswith(user), path
        print("MAPPED", path)
print("INSTALLED-OK", module.__file__)
"""


def test_zip_installs_into_a_clean_user_folder_and_unwraps(tmp_path):
    done = run(["bash", os.path.join(ROOT, "scripts", "package.sh"), str(tmp_path / "dist")])
    assert done.returncode == 0, done.stderr
    zip_path = done.stdout.strip().splitlines()[-1]
    assert os.path.basename(zip_path).startswith("constrained_uv-0.2.0-linux-x86_64")
    with zipfile.ZipFile(zip_path) as archive:
        names = set(archive.namelist())
    for required in (
        "constrained_uv/__init__.py",
        "constrained_uv/blender_manifest.toml",
        "constrained_uv/libs/load_order.txt",
        "constrained_uv/libs/libcholmod.so.3",
    ):
        assert required in names, required
    assert any(n.startswith("constrained_uv/cuv_native") for n in names)

    user = tmp_path / "user"
    env = dict(os.environ)
    for variable, folder in (
        ("BLENDER_USER_SCRIPTS", "scripts"),
        ("BLENDER_USER_CONFIG", "config"),
        ("BLENDER_USER_EXTENSIONS", "extensions"),
    ):
        (user / folder).mkdir(parents=True)
        env[variable] = str(user / folder)
    env.pop("PYTHONPATH", None)
    code = INSTALL_CODE.format(
        zip_path=zip_path, fixture=os.path.join(FIXTURES, "sharp_open.blend"), user=str(user)
    )
    done = run(code_command(code), env=env, cwd=str(tmp_path))
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert "INSTALLED-OK" in done.stdout
    mapped = [line for line in done.stdout.splitlines() if line.startswith("MAPPED")]
    assert any("libs/libcholmod" in line for line in mapped), mapped
    assert any("cuv_native" in line for line in mapped), mapped

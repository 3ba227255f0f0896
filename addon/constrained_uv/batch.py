# SPDX-License-Identifier: GPL-2.0-or-later
"""Headless batch unwrapping.

One file (the one Blender opened)::

    blender -b FILE.blend --python-exit-code 1 -P addon/constrained_uv/batch.py -- \\
        [--objects NAME ...] [--output OUT.blend] [--report R.json] [options]

Several files, in parallel processes (one Blender per file)::

    blender -b --python-exit-code 1 -P addon/constrained_uv/batch.py -- \\
        --input A.blend B.blend --output-dir DIR [--jobs N] [options]

writes ``DIR/A.blend`` and ``DIR/A.json`` for each input. With the ``bpy``
module instead of Blender, run ``python3 addon/constrained_uv/batch.py
--input ...`` (the options are the same; a single input is done in-process).

Every tagged mesh object is unwrapped (seams, sharp edges, marked
constraints, face groups, pins or angles), or the objects named with
``--objects``; each gets all its visible faces unwrapped and packed into its
own UV square, as the operator does with its default options. The JSON
report has one entry per object (faces, islands, flipped faces, each
constraint's residual, the error if it failed). The exit code is non-zero
when any object or file failed; the output .blend is written only when every
object succeeded (``--output`` defaults to saving nothing).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))


def parse_args(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        prog="batch.py", description="Unwrap the tagged mesh objects of .blend files."
    )
    parser.add_argument("--input", nargs="+", metavar="FILE", help="files to unwrap (in parallel)")
    parser.add_argument("--output-dir", metavar="DIR", help="where --input results go")
    parser.add_argument("--jobs", type=int, default=0, help="parallel processes (0: one per core)")
    parser.add_argument("--objects", nargs="+", metavar="NAME", help="only these objects")
    parser.add_argument("--output", metavar="OUT.blend", help="save the unwrapped file here")
    parser.add_argument("--report", metavar="R.json", help="write the JSON report here")
    parser.add_argument("--uv-map", default="", help="UV map to write (default: the active one)")
    parser.add_argument("--margin", type=float, default=0.001, help="space between islands")
    parser.add_argument("--no-pack", action="store_true", help="do not run Blender's packer")
    parser.add_argument("--max-iterations", type=int, default=40, help="re-weighting iterations")
    parser.add_argument("--align-to-axes", action="store_true", help="lines along U or V")
    parser.add_argument(
        "--sharp-edges",
        choices=("AUTO", "SHAPE", "IGNORE"),
        default="AUTO",
        help="what sharp-edge chains become",
    )
    args = parser.parse_args(argv)
    if args.input and not args.output_dir and len(args.input) > 1:
        parser.error("--input with several files needs --output-dir")
    return args


def script_argv() -> list[str]:
    """The arguments meant for this script: after "--" in Blender, else argv[1:]."""
    if "--" in sys.argv:
        return sys.argv[sys.argv.index("--") + 1 :]
    if os.path.basename(sys.argv[0]) == os.path.basename(__file__):
        return sys.argv[1:]
    return []


# --- one file, in this process -------------------------------------------------------


def _enable_addon():
    """The add-on this script belongs to, registered (once)."""
    import bpy

    package = os.path.basename(HERE)
    sys.path.insert(0, os.path.dirname(HERE))
    import importlib

    addon = importlib.import_module(package)
    if not hasattr(bpy.types, "UV_OT_constrained_unwrap"):
        addon.register()
    return addon


def _tagged(mesh_data, ob) -> bool:
    """The mesh carries something the unwrap turns into islands or constraints."""
    snapshot = mesh_data.read_mesh(ob, only_selected=False)
    return bool(
        snapshot.edge_seam.any()
        or snapshot.edge_sharp.any()
        or (snapshot.edge_constraint != 0).any()
        or (snapshot.face_region != 0).any()
        or snapshot.face_groups
        or snapshot.loop_pin.any()
        or snapshot.angles
    )


def _settings(solve, args):
    return solve.Settings(
        max_iterations=args.max_iterations,
        pack_islands=not args.no_pack,
        margin=args.margin,
        only_selected=False,
        uv_map=args.uv_map,
        sharp_edges=args.sharp_edges,
        align_to_axes=args.align_to_axes,
    )


def _object_report(ob, outcome, seconds: float) -> dict:
    entry = {"object": ob.name, "ok": outcome.ok, "seconds": round(seconds, 4)}
    if not outcome.ok:
        entry["error"] = outcome.error
        return entry
    result = outcome.objects[0] if outcome.objects else None
    if result is None:
        entry.update(ok=False, error=f"{ob.name}: no faces")
        return entry
    entry.update(
        faces=result.faces,
        islands=result.islands,
        uv_layer=result.uv_layer,
        flipped_faces=[int(f) for f in result.flipped_faces],
        constraints=[
            {"name": c.name, "type": c.type, "residual": c.residual, "satisfied": c.satisfied}
            for c in result.constraints
        ],
        notes=list(outcome.notes),
    )
    return entry


def unwrap_open_file(args) -> dict:
    """Unwrap the chosen objects of the open file; returns the report dict."""
    import bpy

    addon = _enable_addon()
    mesh_data, solve = addon.mesh_data, addon.solve
    context = bpy.context
    if context.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    meshes = [ob for ob in context.view_layer.objects if ob.type == "MESH"]
    report = {"file": bpy.data.filepath, "objects": [], "ok": True}
    if args.objects:
        by_name = {ob.name: ob for ob in meshes}
        missing = [name for name in args.objects if name not in by_name]
        for name in missing:
            report["objects"].append(
                {"object": name, "ok": False, "error": f"{name}: no such mesh object"}
            )
        chosen = [by_name[name] for name in args.objects if name in by_name]
    else:
        chosen = [ob for ob in meshes if _tagged(mesh_data, ob)]

    settings = _settings(solve, args)
    done_meshes = set()
    for ob in chosen:
        if ob.data in done_meshes:
            continue  # a shared mesh is unwrapped once
        done_meshes.add(ob.data)
        start = time.perf_counter()
        for other in context.view_layer.objects:
            other.select_set(other == ob)
        context.view_layer.objects.active = ob
        try:
            bpy.ops.object.mode_set(mode="EDIT")
            bpy.ops.mesh.reveal(select=False)
            bpy.ops.mesh.select_all(action="SELECT")
            outcome = solve.unwrap_edit_mode(context, settings)
        except Exception as error:  # one bad object must not stop the batch
            outcome = solve.Outcome(error=f"{ob.name}: {type(error).__name__}: {error}")
        finally:
            if context.mode != "OBJECT":
                bpy.ops.object.mode_set(mode="OBJECT")
        report["objects"].append(_object_report(ob, outcome, time.perf_counter() - start))

    report["ok"] = all(entry["ok"] for entry in report["objects"])
    if not report["objects"]:
        report["note"] = "no tagged mesh object"
    if args.output and report["ok"]:
        output = os.path.abspath(args.output)
        os.makedirs(os.path.dirname(output), exist_ok=True)
        bpy.context.preferences.filepaths.save_version = 0
        bpy.ops.wm.save_as_mainfile(filepath=output, copy=True)
        report["output"] = os.path.abspath(args.output)
    return report


def _write_json(path: str, data: dict) -> None:
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    temporary = f"{path}.tmp"
    with open(temporary, "w", encoding="utf-8") as handle:
        json.dump(data, handle, indent=2)
        handle.write("\n")
    os.replace(temporary, path)


def run_open_file(args) -> int:
    report = unwrap_open_file(args)
    if args.report:
        _write_json(args.report, report)
    for entry in report["objects"]:
        status = "ok" if entry["ok"] else "FAILED"
        detail = entry.get("error") or (
            f"{entry['faces']} faces, {entry['islands']} islands, "
            f"{len(entry['flipped_faces'])} flipped, "
            f"{sum(c['satisfied'] for c in entry['constraints'])}/{len(entry['constraints'])} constraints met"
        )
        print(f"batch: {report['file']}: {entry['object']}: {status}: {detail}")
    return 0 if report["ok"] else 1


# --- several files, one process each ----------------------------------------------------


def _child_command(path: str, args, output: str, report: str) -> list[str]:
    import bpy

    options = ["--output", output, "--report", report]
    if args.objects:
        options += ["--objects", *args.objects]
    options += ["--uv-map", args.uv_map, "--margin", str(args.margin)]
    options += ["--max-iterations", str(args.max_iterations), "--sharp-edges", args.sharp_edges]
    if args.no_pack:
        options.append("--no-pack")
    if args.align_to_axes:
        options.append("--align-to-axes")
    if bpy.app.binary_path:  # inside Blender: another Blender on the file
        return [
            bpy.app.binary_path,
            "-b",
            "--factory-startup",
            path,
            "--python-exit-code",
            "1",
            "-P",
            os.path.abspath(__file__),
            "--",
            *options,
        ]
    # The bpy module: another Python with this script on the file.
    return [sys.executable, os.path.abspath(__file__), "--input", path, *options]


def run_many(args) -> int:
    out_dir = os.path.abspath(args.output_dir)
    os.makedirs(out_dir, exist_ok=True)
    jobs = args.jobs or os.cpu_count() or 1

    def one(path: str) -> tuple[str, int, str]:
        stem = os.path.splitext(os.path.basename(path))[0]
        output = os.path.join(out_dir, f"{stem}.blend")
        report = os.path.join(out_dir, f"{stem}.json")
        if not os.path.isfile(path):
            _write_json(report, {"file": path, "ok": False, "objects": [], "error": "no such file"})
            return path, 1, "no such file"
        completed = subprocess.run(
            _child_command(os.path.abspath(path), args, output, report),
            capture_output=True,
            text=True,
            check=False,
        )
        lines = [line for line in completed.stdout.splitlines() if line.startswith("batch: ")]
        if completed.returncode != 0 and not os.path.isfile(report):
            tail = (completed.stderr or completed.stdout).strip().splitlines()[-3:]
            _write_json(
                report, {"file": path, "ok": False, "objects": [], "error": " | ".join(tail)}
            )
        return path, completed.returncode, "\n".join(lines)

    with ThreadPoolExecutor(max_workers=max(1, min(jobs, len(args.input)))) as pool:
        results = list(pool.map(one, args.input))
    failed = 0
    for path, code, lines in results:
        if lines:
            print(lines)
        if code != 0:
            failed += 1
            print(f"batch: {path}: FAILED (exit {code})")
    print(f"batch: {len(results) - failed} of {len(results)} files unwrapped into {out_dir}")
    return 1 if failed else 0


def main(argv: list[str]) -> int:
    args = parse_args(argv)
    import bpy

    if args.input and (len(args.input) > 1 or args.output_dir):
        return run_many(args)
    if args.input:  # one file named: open it here (the bpy module's way in)
        bpy.ops.wm.open_mainfile(filepath=os.path.abspath(args.input[0]), load_ui=False)
    elif not bpy.data.filepath:
        print("batch: no file: give one to Blender (blender -b FILE.blend -P ...) or use --input")
        return 2
    return run_open_file(args)


if __name__ == "__main__":
    sys.exit(main(script_argv()))

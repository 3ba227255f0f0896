"""The hard-surface habit, swept: CGAL's meshes as a hard-surface artist
brings them to the add-on, timed beside Blender's Conformal on the same
seams, in one Blender process.

For each mesh and habit:
  smart_sharp       seams from Smart UV Project (66 degrees), then the edges
                    sharper than 30 degrees marked sharp (lines and circles);
  smart_sharpseam   the same, those edges also marked as seams;
  sharp_sharpseam   the sharp edges marked sharp and as seams, nothing else;
and, with --axes, each also with the lines along U / V (align_to_axes).
Then `uv.constrained_unwrap` (what it reports, its seconds and the UVs'
flipped faces as stored; the first call, which loads cuv_native, untimed)
and `uv.unwrap(method='CONFORMAL')` on the same seams. Prints a row per run and the sums per habit; --out writes them as
JSON (tests/bench/RESULTS.md quotes such runs). From the operator's warnings
each row also counts what gave way: "left free", the sharp chains left free
(an island's N chains count N, any other chain 1), and "off U/V", the lines
that came off the axes.

  blender -b --factory-startup -P tests/bench/hard_surface.py -- [--axes]
      [--meshes lion,femur] [--habits smart_sharp] [--out FILE.json]
"""
import argparse
import json
import math
import os
import sys
import time

import bmesh
import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(HERE)), "addon"))

import addon_utils  # noqa: E402
import re  # noqa: E402

import blender_side  # noqa: E402
from cgal_meshes import BENCH, extract, read_off  # noqa: E402

# CGAL meshes with sharp features (and a few organic ones for contrast).
MESHES = ("ALSTOM_TEST4,P,anchor,anchor_dense,b9_mesh,beam,blade,boeing,bunny00,cheese,couplingdown,"
          "cross,cube-meshed,dragknob,elephant,fandisk,fandisk_large,femur,helmet,itemb,joint,knot1,"
          "lion,mask_cone,mech-holes-shark,oblong,part,pinion,pipe,prim,rotor,spool,three_peaks,turbine,u")
HABITS = ("smart_sharp", "smart_sharpseam", "sharp_sharpseam")
SHARP_DEGREES = 30
SMART_UV_DEGREES = 66


def seams_from_uv_islands(ob):
    """The seams of Smart UV Project's islands: every edge whose two faces'
    UVs part (`uv.seams_from_islands` is CANCELLED headless in 3.4)."""
    bm = bmesh.from_edit_mesh(ob.data)
    uv = bm.loops.layers.uv.active
    for e in bm.edges:
        if len(e.link_loops) != 2:
            continue
        a, b = e.link_loops  # a runs v0 -> v1, b the other way
        if (a[uv].uv - b.link_loop_next[uv].uv).length > 1e-6 or (a.link_loop_next[uv].uv - b[uv].uv).length > 1e-6:
            e.seam = True
    bmesh.update_edit_mesh(ob.data)


def prepare(name, habit):
    """The mesh as an object in Edit Mode, all faces selected, tagged for `habit`."""
    V, F = read_off(os.path.join(BENCH, "meshes", name + ".off"))
    if bpy.context.object is not None and bpy.context.object.mode != "OBJECT":
        bpy.ops.object.mode_set(mode="OBJECT")
    for ob in list(bpy.data.objects):
        bpy.data.objects.remove(ob)
    ob = blender_side.build_object(name, V, F)
    blender_side.enter_edit(ob)
    if habit.startswith("smart"):
        bpy.ops.uv.smart_project(angle_limit=math.radians(SMART_UV_DEGREES), island_margin=0.0)
        seams_from_uv_islands(ob)
    bpy.ops.mesh.select_all(action="DESELECT")
    bpy.ops.mesh.select_mode(type="EDGE")
    bpy.ops.mesh.edges_select_sharp(sharpness=math.radians(SHARP_DEGREES))
    bpy.ops.mesh.mark_sharp()
    if habit.endswith("sharpseam"):
        bpy.ops.mesh.mark_seam()
    bpy.ops.mesh.select_mode(type="FACE")
    bpy.ops.mesh.select_all(action="SELECT")
    return ob, len(F)


def stored_flips(ob):
    """The stored UVs' flipped faces (``blender_side.quality``)."""
    bpy.ops.object.mode_set(mode="OBJECT")
    flipped = blender_side.quality(ob)["flipped"]
    blender_side.enter_edit(ob)
    return flipped


def gave_way(notes):
    """(sharp chains left free, lines off U / V) that the warnings name."""
    free = off = 0
    for note in notes:
        lines = re.search(r"left the (\d+) line\(s\)", note)
        chains = re.search(r"left the (\d+) sharp chain\(s\)", note)
        if lines:
            off += int(lines.group(1))
        elif chains:
            free += int(chains.group(1))
        elif "left" in note and " free" in note:
            free += 1
    return free, off


OUTCOMES = []  # each operator call's outcome (watch_outcomes)


def watch_outcomes():
    """Keep each outcome the operator reports (its notes and counts)."""
    from constrained_uv import operators

    report = operators.UV_OT_constrained_unwrap.report_outcome

    def watched(self, outcome):
        OUTCOMES.append(outcome)
        return report(self, outcome)

    operators.UV_OT_constrained_unwrap.report_outcome = watched


def run(name, habit, axes):
    ob, faces = prepare(name, habit)
    row = {"mesh": name, "habit": habit + ("_axes" if axes else ""), "faces": faces}
    start = time.perf_counter()
    OUTCOMES.clear()
    try:
        row["report"] = sorted(bpy.ops.uv.constrained_unwrap(align_to_axes=axes))
    except RuntimeError as error:  # the operator's error report
        row["error"] = str(error).strip()[:300]
    row["seconds"] = time.perf_counter() - start
    if OUTCOMES:
        row["left_free"], row["off_axes"] = gave_way(OUTCOMES[-1].notes)
        row["constraints"] = OUTCOMES[-1].constraint_count
    row["flipped"] = stored_flips(ob)
    start = time.perf_counter()
    bpy.ops.uv.unwrap(method="CONFORMAL", margin=0.001)
    row["conformal_seconds"] = time.perf_counter() - start
    return row


def main(argv):
    ap = argparse.ArgumentParser(prog="hard_surface.py")
    ap.add_argument("--meshes", default=MESHES)
    ap.add_argument("--habits", default=",".join(HABITS))
    ap.add_argument("--axes", action="store_true", help="the lines along U / V (align_to_axes)")
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    extract(os.path.join(BENCH, "meshes"))
    addon_utils.enable("constrained_uv", default_set=True, handle_error=lambda e: (_ for _ in ()).throw(e))
    watch_outcomes()
    habits, meshes = args.habits.split(","), args.meshes.split(",")
    run(meshes[0], habits[0], args.axes)  # untimed: the first call loads cuv_native
    rows = []
    print("| mesh | habit | faces | ours s | Conformal s | unwrapped | flipped stored | constraints | left free | off U/V |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for habit in habits:
        for name in meshes:
            row = run(name, habit, args.axes)
            rows.append(row)
            done = "no: " + row["error"][:80] if "error" in row else "yes"
            flipped = "-" if "error" in row else row["flipped"]  # (a refusal writes nothing)
            print(f"| {name} | {row['habit']} | {row['faces']} | {row['seconds']:.3f} | {row['conformal_seconds']:.3f} "
                  f"| {done} | {flipped} | {row.get('constraints', '-')} | {row.get('left_free', '-')} "
                  f"| {row.get('off_axes', '-')} |", flush=True)
    print("\n| habit | runs | unwrapped | flip-free | left free | off U/V | ours s | Conformal s | ours / Conformal |")
    print("|---|---|---|---|---|---|---|---|---|")
    for habit in dict.fromkeys(r["habit"] for r in rows):
        mine = [r for r in rows if r["habit"] == habit]
        ours, conformal = sum(r["seconds"] for r in mine), sum(r["conformal_seconds"] for r in mine)
        unwrapped = [r for r in mine if "error" not in r]
        free, off = (sum(r.get(k, 0) for r in mine) for k in ("left_free", "off_axes"))
        print(f"| {habit} | {len(mine)} | {len(unwrapped)} | {sum(r['flipped'] == 0 for r in unwrapped)} "
              f"| {free} | {off} | {ours:.1f} | {conformal:.1f} | {ours / conformal:.2f}x |")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else [])

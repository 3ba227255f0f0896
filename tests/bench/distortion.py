#!/usr/bin/env python3
"""Isometric distortion against Blender 5's own methods, Minimum Stretch included.

Runs tests/bench/blender_side.py under the pip `bpy` module (Blender 4.3+;
`python3` first on PATH is the pyenv interpreter that has it), one process
per mesh: Blender's Conformal, Angle Based and Minimum Stretch against
uv.constrained_unwrap plain and with minimize_distortion (every island
refined), unconstrained and with the mesh's constraint set of run.py
(build/bench/constrained/NAME.json: chains marked sharp). Prints a markdown
table: flipped faces, area-weighted isometric distortion ((s1-1)^2+(s2-1)^2,
UV area scaled to the 3D area; lower is better) and the operator's time
(median of --repeat), and writes it to build/bench/results/distortion.md.

usage: python3 tests/bench/distortion.py [--meshes a,b] [--repeat 1]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BENCH = os.path.join(ROOT, "build", "bench")
sys.path.insert(0, HERE)
import constraint_sets  # noqa: E402

MESHES = ["mushroom", "holes", "mech-holes-shark", "fandisk", "lion", "cylinder_locally_refined",
          "lion-head", "bear_bis", "mannequin-devil", "bear"]
METHODS = ["CONFORMAL", "ANGLE_BASED", "MINIMUM_STRETCH", "cuv", "cuv_min", "cuv_constrained",
           "cuv_constrained_min"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=",".join(MESHES))
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--cuv", default=os.path.join(ROOT, "build", "bin", "cuv"),
                    help="the CLI that writes missing constraint sets")
    args = ap.parse_args()
    out_dir = os.path.join(BENCH, "results")
    os.makedirs(out_dir, exist_ok=True)
    selected = {s["name"]: s for s in json.load(open(os.path.join(BENCH, "selected.json")))}
    rows = []
    for name in args.meshes.split(","):
        s = selected[name]
        constrained = constraint_sets.make(name, args.cuv)
        path = os.path.join(out_dir, f"{name}.distortion.json")
        cmd = [sys.executable, os.path.join(HERE, "blender_side.py"), "--", "--mesh", os.path.join(ROOT, s["mesh"]),
               "--case", os.path.join(ROOT, s["case"]), "--constrained", constrained, "--out", path,
               "--repeat", str(args.repeat), "--methods", ",".join(METHODS)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        result = json.load(open(path))
        rows.append((name, s["F"], result))
        print(f"{name}: done", file=sys.stderr, flush=True)

    version = rows[0][2]["blender"] if rows else "?"
    head = ["mesh", "faces"] + [f"{m} flips / iso / s" for m in METHODS]
    lines = [f"Blender {version} (pip bpy); iso = isometric distortion, lower is better", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, faces, result in rows:
        cells = [name, str(faces)]
        for m in METHODS:
            r = result["methods"].get(m)
            if not r:
                cells.append("-")
                continue
            cells.append(f"{r['flipped']} / {r['isometric']:.3g} / {statistics.median(r['runs']):.3g}")
        lines.append("| " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    print(text)
    with open(os.path.join(out_dir, "distortion.md"), "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()

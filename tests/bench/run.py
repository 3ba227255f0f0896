#!/usr/bin/python3
"""Side-by-side benchmark: Blender's own unwrap against uv.constrained_unwrap.

    scripts/bench.sh [options]          (installs matplotlib for the plot, then this)
    /usr/bin/python3 tests/bench/run.py [--meshes NAME,...] [--tiled NAME,...] [--sizes 10k,100k,300k,1M]
        [--repeat 3] [--max-blender-faces 350000] [--no-constrained] [--igl]
        [--build build] [--out build/bench/results] [--reuse]

Per mesh, ONE Blender process (tests/bench/blender_side.py) times, round by
round, Blender's Conformal and Angle Based unwrap and this add-on's
uv.constrained_unwrap on the same mesh and seams, unconstrained and with a
realistic constraint set (dozens of lines and circles, marked as sharp
edges), median of --repeat rounds (1 round for Blender's methods above
150k faces; Blender is skipped above --max-blender-faces, and the table
says so). Meshes: Debian's libcgal-demo meshes (tests/bench/cgal_meshes.py;
closed ones cut by a seam path), some of them cut into many islands as
production meshes are (tests/bench/tiled.py: seams along a 4 x 4 x 4 grid;
no constraint set), and synthetic wavy grids at 10k-1M triangles
(tests/bench/synthetic.py). The CLI's native stages and peak
memory come from its report (tests/bench/native_stages.py), same cases.

The CLI, the add-on and its cuv_native module are first copied from the
checkout and --build into OUT/snapshot/ and measured from there, so that
rebuilds in the (shared) tree during a run change nothing measured.

Writes OUT/results.json, OUT/table.md and OUT/time_vs_faces.png (the plot
needs matplotlib: `python3 -m pip install matplotlib` for the first python3
on PATH; scripts/bench.sh does it).
Optional --igl: libigl's ARAP and SLIM (pip `libigl`) on the same meshes,
time and distortion (tests/bench/igl_peers.py, pyenv python).
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from budget import budget_table  # noqa: E402
import constraint_sets  # noqa: E402
import native_stages  # noqa: E402
import synthetic  # noqa: E402
import tiled  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
BENCH = os.path.join(ROOT, "build", "bench")
# Real meshes (libcgal-demo): from 4.6k to 75k faces; targets apply from 10k.
DEFAULT_MESHES = ["mushroom", "holes", "homer", "mech-holes-shark", "fandisk", "lion",
                  "cylinder_locally_refined", "lion-head", "bear_bis", "mannequin-devil", "bear",
                  "fandisk_large", "man", "diplodocus", "armadillo", "bunny00"]
# The same meshes cut into many islands (tiled.py), unconstrained only.
DEFAULT_TILED = ["armadillo", "bunny00"]
TILE_CELLS = 4
BLENDER_METHODS = ["CONFORMAL", "ANGLE_BASED"]


def machine():
    cpu = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    blas = ""
    try:
        out = subprocess.run(["update-alternatives", "--query", "libblas.so.3-x86_64-linux-gnu"],
                             capture_output=True, text=True).stdout
        blas = next((l.split(":", 1)[1].strip() for l in out.splitlines() if l.startswith("Value:")), "")
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "memory_gb": round(mem, 1), "kernel": platform.release(),
            "blas": blas, "date": time.strftime("%Y-%m-%d %H:%M %Z")}


def snapshot(args):
    """Copies the CLI, the add-on and the module of --build into OUT/snapshot,
    so that rebuilds in the shared tree during the run change nothing measured."""
    import glob
    import shutil
    snap = os.path.join(args.out, "snapshot")
    if os.path.exists(snap):
        shutil.rmtree(snap)
    os.makedirs(os.path.join(snap, "bin"))
    shutil.copy2(os.path.join(args.build, "bin", "cuv"), os.path.join(snap, "bin", "cuv"))
    shutil.copytree(os.path.join(ROOT, "addon", "constrained_uv"), os.path.join(snap, "addon", "constrained_uv"),
                    ignore=shutil.ignore_patterns("__pycache__", "cuv_native*.so"))
    modules = glob.glob(os.path.join(args.build, "python", "cuv_native*.so"))
    if not modules:
        raise SystemExit(f"no cuv_native module in {args.build}/python: build it (scripts/build.sh)")
    shutil.copy2(modules[0], os.path.join(snap, "addon", "constrained_uv"))
    args.cuv = os.path.join(snap, "bin", "cuv")
    args.addon_root = os.path.join(snap, "addon")


def tree_state():
    def git(*a):
        return subprocess.run(["git", "-C", ROOT, *a], capture_output=True, text=True).stdout.strip()
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return {"commit": git("rev-parse", "--short", "HEAD"), "modified_files": len(dirty.splitlines()) if dirty else 0}


def cases(args):
    """(name, kind, mesh, plain case, constrained case or None, faces)."""
    out = []
    if args.meshes or args.tiled:
        sel_path = os.path.join(BENCH, "selected.json")
        if not os.path.exists(sel_path):
            subprocess.run(["/usr/bin/python3", os.path.join(HERE, "cgal_meshes.py"), "--quiet"], check=True)
        selected = {s["name"]: s for s in json.load(open(sel_path))}
    for name in args.meshes.split(",") if args.meshes else []:
        s = selected[name]
        mesh = os.path.join(ROOT, s["mesh"])
        constrained = None if args.no_constrained else constraint_sets.make(name, args.cuv)
        out.append((name, s["class"], mesh, os.path.join(ROOT, s["case"]), constrained, s["F"]))
    for name in args.tiled.split(",") if args.tiled else []:
        mesh = os.path.join(ROOT, selected[name]["mesh"])
        out.append((f"{name}_tiles", "tiled", mesh, tiled.make(name, mesh, TILE_CELLS), None, selected[name]["F"]))
    if args.sizes:
        for size in args.sizes.split(","):
            mesh, plain, constrained = synthetic.make(size, synthetic.SIZES[size])
            faces = int(open(mesh).readlines()[1].split()[1])
            out.append((f"grid_{size}", "grid", mesh, plain, None if args.no_constrained else constrained, faces))
    return out


def run_blender(name, mesh, case, constrained, faces, args):
    path = os.path.join(args.out, f"{name}.blender.json")
    if args.reuse and os.path.exists(path):
        return json.load(open(path))
    methods = (BLENDER_METHODS if faces <= args.max_blender_faces else []) + ["cuv"]
    if constrained:
        methods.append("cuv_constrained")
    # Blender's own methods: fewer rounds on big meshes (27 s + 69 s a round at 300k).
    repeat = args.repeat if faces <= 150_000 else 1
    cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "-P",
           os.path.join(HERE, "blender_side.py"), "--", "--mesh", mesh, "--case", case,
           "--out", path, "--repeat", str(repeat), "--methods", ",".join(methods),
           "--addon-root", args.addon_root]
    if constrained:
        cmd[cmd.index("--out"):cmd.index("--out")] = ["--constrained", constrained]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    with open(os.path.join(args.out, f"{name}.blender.log"), "w") as f:
        f.write(" ".join(cmd) + "\n" + p.stdout + p.stderr)
    if p.returncode != 0 or not os.path.exists(path):
        tail = [l for l in (p.stdout + p.stderr).splitlines() if l.strip()][-3:]
        return {"error": f"blender exit {p.returncode}: {' | '.join(tail)}"}
    r = json.load(open(path))
    r["process_seconds"] = time.perf_counter() - t0
    r["load"] = os.getloadavg()[0]
    json.dump(r, open(path, "w"), indent=1)
    return r


def run_native(name, mesh, case, constrained, args):
    path = os.path.join(args.out, f"{name}.native.json")
    if args.reuse and os.path.exists(path):
        return json.load(open(path))
    import tempfile
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for label, c in [("plain", case), ("constrained", constrained)]:
            if c is None:
                continue
            runs = [native_stages.run_once(args.cuv, mesh, c, tmp) for _ in range(args.repeat)]
            out[label] = native_stages.summarise(runs)
    json.dump(out, open(path, "w"), indent=1)
    return out


def run_igl(name, mesh, case, args):
    path = os.path.join(args.out, f"{name}.igl.json")
    if args.reuse and os.path.exists(path):
        return json.load(open(path))
    p = subprocess.run(["python3", os.path.join(HERE, "igl_peers.py"), mesh, case, "--out", path,
                        "--repeat", str(args.repeat)], capture_output=True, text=True)
    if p.returncode != 0 or not os.path.exists(path):
        return {"error": (p.stderr.strip().splitlines() or ["?"])[-1]}
    return json.load(open(path))


def med(xs):
    return statistics.median(xs) if xs else None


def fmt_t(x):
    if x is None:
        return "-"
    return f"{x:.3f}" if x < 10 else f"{x:.1f}"


def fmt_r(x):
    return "-" if x is None else f"{x:.2f}x"


def round_ratios(ours, conformal):
    """The spread of ours / Conformal over the rounds ("0.21-0.34"): each
    round times both within seconds of each other, so its ratio is free of
    the slower drifts of the machine's speed that move the medians."""
    pairs = [a / b for a, b in zip(ours, conformal) if b]
    if len(pairs) < 2 or len(ours) != len(conformal):
        return "-"
    return f"{min(pairs):.2f}-{max(pairs):.2f}"


def flip_free_stage(summary):
    """What made the result flip-free after re-weighting (the islands'
    stages): "local" (the flipped faces' neighbourhoods untangled),
    "island" (a whole island untangled or refined), "failed" (it ran and
    flips are left), "-" (re-weighting alone), with the stage's seconds."""
    stages = summary.get("stages")
    if stages is None:
        return "?"
    seconds = summary.get("timings", {}).get("refine", {}).get("median", 0.0)
    if summary.get("flipped") and seconds > 0.1:
        return f"failed ({fmt_t(seconds)} s)"
    if any(s in ("refinement", "untangle", "untangle+refinement") for s in stages):
        return f"island ({fmt_t(seconds)} s)"
    if any(s.startswith("local") for s in stages):
        return f"local ({fmt_t(seconds)} s)"
    return "-"


def kind_label(row):
    if row["kind"] != "tiled":
        return row["kind"]
    islands = row["native"].get("plain", {}).get("islands")
    return f"{islands} islands" if islands else "tiled"


def table(rows, args):
    head = ("| mesh | faces | Blender Conformal s | Blender Angle Based s | ours s | ours / Conformal "
            "| ours constrained s | constrained / Conformal | per round (plain; constrained) "
            "| constraints | flips C / AB / ours / ours-c "
            "| isometric C / AB / ours / ours-c | ours: native s (op overhead s) | CLI total s "
            "| CLI step1 / step2 / refine s | re-weighting it. (plain / c) | flip-free stage (plain / c) | CLI peak MB |")
    lines = [head, "|" + "|".join(["---"] * (head.count("|") - 1)) + "|"]
    for r in rows:
        b = r["blender"]
        if "error" in b:
            lines.append(f"| {r['name']} | {r['faces']} | error: {b['error'][:80]} |")
            continue
        m = b["methods"]
        conf = med(m.get("CONFORMAL", {}).get("runs", []))
        abf = med(m.get("ANGLE_BASED", {}).get("runs", []))
        ours = med(m["cuv"]["runs"])
        ours_c = med(m.get("cuv_constrained", {}).get("runs", []))
        skipped = "CONFORMAL" not in m
        if skipped:
            conf_s = abf_s = f"skipped (> {args.max_blender_faces} faces)"
        else:
            conf_s, abf_s = fmt_t(conf), fmt_t(abf)
        native = med(m["cuv"].get("native", []))
        overhead = None if native is None else ours - native
        nat = r["native"].get("plain", {})
        nat_c = r["native"].get("constrained", {})

        def q(key, method):
            v = m.get(method, {}).get(key)
            return "-" if v is None else (str(v) if key == "flipped" else f"{v:.3g}")
        methods = ["CONFORMAL", "ANGLE_BASED", "cuv", "cuv_constrained"]
        lines.append(
            f"| {r['name']} ({kind_label(r)}) | {r['faces']} | {conf_s} | {abf_s} | {fmt_t(ours)} "
            f"| {fmt_r(ours / conf) if conf else '-'} | {fmt_t(ours_c)} "
            f"| {fmt_r(ours_c / conf) if conf and ours_c else '-'} "
            f"| {round_ratios(m['cuv']['runs'], m.get('CONFORMAL', {}).get('runs', []))}; "
            f"{round_ratios(m.get('cuv_constrained', {}).get('runs', []), m.get('CONFORMAL', {}).get('runs', []))} "
            f"| {b.get('constraints', 0)} "
            f"| {' / '.join(q('flipped', k) for k in methods)} "
            f"| {' / '.join(q('isometric', k) for k in methods)} "
            f"| {fmt_t(native)} ({fmt_t(overhead)}) "
            f"| {fmt_t(nat.get('total', {}).get('median'))} "
            f"| {fmt_t(nat.get('timings', {}).get('step1', {}).get('median'))} / "
            f"{fmt_t(nat.get('timings', {}).get('step2', {}).get('median'))} / "
            f"{fmt_t(nat.get('timings', {}).get('refine', {}).get('median'))} "
            f"| {nat.get('iterations', '-')} / {nat_c.get('iterations', '-')} "
            f"| {flip_free_stage(nat)} / {flip_free_stage(nat_c)} "
            f"| {fmt_t((nat.get('peak_memory_mb') or {}).get('median'))} |")
    return "\n".join(lines) + "\n"


def igl_table(rows):
    lines = ["| mesh | faces | ARAP s | SLIM s | ARAP flips / isometric | SLIM flips / isometric |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        g = r.get("igl")
        if not g or "error" in g:
            continue
        a, s = g.get("arap", {}), g.get("slim", {})
        lines.append(f"| {r['name']} | {r['faces']} | {fmt_t(a.get('seconds'))} | {fmt_t(s.get('seconds'))} "
                     f"| {a.get('flipped', '-')} / {a.get('isometric', float('nan')):.3g} "
                     f"| {s.get('flipped', '-')} / {s.get('isometric', float('nan')):.3g} |")
    return "\n".join(lines) + "\n" if len(lines) > 2 else ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--meshes", default=",".join(DEFAULT_MESHES), help="real meshes ('' for none)")
    ap.add_argument("--tiled", default=",".join(DEFAULT_TILED),
                    help=f"real meshes cut into islands along a {TILE_CELLS}^3 grid ('' for none)")
    ap.add_argument("--sizes", default="10k,100k,300k,1M", help="synthetic grids ('' for none)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--max-blender-faces", type=int, default=350_000)
    ap.add_argument("--no-constrained", action="store_true")
    ap.add_argument("--igl", action="store_true")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"),
                    help="build directory whose bin/cuv and python/cuv_native*.so are measured")
    ap.add_argument("--out", default=os.path.join(BENCH, "results"))
    ap.add_argument("--reuse", action="store_true", help="keep per-mesh results already in OUT")
    ap.add_argument("--table-only", action="store_true", help="redo table and plot from OUT/results.json")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.table_only:
        data = json.load(open(os.path.join(args.out, "results.json")))
        finish(data["machine"], data["rows"], args)
        return
    snapshot(args)
    info = machine()
    info["tree"] = tree_state()
    info["load_start"] = os.getloadavg()
    rows = []
    for name, kind, mesh, case, constrained, faces in cases(args):
        t0 = time.perf_counter()
        row = {"name": name, "kind": kind, "faces": faces, "load": os.getloadavg()[0]}
        row["blender"] = run_blender(name, mesh, case, constrained, faces, args)
        row["load"] = row["blender"].get("load", row["load"])
        row["native"] = run_native(name, mesh, case, constrained, args)
        if args.igl and faces <= 100_000:
            row["igl"] = run_igl(name, mesh, case, args)
        rows.append(row)
        b = row["blender"]
        summary = "error" if "error" in b else ", ".join(
            f"{k} {med(v['runs']):.3f}" for k, v in b["methods"].items())
        print(f"{name:28} {faces:8} faces  {summary}  ({time.perf_counter() - t0:.0f} s, load {row['load']:.1f})",
              flush=True)
        json.dump({"machine": info, "rows": rows}, open(os.path.join(args.out, "results.json"), "w"), indent=1)
    info["load_end"] = os.getloadavg()
    finish(info, rows, args)


def finish(info, rows, args):
    text = table(rows, args)
    budget = budget_table(rows)
    if budget:
        text += "\nWhere the operator's time goes against the targets (tests/bench/budget.py):\n\n" + budget
    extra = igl_table(rows)
    with open(os.path.join(args.out, "table.md"), "w") as f:
        f.write(text + ("\n" + extra if extra else ""))
    json.dump({"machine": info, "rows": rows}, open(os.path.join(args.out, "results.json"), "w"), indent=1)
    print()
    print(text)
    if extra:
        print(extra)
    p = subprocess.run(["python3", os.path.join(HERE, "plot.py"), os.path.join(args.out, "results.json"),
                        os.path.join(args.out, "time_vs_faces.png")], capture_output=True, text=True)
    print(p.stdout.strip() or p.stderr.strip().splitlines()[-1] if (p.stdout or p.stderr) else "")


if __name__ == "__main__":
    main()

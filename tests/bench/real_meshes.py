#!/usr/bin/python3
"""Blender's Unwrap (Angle Based, Conformal) and the cuv CLI on the real
meshes selected by cgal_meshes.py, every output checked by uvcheck.py.

Prints one table and writes it as markdown to build/bench/real_meshes.md
(raw figures per run in build/bench/out/NAME.TOOL.json).

usage: real_meshes.py [--tools abf,lscm,cuv] [--only NAME,...] [--max-faces N]
                      [--repeat N] [--reuse] [--timeout S]
  --repeat  Blender operator runs per case, median taken (default 3, 1 above 20k faces)
  --reuse   keep earlier results whose output is newer than mesh, case and tool
Times: Blender = the bpy.ops.uv.unwrap call alone; cuv = the report's
timings summed over the stages except read/write (file I/O), with the
process wall time in brackets.
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "build", "bench")
OUT = os.path.join(BENCH, "out")
UVCHECK = "/work/shared/tools/uvcheck.py"
PY = "/usr/bin/python3"
BLENDER_SCRIPT = os.path.join(ROOT, "tests", "bench", "blender_unwrap.py")
CUV = os.path.join(ROOT, "build", "bin", "cuv")
TOOLS = {"abf": "Blender Angle Based", "lscm": "Blender Conformal", "cuv": "cuv"}
FIELDS = ["flipped", "degenerate", "cut_non_seam_edges", "conformal_mean", "isometric_energy"]


def run_tool(tool, mesh, case, out, repeat, timeout):
    """Returns (time, wall, error)."""
    if tool == "cuv":
        report = out[:-4] + ".report.json"
        cmd = [CUV, "unwrap", mesh, "--constraints", case, "-o", out, "--report", report]
    else:
        method = "ANGLE_BASED" if tool == "abf" else "CONFORMAL"
        cmd = ["blender", "-b", "--factory-startup", "--python-exit-code", "1", "-P", BLENDER_SCRIPT,
               "--", mesh, case, out, "--method", method, "--repeat", str(repeat)]
    for p in (out, out[:-4] + ".report.json"):
        if os.path.exists(p):
            os.remove(p)
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, timeout, f"timeout {timeout}s"
    except OSError as e:  # e.g. the binary vanished during a rebuild
        return None, 0.0, f"cannot run {cmd[0]}: {e.strerror}"
    wall = time.perf_counter() - t0
    with open(out[:-4] + ".log", "w") as f:
        f.write(" ".join(cmd) + "\n" + p.stdout + p.stderr)
    if p.returncode != 0 or not os.path.exists(out):
        lines = [l for l in (p.stderr + p.stdout).splitlines() if l.strip()]
        return None, wall, f"exit {p.returncode}: {lines[-1] if lines else ''}"
    if tool == "cuv":
        t = None
        try:
            tm = json.load(open(report)).get("timings", {})
            stages = [v for k, v in tm.items() if k not in ("read", "write", "total")]
            t = sum(stages) if stages else None
        except (OSError, ValueError, AttributeError):
            pass
        return t, wall, None
    for line in p.stdout.splitlines():
        if line.startswith("BLENDER_UNWRAP"):
            return float(line.split("time=")[1].split()[0]), wall, None
    return None, wall, "no BLENDER_UNWRAP line"


def mtime(path):
    return os.path.getmtime(path) if os.path.exists(path) else float("inf")


def uvcheck(mesh, case, out):
    p = subprocess.run([PY, UVCHECK, mesh, case, out, "--json"], capture_output=True, text=True)
    try:
        return json.loads(p.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        return {"ok": False, "problems": ["uvcheck crashed: " + (p.stderr.strip().splitlines() or ["?"])[-1]]}


def fmt(x, kind):
    if x is None:
        return "-"
    if kind == "int":
        return str(x)
    return f"{x:.4g}" if abs(x) < 1e6 else f"{x:.1e}"


def cells(r, tool):
    """flipped, degenerate, cut, conformal, isometric, time for one run."""
    if r.get("error"):
        msg = r["error"].replace("cuv: error: ", "").replace(BENCH + "/", "")
        return ["FAIL: " + msg[:90]] + [""] * 5
    c = r["check"]
    if "flipped" not in c:  # uvcheck refused the output before any figure
        return ["BAD: " + "; ".join(c.get("problems", []))[:60]] + [""] * 5
    t = fmt(r["time"], "f")
    if tool == "cuv":
        t += f" ({r['wall']:.3g})"
    return [fmt(c.get("flipped"), "int"), fmt(c.get("degenerate"), "int"), fmt(c.get("cut_non_seam_edges"), "int"),
            fmt(c.get("conformal_mean"), "f"), fmt(c.get("isometric_energy"), "f"), t]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tools", default="abf,lscm,cuv")
    ap.add_argument("--only", default="")
    ap.add_argument("--max-faces", type=int, default=10 ** 9)
    ap.add_argument("--repeat", type=int, default=None)
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--timeout", type=int, default=1800)
    args = ap.parse_args()

    sel_path = os.path.join(BENCH, "selected.json")
    if not os.path.exists(sel_path):
        subprocess.run([PY, os.path.join(ROOT, "tests", "bench", "cgal_meshes.py"), "--quiet"], check=True)
    cases = json.load(open(sel_path))
    order = {"disk": 0, "holed": 1, "closed": 2}
    cases.sort(key=lambda c: (order[c["class"]], c["F"], c["name"]))
    if args.only:
        cases = [c for c in cases if c["name"] in args.only.split(",")]
    cases = [c for c in cases if c["F"] <= args.max_faces]
    tools = [t for t in args.tools.split(",") if t]
    if "cuv" in tools and not os.path.exists(CUV):
        print(f"note: {os.path.relpath(CUV, ROOT)} does not exist, cuv column skipped", file=sys.stderr)
        tools.remove("cuv")
    os.makedirs(OUT, exist_ok=True)
    cuv_stamp = time.ctime(mtime(CUV)) if "cuv" in tools else None

    rows = []
    for c in cases:
        mesh, case = os.path.join(ROOT, c["mesh"]), os.path.join(ROOT, c["case"])
        row = [c["name"], c["class"], str(c["F"]) + ("" if c["triangles_only"] else " (poly)"),
               str(c["boundary_loops"]), str(c["seams"])]
        for tool in tools:
            out = os.path.join(OUT, f"{c['name']}.{tool}.obj")
            res_path = out[:-4] + ".json"
            exe = CUV if tool == "cuv" else BLENDER_SCRIPT
            fresh = (args.reuse and os.path.exists(res_path)
                     and os.path.getmtime(res_path) > max(mtime(p) for p in (mesh, case, exe)))
            if fresh:
                r = json.load(open(res_path))
            else:
                repeat = args.repeat or (3 if c["F"] <= 20000 else 1)
                t, wall, err = run_tool(tool, mesh, case, out, repeat, args.timeout)
                r = {"tool": tool, "time": t, "wall": wall, "error": err}
                r["check"] = uvcheck(mesh, case, out) if not err else {}
                with open(res_path, "w") as f:
                    json.dump(r, f)
            row += cells(r, tool)
            print(f"{c['name']:28} {tool:5} " + " ".join(row[-6:]), file=sys.stderr, flush=True)
        rows.append(row)

    head = ["mesh", "class", "faces", "loops", "seams"]
    for tool in tools:
        s = {"abf": "ABF", "lscm": "LSCM", "cuv": "cuv"}[tool]
        head += [f"{s} flip", f"{s} degen", f"{s} cut", f"{s} conf", f"{s} iso", f"{s} time s"]
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(head)]
    print("  ".join(h.rjust(w) for h, w in zip(head, widths)))
    for r in rows:
        print("  ".join(x.rjust(w) for x, w in zip(r, widths)))
    md = ["# Real meshes (CGAL data): Blender Unwrap vs cuv", "",
          "Tools: " + ", ".join(f"{t} = {TOOLS[t]}" for t in tools) + ". Figures from uvcheck.py "
          "(flip = flipped, degen = degenerate, cut = cut_non_seam_edges, conf = conformal_mean, "
          "iso = isometric_energy). Time: Blender = operator alone (median); cuv = report timings "
          "without read/write (process wall time).", "",
          "| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    md += ["| " + " | ".join(r) + " |" for r in rows]
    if cuv_stamp:
        note = f"cuv binary built {cuv_stamp}"
        if time.ctime(mtime(CUV)) != cuv_stamp:
            note += f", REBUILT during the run ({time.ctime(mtime(CUV))}): rerun with --reuse"
        print(note, file=sys.stderr)
        md += ["", note + "."]
    with open(os.path.join(BENCH, "real_meshes.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"\nwritten {os.path.relpath(os.path.join(BENCH, 'real_meshes.md'), ROOT)}")


if __name__ == "__main__":
    main()

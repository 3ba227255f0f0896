#!/usr/bin/python3
"""Re-weighting schedules against flipped triangles (issue #7), measured on
the real meshes: every disk and holed mesh of build/bench/selected.json
(cases in build/bench/cases/) and the constrained cases in
build/bench/constraint_cases/, refinement off so that the figures are the
re-weighting's alone.

Per case: the faces, the flips after step 2 (a run with max_iterations 0),
then per schedule: iterations used, flips left (from uvcheck.py), the
isometric distortion (uvcheck's isometric_energy) and the step-2 time
(report timings["step2"]: the first solve and every re-weighting solve).
Prints a markdown table and writes it to build/bench/reweighting.md; the raw
figures go to build/bench/reweighting.json.

usage: reweighting.py [--schedules additive,neighbourhood,...] [--only NAME,...]
                      [--min-faces N] [--max-faces N] [--cuv PATH] [--skip-constrained]
                      [--classes disk,holed,closed] [--out PREFIX]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "build", "bench")
UVCHECK = "/work/shared/tools/uvcheck.py"
PY = "/usr/bin/python3"
SCHEDULES = ["additive", "multiplicative", "neighbourhood"]


def mesh_path(entry):
    clean = os.path.join(BENCH, "clean", entry["name"] + ".off")
    return clean if os.path.exists(clean) else os.path.join(ROOT, entry["mesh"])


def run(cuv, mesh, case, options, tmp):
    """One CLI run with `options` merged into the case's; returns a dict."""
    doc = json.load(open(case))
    doc.setdefault("options", {}).update(options)
    case_path = os.path.join(tmp, "case.json")
    with open(case_path, "w") as f:
        json.dump(doc, f)
    out, report = os.path.join(tmp, "out.obj"), os.path.join(tmp, "report.json")
    for p in (out, report):
        if os.path.exists(p):
            os.remove(p)
    p = subprocess.run([cuv, "unwrap", mesh, "--constraints", case_path, "-o", out, "--report", report],
                       capture_output=True, text=True)
    if p.returncode != 0 or not os.path.exists(out):
        lines = [l for l in (p.stderr + p.stdout).splitlines() if l.strip()]
        return {"error": lines[-1] if lines else f"exit {p.returncode}"}
    rep = json.load(open(report))
    c = subprocess.run([PY, UVCHECK, mesh, case_path, out, "--json"], capture_output=True, text=True)
    try:
        check = json.loads(c.stdout.strip().splitlines()[-1])
    except (ValueError, IndexError):
        check = {}
    prof = rep.get("profile", {})
    return {"iterations": rep.get("iterations"), "flipped": check.get("flipped", len(rep.get("flipped_faces", []))),
            "report_flipped": len(rep.get("flipped_faces", [])), "iso": check.get("isometric_energy"),
            "step2": rep.get("timings", {}).get("step2"),
            "factorizations": prof.get("step2_factorizations"), "updates": prof.get("step2_updates"),
            "multiplier_solves": prof.get("step2_multiplier_solves")}


def cell(r):
    if "error" in r:
        return "FAIL: " + r["error"][:60]
    iso = "-" if r["iso"] is None else f"{r['iso']:.3g}"
    t = "-" if r["step2"] is None else f"{r['step2']:.2f}"
    return f"{r['iterations']} / {r['flipped']} / {iso} / {t}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--schedules", default=",".join(SCHEDULES))
    ap.add_argument("--only", default="")
    ap.add_argument("--min-faces", type=int, default=0)
    ap.add_argument("--max-faces", type=int, default=10 ** 9)
    ap.add_argument("--cuv", default=os.path.join(ROOT, "build", "bin", "cuv"))
    ap.add_argument("--skip-constrained", action="store_true")
    ap.add_argument("--classes", default="disk,holed", help="mesh classes of selected.json (closed: cut by the case's seams)")
    ap.add_argument("--out", default=os.path.join(BENCH, "reweighting"))
    args = ap.parse_args()
    schedules = [s for s in args.schedules.split(",") if s]

    selected = json.load(open(os.path.join(BENCH, "selected.json")))
    by_name = {e["name"]: e for e in selected}
    order = {c: i for i, c in enumerate(args.classes.split(","))}
    cases = []
    for e in sorted((e for e in selected if e["class"] in order), key=lambda e: (order[e["class"]], e["F"], e["name"])):
        cases.append((e["name"], e["class"], e["F"], mesh_path(e), os.path.join(ROOT, e["case"])))
    if not args.skip_constrained:
        cdir = os.path.join(BENCH, "constraint_cases")
        for fn in sorted(os.listdir(cdir)):
            name = fn[:-5]
            if not fn.endswith(".json") or fn.endswith(".report.json") or name not in by_name:
                continue
            e = by_name[name]
            cases.append((name + " (constrained)", "constrained", e["F"], mesh_path(e), os.path.join(cdir, fn)))
    if args.only:
        keep = set(args.only.split(","))
        cases = [c for c in cases if c[0] in keep or c[0].split(" ")[0] in keep]
    cases = [c for c in cases if args.min_faces <= c[2] <= args.max_faces]

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, cls, faces, mesh, case in cases:
            base = run(args.cuv, mesh, case, {"refine": False, "max_iterations": 0}, tmp)
            row = {"mesh": name, "class": cls, "faces": faces,
                   "step2_flipped": base.get("flipped", base.get("error")), "runs": {}}
            for s in schedules:
                row["runs"][s] = run(args.cuv, mesh, case, {"refine": False, "reweighting": s}, tmp)
            print(f"{name:36} {faces:6} {row['step2_flipped']!s:>5} " +
                  "  ".join(f"{s[:6]}: {cell(r)}" for s, r in row["runs"].items()), file=sys.stderr, flush=True)
            rows.append(row)

    head = ["mesh", "class", "faces", "flips after step 2"] + schedules
    md = ["Cells: iterations / flips left / isometric distortion (uvcheck) / step-2 seconds; "
          "refinement off, max_iterations 40.", "",
          "| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for r in rows:
        md.append("| " + " | ".join([r["mesh"], r["class"], str(r["faces"]), str(r["step2_flipped"])] +
                                    [cell(r["runs"][s]) for s in schedules]) + " |")
    # Totals over the cases that flip after step 2 (the others are the same for every schedule).
    flipping = [r for r in rows if isinstance(r["step2_flipped"], int) and r["step2_flipped"] > 0]
    summary = []
    for s in schedules:
        ok = [r["runs"][s] for r in flipping if "error" not in r["runs"][s]]
        zero = sum(1 for x in ok if x["flipped"] == 0)
        summary.append(f"{zero}/{len(flipping)} to 0, {sum(x['flipped'] for x in ok)} left, "
                       f"{sum(x['iterations'] for x in ok)} it, {sum(x['step2'] or 0 for x in ok):.1f} s")
    md.append("| **total over the cases with flips** | | | " + str(sum(r["step2_flipped"] for r in flipping)) +
              " | " + " | ".join(summary) + " |")
    text = "\n".join(md) + "\n"
    print(text)
    with open(args.out + ".md", "w") as f:
        f.write("# Re-weighting schedules (tests/bench/reweighting.py)\n\n" + text)
    with open(args.out + ".json", "w") as f:
        json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()

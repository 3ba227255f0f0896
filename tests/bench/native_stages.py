#!/usr/bin/python3
"""The CLI's native stages from its report, over repeated runs.

    /usr/bin/python3 tests/bench/native_stages.py [--cuv build/bin/cuv] [--repeat 5]
        [--sizes 100k,1M] [--constrained] [--json OUT.json] [MESH.off CASE.json ...]

Runs `cuv unwrap` --repeat times per case and prints, per stage of the
report's `timings` (they add up to the run) and of its `profile` (finer
figures inside step 1 and step 2, counts marked #), the median and the
minimum over the runs, plus the process wall time and peak memory
(the report's peak_memory_mb, else /usr/bin/time's maxrss). The minimum is
the figure least disturbed by other load on the machine; `load` is the
1-minute load average when the case started.

Without MESH/CASE pairs it runs the synthetic grids (tests/bench/synthetic.py,
generated if missing) at --sizes, unconstrained and, with --constrained, also
with the constraint set.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthetic  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STAGES = ["read", "validate", "islands", "constraints", "step1", "step2", "refine", "metrics", "assemble",
          "write"]
COUNTS = {"step1_normal_equations", "step1_spqr", "step2_factorizations", "step2_multiplier_solves",
          "step2_changed_faces", "step2_factor_nonzeros",
          "step2_updates", "island_threads"}


def run_once(cuv, mesh, case, tmp):
    out, report = os.path.join(tmp, "out.obj"), os.path.join(tmp, "report.json")
    cmd = ["/usr/bin/time", "-f", "MAXRSS %M", cuv, "unwrap", mesh, "-o", out, "--report", report]
    if case:
        cmd[5:5] = ["--constraints", case]
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()[-300:]}")
    r = json.load(open(report))
    rss = [float(l.split()[1]) / 1024 for l in p.stderr.splitlines() if l.startswith("MAXRSS")]
    r["wall"] = wall
    r["load"] = load
    r.setdefault("peak_memory_mb", rss[0] if rss else None)
    return r


def summarise(runs):
    out = {"runs": len(runs), "load": statistics.median(r["load"] for r in runs),
           "faces": runs[0]["faces"], "islands": len(runs[0]["islands"]), "iterations": runs[0]["iterations"],
           "flipped": len(runs[0]["flipped_faces"]),
           "satisfied": all(c["satisfied"] for c in runs[0]["constraints"]),
           "stages": sorted({i.get("stage", "reweighting") for i in runs[0]["islands"]})}
    def both(values):
        return {"median": statistics.median(values), "min": min(values)}
    out["wall"] = both([r["wall"] for r in runs])
    out["peak_memory_mb"] = both([r["peak_memory_mb"] for r in runs if r.get("peak_memory_mb") is not None]) \
        if any(r.get("peak_memory_mb") for r in runs) else None
    out["timings"] = {k: both([r["timings"].get(k, 0.0) for r in runs]) for k in runs[0]["timings"]}
    out["total"] = both([sum(r["timings"].values()) for r in runs])
    prof = {}
    for k, v in runs[0].get("profile", {}).items():
        if isinstance(v, list):
            prof[k + "_count"] = {"median": len(v), "min": len(v)}
            prof[k + "_total"] = both([sum(r["profile"][k]) for r in runs])
        else:
            prof[k] = both([r["profile"].get(k, 0.0) for r in runs])
    out["profile"] = prof
    return out


def print_summary(name, s):
    print(f"== {name}: {s['faces']} faces, {s['runs']} runs, load {s['load']:.1f}, iterations {s['iterations']}, "
          f"flipped {s['flipped']}, constraints satisfied {s['satisfied']}")
    mem = s["peak_memory_mb"]
    print(f"   total {s['total']['median']:.3f} s (min {s['total']['min']:.3f}), wall {s['wall']['median']:.3f} s "
          f"(min {s['wall']['min']:.3f}), peak {mem['median']:.0f} MB" if mem else "")
    keys = [k for k in STAGES if k in s["timings"]] + [k for k in s["timings"] if k not in STAGES]
    print("   stages:  " + "  ".join(f"{k} {s['timings'][k]['median']:.3f}/{s['timings'][k]['min']:.3f}" for k in keys))
    if s["profile"]:
        def fmt(k, v):
            return f"{k}# {v['median']:.0f}" if k in COUNTS or k.endswith("_count") else \
                f"{k} {v['median']:.3f}/{v['min']:.3f}"
        print("   profile: " + "  ".join(fmt(k, v) for k, v in sorted(s["profile"].items())))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("pairs", nargs="*", help="MESH CASE pairs (CASE may be '-')")
    ap.add_argument("--cuv", default=os.path.join(ROOT, "build", "bin", "cuv"))
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--sizes", default="100k,1M")
    ap.add_argument("--constrained", action="store_true")
    ap.add_argument("--json", help="write the summaries here")
    args = ap.parse_args()
    cases = []
    if args.pairs:
        for mesh, case in zip(args.pairs[0::2], args.pairs[1::2]):
            name = os.path.basename(mesh)[:-4] + ("" if case == "-" else " " + os.path.basename(case)[:-5])
            cases.append((name + (f" ({os.path.basename(os.path.dirname(case))})" if case != "-" else ""),
                          mesh, None if case == "-" else case))
    else:
        for size in args.sizes.split(","):
            mesh, plain, constrained = synthetic.make(size, synthetic.SIZES[size])
            cases.append((f"grid_{size}", mesh, plain))
            if args.constrained:
                cases.append((f"grid_{size}.constrained", mesh, constrained))
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, mesh, case in cases:
            runs = [run_once(args.cuv, mesh, case, tmp) for _ in range(args.repeat)]
            results[name] = summarise(runs)
            print_summary(name, results[name])
            sys.stdout.flush()
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()

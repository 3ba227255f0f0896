#!/usr/bin/env python3
"""Log-log plot of unwrap time against faces from run.py's results.json.

    python3 tests/bench/plot.py build/bench/results/results.json OUT.png

Needs matplotlib (scripts/bench.sh installs it for the pyenv python3).
Operator time per mesh, median of the rounds: Blender Conformal, Blender
Angle Based, ours unconstrained and ours with the constraint set; real
meshes as dots, synthetic grids as squares joined by lines. Ours beside
Blender's: the vertical gap is the ratio.
"""
import json
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SERIES = [("CONFORMAL", "Blender Conformal", "tab:blue"), ("ANGLE_BASED", "Blender Angle Based", "tab:orange"),
          ("cuv", "ours (uv.constrained_unwrap)", "tab:green"),
          ("cuv_constrained", "ours, lines + circles", "tab:red")]


def main(results, png):
    data = json.load(open(results))
    fig, ax = plt.subplots(figsize=(8, 5.5), dpi=120)
    for key, label, colour in SERIES:
        for kind, marker, line in [("real", "o", ""), ("grid", "s", "-")]:
            pts = []
            for r in data["rows"]:
                b = r["blender"]
                if "error" in b or key not in b["methods"]:
                    continue
                if (r["kind"] == "grid") != (kind == "grid"):
                    continue
                pts.append((r["faces"], statistics.median(b["methods"][key]["runs"])))
            if not pts:
                continue
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker + line, color=colour, ms=5 if kind == "grid" else 4,
                    alpha=0.9 if kind == "grid" else 0.6, label=f"{label}" if kind == "grid" or not any(
                        r["kind"] == "grid" for r in data["rows"]) else None)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("faces")
    ax.set_ylabel("operator time in Blender 3.4, s (median)")
    m = data["machine"]
    ax.set_title(f"UV unwrap time: squares = synthetic grids, dots = libcgal-demo meshes\n"
                 f"{m['cores']} cores, {m['cpu'][:40]}, {m['date']}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png)
    print(f"plot: {png}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])

"""Ours / Blender Conformal pooled over several benchmark runs.

A run's ratio is the median of its rounds' medians; each round times
Blender and ours seconds apart, but from run to run the machine's speed
drifts, and not alike for Blender's unwrap and ours. This pools every
round of every run given (each round's ratio: ours / Conformal in that
round) and prints, per mesh of 10k faces or more, the median and the range
of those ratios against issue 5's targets.

  python3 tests/bench/pooled.py build/bench/results_A/results.json build/bench/results_B/results.json ...
"""
import json
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from budget import CONSTRAINED_TARGET, MIN_FACES, PLAIN_TARGET  # noqa: E402  (issue 5's targets, once)

TARGETS = {"cuv": PLAIN_TARGET, "cuv_constrained": CONSTRAINED_TARGET}


def round_ratios(row, method):
    """Per round: ours / Conformal, both from that round."""
    methods = row.get("blender", {}).get("methods", {})
    ours, conformal = methods.get(method, {}).get("runs", []), methods.get("CONFORMAL", {}).get("runs", [])
    return [o / c for o, c in zip(ours, conformal) if c > 0]


def main(paths):
    runs = [json.load(open(p)) for p in paths]
    print("runs: " + ", ".join(f"{r['machine']['date']} on {r['machine']['tree']['commit']}" for r in runs))
    print()
    print(f"| mesh | faces | rounds | ours / C (target {PLAIN_TARGET}x) | range "
          f"| constrained / C (target {CONSTRAINED_TARGET}x) | range |")
    print("|---|---|---|---|---|---|---|")
    names = [row["name"] for row in runs[0]["rows"]]
    for name in names:
        rows = [row for run in runs for row in run["rows"] if row["name"] == name]
        if not rows or rows[0]["faces"] < MIN_FACES:
            continue
        cells, count = [], 0
        for method, target in TARGETS.items():
            ratios = [x for row in rows for x in round_ratios(row, method)]
            if not ratios:
                cells += ["-", "-"]
                continue
            count = max(count, len(ratios))
            median = statistics.median(ratios)
            mark = "" if median <= target else " (not met)"
            cells += [f"{median:.2f}x{mark}", f"{min(ratios):.2f}-{max(ratios):.2f}"]
        if count:  # (Blender is not run on the largest grid)
            print(f"| {name} | {rows[0]['faces']} | {count} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])

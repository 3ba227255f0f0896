"""Where the operator's time goes against issue 5's targets (ours at most
0.25x Blender Conformal unconstrained, 0.5x with the constraint set), per
benchmark mesh of 10k faces or more, from a run's results.json rows:

  around the solve  the operator's time outside cuv_native.unwrap (Blender's
                    Edit Mode mesh copy and reload, the add-on's reads, cut
                    and writes, Blender's packer, the undo step), / Conformal
  flip removal      the CLI's re-weighting iterations after the first step-2
                    solve plus its refine stage (the local repair), seconds
  without it        (operator time - flip removal) / Conformal: what the
                    ratio would be if the first solve came out flip-free

The flip removal is the CLI's (the same mesh, case and solver, run beside
the operator's), so "without it" is an estimate, not a measurement.
"""
import statistics

PLAIN_TARGET, CONSTRAINED_TARGET, MIN_FACES = 0.25, 0.5, 10_000


def _median(xs):
    return statistics.median(xs) if xs else None


def _flip_removal(cli):
    """Seconds the CLI spent removing flips: re-weighting + refine (medians)."""
    if not cli:
        return None
    reweighting = cli.get("profile", {}).get("step2_reweighting", {}).get("median", 0.0)
    refine = cli.get("timings", {}).get("refine", {}).get("median", 0.0)
    return reweighting + refine


def _columns(method, cli, conformal):
    """ours / C, around the solve / C, flip removal s, without it / C."""
    ours, native = _median(method.get("runs", [])), _median(method.get("native", []))
    if ours is None or not conformal:
        return ["-"] * 4
    flips = _flip_removal(cli)
    around = "-" if native is None else f"{(ours - native) / conformal:.2f}x"
    without = "-" if flips is None else f"{(ours - flips) / conformal:.2f}x"
    return [f"{ours / conformal:.2f}x", around, "-" if flips is None else f"{flips:.3f}", without]


def budget_table(rows):
    """Markdown table of the targets' budget; empty if no row has Conformal."""
    lines = [f"| mesh | faces | Conformal s | ours / C (target {PLAIN_TARGET}x) | around the solve / C "
             f"| flip removal s | without it / C | constrained / C (target {CONSTRAINED_TARGET}x) "
             f"| around the solve / C | flip removal s | without it / C |",
             "|" + "---|" * 11]
    for r in rows:
        methods = r.get("blender", {}).get("methods", {})
        conformal = _median(methods.get("CONFORMAL", {}).get("runs", []))
        if r["faces"] < MIN_FACES or not conformal:
            continue
        plain = _columns(methods.get("cuv", {}), r.get("native", {}).get("plain"), conformal)
        constrained = _columns(methods.get("cuv_constrained", {}), r.get("native", {}).get("constrained"),
                               conformal)
        lines.append(f"| {r['name']} | {r['faces']} | {conformal:.3f} | " + " | ".join(plain + constrained) + " |")
    return "\n".join(lines) + "\n" if len(lines) > 2 else ""

#!/usr/bin/env python3
"""The tables of docs/extensions.md from the study's figure data.

Reads figbox_curves.csv and figgap_curves.csv (the means over packings that
the figures figbox and figgap draw; `make extensions` writes them to
out/extensions/) and prints markdown tables, or with --splice FILE replaces
the text between <!-- extensions:tables:begin --> and
<!-- extensions:tables:end --> in FILE. Numbers are as the figures computed
them: mean +- standard error over packings (one packing: the yield bracket's
half width, or the run's own error).

    scripts/extensions-tables.py out/extensions [--splice docs/extensions.md]
"""
import argparse
import csv
import math
import pathlib
import sys

BEGIN = "<!-- extensions:tables:begin -->"
END = "<!-- extensions:tables:end -->"


def rows(path):
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    reader = csv.reader(lines)
    header = [h.split(" [")[0] for h in next(reader)]
    return [dict(zip(header, r)) for r in reader]


def num(s):
    try:
        return float(s)
    except ValueError:
        return math.nan


def pm(mean, err, digits=2):
    """mean +- err with err to `digits` significant figures, mean to match."""
    if not math.isfinite(mean):
        return "—"
    if not math.isfinite(err) or err == 0:
        return f"{mean:.4g}"
    decimals = max(0, digits - 1 - int(math.floor(math.log10(abs(err)))))
    return f"{mean:.{decimals}f} ± {err:.{decimals}f}"


def box_tables(data):
    out = []
    by = {}
    for r in data:
        by.setdefault((r["family"], r["quantity"], num(r["Lx"]), num(r["F_drag"])), r)
    lxs = sorted({k[2] for k in by})
    forces = sorted({k[3] for k in by if k[1] == "V"})
    fams = [("nu_fixed", "ν = 1.5"), ("Ly_fixed", "Ly fixed")]
    out.append("| box | Lx (d) | F_Y/(μ_b m g) | packings | w_Y (d) | "
               + " | ".join(f"V at F = {f:g}" for f in forces) + " | carried strip w (d) |")
    out.append("|---|---|---|---|---|" + "---|" * len(forces) + "---|")
    for fam, label in fams:
        for lx in lxs:
            q = by.get((fam, "F_Y_over_mu_b_m_g", lx, math.nan))
            q = q or next((r for k, r in by.items() if k[:3] == (fam, "F_Y_over_mu_b_m_g", lx)), None)
            if q is None:
                continue
            w = next((r for k, r in by.items() if k[:3] == (fam, "strip_width_yield", lx)), None)
            c = next((r for k, r in by.items() if k[:3] == (fam, "strip_width_carried", lx)), None)
            cells = [label, f"{lx:g}", pm(num(q["mean"]), num(q["error"]), 2), q["packings"],
                     pm(num(w["mean"]), num(w["error"]), 2) if w else "—"]
            for f in forces:
                v = by.get((fam, "V", lx, f))
                if v is None:
                    cells.append("—")
                    continue
                text = pm(num(v["mean"]), num(v["error"]), 2)
                if int(num(v["flagged"])) > 0:
                    text += f" ({int(num(v['flagged']))} of {v['packings']} stuck/creeping/unsteady)"
                cells.append(text)
            cells.append(pm(num(c["mean"]), num(c["error"]), 2) if c else "—")
            out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def gap_tables(data):
    out = []
    forces = sorted({num(r["F_drag"]) for r in data})
    gaps = sorted({num(r["gap"]) for r in data})
    for motion in ("rigid", "independent"):
        sel = {(num(r["gap"]), num(r["F_drag"])): r for r in data if r["motion"] == motion}
        if not sel:
            continue
        out.append(f"\n**{motion}** — L/F (mean ± standard error over packings; sign beyond 2σ), "
                   "and the gap's packing fraction φ_gap in the final states\n")
        out.append("| Δ − D (d) | " + " | ".join(f"L/F at F = {f:g}" for f in forces)
                   + " | φ_gap (all F) | V at F = " + f"{forces[-1]:g} |")
        out.append("|---|" + "---|" * len(forces) + "---|---|")
        for g in gaps:
            cells = [f"{g:g}"]
            phis = []
            for f in forces:
                r = sel.get((g, f))
                if r is None:
                    cells.append("—")
                    continue
                sign = {"repulsive": " (rep.)", "attractive": " (attr.)"}.get(r["lift_sign"], "")
                cells.append(pm(num(r["lift_over_F"]), num(r["lift_over_F_error"]), 2) + sign)
                phis.append(num(r["gap_packing_fraction"]))
            phi = sum(phis) / len(phis) if phis else math.nan
            cells.append(f"{phi:.2f}" if math.isfinite(phi) else "—")
            top = sel.get((g, forces[-1]))
            cells.append(pm(num(top["V"]), num(top["V_error"]), 2) if top else "—")
            out.append("| " + " | ".join(cells) + " |")
        out.append("\nInner and outer contact pushes over F in the final states (mean over packings "
                   "and forces), and the fraction of final states with a contact path across the gap:\n")
        out.append("| Δ − D (d) | inner push / F | outer push / F | bridged |")
        out.append("|---|---|---|---|")
        for g in gaps:
            rs = [sel[(g, f)] for f in forces if (g, f) in sel]
            if not rs:
                continue
            mean = lambda k: sum(num(r[k]) for r in rs) / len(rs)
            out.append(f"| {g:g} | {mean('inner_push_over_F'):.2f} | {mean('outer_push_over_F'):.2f} "
                       f"| {mean('bridged_fraction'):.2f} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=pathlib.Path, help="the run's output folder (out/extensions)")
    ap.add_argument("--splice", type=pathlib.Path, help="markdown file to splice the tables into")
    a = ap.parse_args()
    text = ("### Part 1: the box (figbox_curves.csv)\n\n" + box_tables(rows(a.folder / "figbox_curves.csv"))
            + "\n\n### Part 2: the gap (figgap_curves.csv)\n" + gap_tables(rows(a.folder / "figgap_curves.csv")))
    if not a.splice:
        print(text)
        return 0
    doc = a.splice.read_text()
    if BEGIN not in doc or END not in doc:
        print(f"{a.splice}: no {BEGIN} ... {END} markers", file=sys.stderr)
        return 1
    head, rest = doc.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    a.splice.write_text(head + BEGIN + "\n" + text + "\n" + END + tail)
    return 0


if __name__ == "__main__":
    sys.exit(main())

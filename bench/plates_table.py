#!/usr/bin/env python3
"""The record of docs/plates.md from the catalogs of campaigns/record-plates-*.json.

    python3 bench/plates_table.py LABEL=catalog.db [LABEL=catalog.db ...] [--figure OUT.png]

For each catalog: the phi calibration (each seed's N_max, the median and the
smallest, with their dV), then per calibrated phi the regimes of the creep
runs, how many ordered (global Q6 > 0.25 or a 1 D layer more than half
solid-like) and when, v_s of the disordered flows, their wall slip, and the
jamming times. Reads the catalogs only (Python's sqlite3, read-only).
"""
import json
import math
import sqlite3
import sys
from collections import defaultdict

V0 = math.pi / 6


def mean_sem(v):
    if not v:
        return None
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan")
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, s / math.sqrt(len(v))


def fmt(ms, digits=1):
    if ms is None:
        return "-"
    m, e = ms
    return f"{m:.{digits}f}" if math.isnan(e) else f"{m:.{digits}f} +- {e:.{digits}f}"


def table(label, path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    geometry = json.loads(db.execute("SELECT spec FROM campaigns ORDER BY id LIMIT 1").fetchone()[0])["geometry"]
    volume = geometry["lx"] * geometry["ly"] * geometry["lz"]
    out = [f"### {label}", ""]
    for (result,) in db.execute("SELECT result FROM calibrations"):
        c = json.loads(result)
        per_seed = c.get("seed_n_max")
        dv = lambda n: volume - n * V0 / c["phi_rcp"]
        if per_seed:
            lo = min(per_seed)
            out.append(f"Calibration: each seed's N_max {', '.join(map(str, per_seed))}; "
                       f"median {c['n_max']} (nominal phi {c['n_max'] * V0 / volume:.4f}, dV = {dv(c['n_max']):+.1f} D^3); "
                       f"the smallest {lo} (dV = {dv(lo):+.1f} D^3) moves every calibrated phi by "
                       f"{(c['n_max'] - lo) / lo * 100:+.2f}% ({(c['n_max'] - lo) / lo * 0.64:+.4f} at phi 0.64).")
        else:
            out.append(f"Calibration: N_max {c['n_max']}, dV = {c['dV']:+.1f} D^3.")
    out.append("")
    out.append("| sigma | phi | runs | flow | flow & jam | slip & jam | jam | runaway | ordered (when, tau) "
               "| v_s disordered flows (D/tau) | wall slip of the flows | t_jam of the jams (tau) |")
    out.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    rows = db.execute(
        "SELECT t.sigma, t.phi, o.regime, o.v_s, o.t_jam, o.q6_max, o.json FROM tasks t JOIN outcomes o "
        "ON o.task_id = t.id WHERE t.protocol = 'creep' ORDER BY t.sigma, t.phi, t.seed").fetchall()
    by_phi = defaultdict(list)
    for sigma, phi, regime, v_s, t_jam, q6_max, js in rows:
        by_phi[(sigma, phi)].append((regime, v_s, t_jam, q6_max, json.loads(js)))
    for (sigma, phi), runs in sorted(by_phi.items()):
        count = defaultdict(int)
        ordered_at, vs, slip, tj = [], [], [], []
        for regime, v_s, t_jam, q6_max, o in runs:
            count[regime] += 1
            ordered = q6_max > 0.25 or o.get("layer_solid_max", 0) > 0.5
            if ordered:
                ordered_at.append(o.get("ordered_at"))
            elif regime == "flow" and v_s is not None:
                vs.append(v_s)
                slip.append(o["profile"]["wall_slip"])
            if t_jam is not None:
                tj.append(t_jam)
        when = ", ".join("?" if t is None else f"{t:.0f}" for t in ordered_at)
        out.append(f"| {sigma:g} | {phi:.3f} | {len(runs)} | {count['flow']} | {count['flow_then_jam']} | {count['slip_then_jam']} "
                   f"| {count['jam']} | {count['runaway']} | {len(ordered_at)}" + (f" ({when})" if when else "") +
                   f" | {fmt(mean_sem(vs))} | {fmt(mean_sem(slip), 2)} | {fmt(mean_sem(tj))} |")
    return "\n".join(out) + "\n"




def figure(out_png, catalogs, phis=(0.64, 0.65)):
    """Plate velocity against time, every seed, for each catalog and phi (gnuplot)."""
    import os
    import subprocess
    import tempfile
    tmp = tempfile.mkdtemp()
    panels = []
    for label, path in catalogs:
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        for phi in phis:
            rows = db.execute(
                "SELECT t.seed, o.ordered, s.data FROM tasks t JOIN outcomes o ON o.task_id = t.id "
                "JOIN series s ON s.task_id = t.id WHERE t.protocol = 'creep' AND abs(t.phi - ?) < 1e-9 ORDER BY t.seed",
                (phi,)).fetchall()
            items = []
            for seed, ordered, data in rows:
                f = os.path.join(tmp, f"{label[:6]}_{phi}_{seed}.dat")
                with open(f, "w") as out:
                    for r in json.loads(data)["rows"]:
                        out.write(f"{r[0]} {r[3]}\n")
                items.append(f"'{f}' using 1:2 with lines lw 1.2 title 'seed {seed}{' ordered' if ordered else ''}'")
            panels.append((f"{label}, phi {phi}", items))
    script = os.path.join(tmp, "plates.gp")
    with open(script, "w") as g:
        g.write(f"set terminal pngcairo noenhanced size 1200,800 font 'Sans,10'\nset output '{out_png}'\n")
        g.write("set multiplot layout 2,2 title 'Top-plate velocity under sigma = 2e-3, mu = 0.1, 16 x 16 x 8 "
                "(docs/plates.md)'\nset grid\nset xlabel 't (tau)'\nset ylabel 'v (D/tau)'\n"
                "set yrange [-5:130]\nset key top left font ',8'\n")
        for title, items in panels:
            g.write(f"set title '{title}'\nplot " + ", ".join(items) + "\n")
        g.write("unset multiplot\n")
    subprocess.run(["gnuplot", script], check=True)


if __name__ == "__main__":
    args = sys.argv[1:]
    png = None
    if "--figure" in args:
        png = args[args.index("--figure") + 1]
        del args[args.index("--figure"):args.index("--figure") + 2]
    catalogs = [tuple(a.split("=", 1)) for a in args]
    for label, path in catalogs:
        print(table(label, path))
    if png:
        figure(png, catalogs)

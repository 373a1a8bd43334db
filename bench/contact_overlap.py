#!/usr/bin/env python3
"""How compressed are the contacts? The rms overlap of the creep runs'
contacts, from their time-averaged normal elastic energy U_n = sum 1/2 kn
delta^2 and contact number Z (engine/observables.hpp), per (sigma, mu,
regime) of each catalog given, with the density a uniform compression by
that overlap adds to a packing of touching grains, phi ((1 + delta/D)^3 - 1)
~ 3 phi delta / D. The contact count is taken as Z N / 2, which leaves out
half of each grain-plate contact (a few per cent more contacts, so delta is
overestimated by ~5% in a 16 x 16 x 8 box).

    bench/contact_overlap.py CATALOG...      # seconds; bench/README.md
"""
import json
import math
import sqlite3
import statistics
import sys

hard_core = {}
print("| catalog | sigma (kn/D) | mu | regime | runs | delta_rms (D): median (range) | P / sigma | 3 phi delta / D |")
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
for path in sys.argv[1:]:
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    rows = db.execute(
        "select t.sigma, t.mu, o.regime, t.phi, t.params, p.grains, o.U_n, o.Z, o.P"
        " from tasks t join outcomes o on o.task_id = t.id join packings p on p.hash = t.packing_hash"
        " where t.protocol = 'creep' and o.Z > 0 and o.U_n > 0").fetchall()
    groups = {}
    for sigma, mu, regime, phi, params, grains, u_n, z, p in rows:
        kn = json.loads(params)["model"]["kn"]
        delta = math.sqrt(2 * u_n / (kn * z * grains / 2))
        groups.setdefault((sigma, mu, regime), []).append((delta, p / sigma, 3 * phi * delta))
        if regime in ("flow", "flow_then_jam"):
            hard_core.setdefault((path, sigma, mu), []).append(delta)
    for (sigma, mu, regime), runs in sorted(groups.items()):
        d = [r[0] for r in runs]
        print(f"| {path} | {sigma:g} | {mu:g} | {regime} | {len(runs)} | {statistics.median(d):.4f} ({min(d):.4f} - {max(d):.4f})"
              f" | {statistics.median(r[1] for r in runs):.2f} | {statistics.median(r[2] for r in runs):.4f} |")

print()
print("| catalog | sigma (kn/D) | mu | runs that flowed | their median delta_rms (D) | (1 - delta/D)^3 |")
print("| --- | --- | --- | --- | --- | --- |")
for (path, sigma, mu), d in sorted(hard_core.items()):
    m = statistics.median(d)
    print(f"| {path} | {sigma:g} | {mu:g} | {len(d)} | {m:.4f} | {(1 - m) ** 3:.4f} |")

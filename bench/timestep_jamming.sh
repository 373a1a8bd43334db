#!/bin/bash
# Issue 16: the effect of a larger timestep on the jamming statistics at one
# point of the Flow & Jam region (bench/timestep-jamming-dt*.json: the demo
# box, phi 0.595, sigma 1e-4, mu 0.1, 32 seeds, creep watched to 60 tau).
# Runs each spec into its own catalog and compares regime fractions and the
# jamming times (bench/README.md records the result).
#
#   bench/timestep_jamming.sh [OUTDIR]       # ~15 core-minutes
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jamfarm=${JAMFARM:-$root/build/app/jamfarm}
out=${1:-$root/bench/results/timestep-jamming}
mkdir -p "$out"
for dt in 1e-4 2e-4; do
  "$jamfarm" run "$root/bench/timestep-jamming-dt$dt.json" --db "$out/dt$dt.db" --threads "${THREADS:-1}" --quiet || [ $? -eq 4 ]
  "$jamfarm" query --db "$out/dt$dt.db" --columns seed regime t_jam censored t_end v_s steps --format csv > "$out/dt$dt.csv"
done
python3 - "$out" <<'PY'
import csv, math, sys
out = sys.argv[1]
def load(dt):
    return list(csv.DictReader(open(f"{out}/dt{dt}.csv")))
runs = {dt: load(dt) for dt in ("1e-4", "2e-4")}
regimes = ("flow", "flow_then_jam", "slip_then_jam", "jam")
print("| dt (tau) | runs | " + " | ".join(regimes) + " | jammed | mean t_jam of the jams (tau) | steps (sum) |")
print("| --- | --- | " + " | ".join("---" for _ in regimes) + " | --- | --- | --- |")
times = {}
for dt, rs in runs.items():
    n = len(rs)
    frac = lambda k: sum(r["regime"] == k for r in rs)
    t = [float(r["t_jam"]) for r in rs if r["t_jam"] not in ("", None)]
    times[dt] = t
    mean = sum(t) / len(t) if t else float("nan")
    err = (math.sqrt(sum((x - mean) ** 2 for x in t) / (len(t) - 1)) / math.sqrt(len(t))) if len(t) > 1 else float("nan")
    cells = " | ".join(f"{frac(k)}" for k in regimes)
    print(f"| {dt} | {n} | {cells} | {len(t)}/{n} | {mean:.2f} +- {err:.2f} | {sum(int(r['steps']) for r in rs):.3g} |")
# Two-sample Kolmogorov-Smirnov distance of the jamming times, censored runs
# counted at infinity (so the distance also reflects the jammed fractions).
def cdf(sample, n, x):
    return sum(v <= x for v in sample) / n
a, b = times["1e-4"], times["2e-4"]
na, nb = len(runs["1e-4"]), len(runs["2e-4"])
grid = sorted(a + b)
d = max((abs(cdf(a, na, x) - cdf(b, nb, x)) for x in grid), default=0.0)
crit = 1.36 * math.sqrt((na + nb) / (na * nb))
print(f"\nKS distance of the t_jam distributions (censored at infinity): {d:.3f}; 5% critical value {crit:.3f}: "
      + ("no significant difference" if d < crit else "significantly different"))
PY

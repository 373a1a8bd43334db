#!/bin/bash
# The engine's roofline on the reference scene (bench/README.md, "Roofline"):
# what the machine allows (jamfarm_machine_limits) against what one
# particle-step costs now (jamfarm bench), from the counts of pairs scanned,
# contacts and list work per step.
#
#   bench/roofline.sh                  # phi 0.60 and 0.63, 10000 steps, ~2 min
#   STEPS=20000 PHIS="0.60" bench/roofline.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jamfarm=${JAMFARM:-$root/build/app/jamfarm}
limits=${LIMITS:-$root/build/bench/jamfarm_machine_limits}
STEPS=${STEPS:-10000}
PHIS=${PHIS:-"0.60 0.63"}
SKIN=${SKIN:-0.4}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1
"$limits" | tee "$work/limits.txt"
for phi in $PHIS; do
  "$jamfarm" bench --phi "$phi" --steps 1000 --save-scene "$work/scene_$phi.json" > /dev/null
  "$jamfarm" bench --scene "$work/scene_$phi.json" --steps "$STEPS" --skin "$SKIN" --json > "$work/bench_$phi.json"
done
python3 - "$work" $PHIS <<'PY'
import json, re, sys
work, phis = sys.argv[1], sys.argv[2:]
text = open(f"{work}/limits.txt").read()
num = lambda pat: float(re.search(pat, text).group(1))
hz, peak = num(r"clock ([\d.]+) GHz") * 1e9, num(r"peak multiply\+add ([\d.]+) flops/cycle")
gather, scatter = num(r"gathered double ([\d.]+) cycles"), num(r"scattered update ([\d.]+) cycles")
row = num(r"particle row ([\d.]+) cycles")
# What the engine touches now (the pruned list, engine/pair_scan.cpp):
# - per scanned pair: the partner's x, y, z loaded as one row (the owner's
#   as a window of its run of pairs), the stored shift, radii and
#   m_eff loaded in sequence; 14 flops.
# - per prune, per listed pair: the partner's position as a row, its radius
#   and inverse mass gathered (2; the owner's as windows, the shift from the
#   image code by a permute); 16 flops.
# - per contact: the partner's v and omega and the spring loaded as rows (3;
#   the owner's as windows), ~122 flops (the law ~110), both forces and
#   torques and the spring scattered (15).
# - per particle: ~30 flops of integration, streamed.
# The bound counts the windows as free, the rows' transposes as work and
# the streamed loads at L1 speed: a lower bound on what any ordering of
# these accesses costs.
print("| phi | scanned pairs / grain | listed / grain | contacts / grain | prunes, rebuilds per 1000 steps "
      "| cycles / particle-step now: all (forces, lists, integration, rest) | irregular-access bound "
      "(forces' share) | flop bound | now / bound | forces / their bound |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for phi in phis:
    b = json.load(open(f"{work}/bench_{phi}.json"))
    per_particle = b["grains"] / b["particles"]
    scanned, listed, contacts = (b[k] * per_particle for k in
                                 ("scanned_pairs_per_grain", "listed_pairs_per_grain", "contacts_per_grain"))
    prune_rate = b["prunes"] / b["steps"]
    now = hz / b["particle_steps_per_s"]
    steps_particles = b["steps"] * b["particles"]
    phase = {k: hz * b[k + "_s"] / steps_particles for k in ("forces", "neighbor", "integrate")}
    rest = now - sum(phase.values())
    forces_access = (scanned + 3 * contacts) * row + 15 * contacts * scatter
    access = forces_access + prune_rate * listed * (row + 2 * gather)
    flops = (14 * scanned + 16 * prune_rate * listed + 122 * contacts + 30) / peak
    bound = max(access, flops)
    print(f"| {phi} | {b['scanned_pairs_per_grain']:.2f} | {b['listed_pairs_per_grain']:.2f} | "
          f"{b['contacts_per_grain']:.2f} | {1000 * prune_rate:.0f}, {1000 * b['rebuilds'] / b['steps']:.1f} | "
          f"{now:.0f} ({phase['forces']:.0f}, {phase['neighbor']:.0f}, {phase['integrate']:.0f}, {rest:.0f}) | "
          f"{access:.0f} ({forces_access:.0f}) | {flops:.1f} | {now / bound:.1f}x | "
          f"{phase['forces'] / forces_access:.1f}x |")
PY

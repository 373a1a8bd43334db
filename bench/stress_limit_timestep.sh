#!/bin/bash
# Is the stress campaign's ceiling (no run reaches sigma = 2e-2: a contact
# overlaps by the engine's limit of 0.25 D in the load ramp) set by the
# timestep? Runs the same creep runs at the default dt = 1e-4 tau and at a
# quarter of it (bench/stress-limit-dt*.json) and prints, per run, the time
# and the stress at which the overlap limit was hit (bench/README.md records
# the result).
#
#   bench/stress_limit_timestep.sh [OUTDIR]      # ~2 core-minutes
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jamfarm=${JAMFARM:-$root/build/app/jamfarm}
out=${1:-$root/bench/results/stress-limit-timestep}
mkdir -p "$out"
echo "| dt (tau) | phi | seed | fails at t (tau) | sigma then (kn/D) | its reason |"
echo "| --- | --- | --- | --- | --- | --- |"
for dt in 1e-4 2.5e-5; do
  rm -f "$out/dt$dt.db"
  # Exit status 4: some tasks failed, which is what this bench looks for.
  "$jamfarm" run "$root/bench/stress-limit-dt$dt.json" --db "$out/dt$dt.db" --threads "${THREADS:-1}" --quiet || [ $? -eq 4 ]
  # The stress at the failure, from each task's own sigma and load ramp.
  sqlite3 -readonly -separator ' ' "$out/dt$dt.db" \
    "select printf('%.4f', phi), seed, sigma, json_extract(params, '\$.protocols.creep.ramp_time'), status,
            coalesce(error, '') from tasks order by phi, seed" |
    while read -r phi seed sigma ramp status error; do
      t=$(sed -n 's/.*(t = \([0-9.e+-]*\) tau).*/\1/p' <<< "$error")
      if [ "$status" = failed ] && [ -n "$t" ]; then
        s=$(awk -v t="$t" -v r="$ramp" -v s="$sigma" 'BEGIN { printf "%.3g", s * (t < r ? t / r : 1) }')
        echo "| $dt | $phi | $seed | $t | $s | ${error%% (*} |"
      else
        echo "| $dt | $phi | $seed | - | - | $status |"
      fi
    done
done

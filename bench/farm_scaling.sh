#!/bin/bash
# Issue 16: the farm's scaling, 1 thread against 2 on this machine: the same
# 12 creep runs (bench/farm-scaling.json, packings prepared by the farm too)
# into fresh catalogs, interleaved REPS times; the wall time of each `run`,
# the median ratio, and a check that both thread counts store the same
# outcomes (bench/README.md records the result). Needs both cores idle.
#
#   bench/farm_scaling.sh [OUTDIR]      # REPS=2 by default, ~5 minutes
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jamfarm=${JAMFARM:-$root/build/app/jamfarm}
out=${1:-/tmp/jamfarm-farm-scaling}
reps=${REPS:-2}
mkdir -p "$out"
: > "$out/times.txt"
for rep in $(seq "$reps"); do
  for threads in 1 2; do
    db="$out/t$threads.db"
    rm -f "$db" "$db"-wal "$db"-shm
    start=$(date +%s%N)
    "$jamfarm" run "$root/bench/farm-scaling.json" --db "$db" --threads "$threads" --quiet
    end=$(date +%s%N)
    echo "$threads $(( (end - start) / 1000000 ))" >> "$out/times.txt"   # ms
    "$jamfarm" query --db "$db" --columns phi seed regime v_s steps displacement --format csv > "$out/t$threads.csv"
  done
  cmp -s "$out/t1.csv" "$out/t2.csv" || { echo "1 and 2 threads stored different outcomes" >&2; exit 1; }
done
python3 - "$out/times.txt" "$(nproc)" <<'PY'
import statistics, sys
times = {1: [], 2: []}
for line in open(sys.argv[1]):
    t, s = line.split()
    times[int(t)].append(float(s) / 1000)
m1, m2 = statistics.median(times[1]), statistics.median(times[2])
print(f"cores {sys.argv[2]}; 12 tasks; wall s, 1 thread: {times[1]}, 2 threads: {times[2]}")
print(f"median 1 thread {m1:.1f} s, 2 threads {m2:.1f} s: speed-up {m1 / m2:.2f}x (outcomes identical)")
PY

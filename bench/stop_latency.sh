#!/bin/bash
# How long a stop takes (SIGUSR1, as Slurm sends ahead of the time limit) in
# each stage of a farm, in the paper's box: a packing in preparation, a creep
# run, a stress cycle, a shear-modulus sweep. Each is started, signalled a few
# seconds into the stage, and timed until jamfarm exits (with 3).
#   bench/stop_latency.sh [JAMFARM]
set -u
J=$(realpath "${1:-build/app/jamfarm}")
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
base='"geometry": {"lx": 16, "ly": 16, "lz": 8}, "phi_calibration": {"mode": "fixed", "dV": 75.37}'
axes='"axes": {"phi": [0.62], "sigma": [2e-3], "mu": [0.1], "seeds": 1}'

measure() {  # measure LABEL STAGE-LINE PROTOCOLS-JSON: signal once STAGE-LINE is in the log
  local label=$1 stage=$2 protocols=$3
  rm -f c.db*
  echo "{\"name\": \"stop\", $base, \"protocols\": $protocols, $axes}" > spec.json
  if [ "$stage" = "tasks to go" ]; then  # prepare the packing first: time the task alone
    "$J" run spec.json --db c.db --threads 1 --quiet > /dev/null 2>&1 &
    local p=$!
    while ! [ -f c.db ] || [ "$(sqlite3 c.db 'SELECT count(*) FROM packings' 2>/dev/null)" != 1 ]; do sleep 0.2; done
    kill -USR1 $p; wait $p
  fi
  "$J" run spec.json --db c.db --threads 1 --progress 1 > log.txt 2>&1 &
  local pid=$!
  until grep -q "$stage" log.txt 2>/dev/null; do sleep 0.1; done
  sleep 3
  local t0; t0=$(date +%s.%N)
  kill -USR1 $pid
  wait $pid; local rc=$?
  local t1; t1=$(date +%s.%N)
  printf '| %s | %.2f | %d |\n' "$label" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" "$rc"
}

echo "| stage stopped (paper box, 16 x 16 x 8, ~2400 grains) | seconds from SIGUSR1 to exit | exit code |"
echo "| --- | --- | --- |"
measure "a packing in preparation" "packings to go" '{"creep": {"T_max": 100}}'
measure "a creep run (checkpointed)" "tasks to go" '{"creep": {"T_max": 100}}'
measure "a stress cycle (abandoned, redone on resume)" "tasks to go" '{"cycle": {"rate": 1e-4}}'
measure "a shear-modulus sweep (abandoned, redone on resume)" "tasks to go" '{"modulus": {}}'

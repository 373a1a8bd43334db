#!/bin/bash
# The Slurm scripts' whole chain, played locally with stub sbatch, scontrol and
# mpirun: a job stopped by SIGTERM (the time limit) snapshots its catalog to
# the store and resubmits itself; the next "allocation" resumes and finishes;
# a job killed hard (SIGKILL) leaves the last checked snapshot; a copy in that
# fails stops the job without touching the store or resubmitting.
#   tests/slurm_chain.sh JAMFARM SCRIPTS_DIR
set -u
JAMFARM=$(realpath "$1")
SCRIPTS=$(realpath "$2")
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
mkdir -p "$T/bin" "$T/store" "$T/local"
fail() { echo "FAIL: $*"; exit 1; }

cat > "$T/bin/sbatch" <<STUB
#!/bin/sh
echo "\$@" >> "$T/sbatch.log"
echo 4242
STUB
cat > "$T/bin/scontrol" <<STUB
#!/bin/sh
echo "   Command=$SCRIPTS/jamfarm-mpi.sbatch WorkDir=/x"
STUB
cat > "$T/bin/mpirun" <<'STUB'
#!/bin/sh
exec "$@"
STUB
chmod +x "$T/bin/"*
export PATH="$T/bin:$PATH" JAMFARM="$JAMFARM" JAMFARM_STORE="$T/store" JAMFARM_SNAPSHOT_SECONDS=2 TMPDIR="$T/local"
export SLURM_JOB_ID=7 SLURM_JOB_NAME=jamfarm-chain
cat > "$T/chain.json" <<'JSON'
{"name": "chain", "geometry": {"lx": 5, "ly": 5, "lz": 3}, "preparation": {"plates": {"kind": "lattice"}},
 "phi_calibration": {"mode": "fixed", "dV": 0}, "protocols": {"creep": {"T_max": 30}},
 "axes": {"phi": [0.55, 0.56, 0.57, 0.58], "sigma": [2e-3], "mu": [0.1], "seeds": 4}}
JSON
done_in() { "$JAMFARM" status --db "$1" --json | sed -n 's/.*"done": \([0-9]*\).*/\1/p' | tail -1; }
job() {  # job RUNS SIGNAL: the batch script in its own process group, signalled
         # once a snapshot in the store holds RUNS more finished runs (0: never)
  local before=0
  [ -f "$T/store/chain.db" ] && before=$(done_in "$T/store/chain.db")
  setsid bash "$SCRIPTS/jamfarm-mpi.sbatch" "$T/chain.json" > "$T/job.log" 2>&1 &
  local pid=$!
  if [ "$1" -gt 0 ]; then
    for _ in $(seq 240); do
      [ -f "$T/store/chain.db" ] && [ "$(done_in "$T/store/chain.db" 2>/dev/null || echo 0)" -ge $((before + $1)) ] && break
      sleep 0.5
    done
    kill -"$2" -- -"$pid" 2>/dev/null
    for _ in $(seq 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
    kill -KILL -- -"$pid" 2>/dev/null   # Slurm's SIGKILL after its grace period
  fi
  wait "$pid"
  return $?
}

# 1. SIGTERM mid-campaign: exit 3, a checked snapshot, one resubmission.
job 1 TERM; rc=$?
[ "$rc" -eq 3 ] || { cat "$T/job.log"; fail "a job stopped by SIGTERM exited $rc, not 3"; }
[ "$(wc -l < "$T/sbatch.log")" -eq 1 ] || fail "not resubmitted exactly once"
grep -q "jamfarm-mpi.sbatch $T/chain.json" "$T/sbatch.log" || fail "resubmitted something else: $(cat "$T/sbatch.log")"
first=$(done_in "$T/store/chain.db")
[ -n "$first" ] && [ "$first" -ge 1 ] && [ "$first" -lt 16 ] || fail "the snapshot holds $first done runs"
[ -z "$(ls "$T/local")" ] || fail "node-local scratch left behind: $(ls "$T/local")"

# 2. The next allocation resumes and finishes: exit 0, no resubmission.
job 0 none; rc=$?
[ "$rc" -eq 0 ] || { cat "$T/job.log"; fail "the resumed job exited $rc"; }
[ "$(done_in "$T/store/chain.db")" -eq 16 ] || fail "the finished campaign's snapshot is incomplete"
[ "$(wc -l < "$T/sbatch.log")" -eq 1 ] || fail "a finished campaign was resubmitted"

# 3. SIGKILL at once (a node failure): the store keeps its last good snapshot.
sed -i 's/"seeds": 4/"seeds": 6/' "$T/chain.json"   # 8 more runs
job 1 KILL
"$JAMFARM" status --db "$T/store/chain.db" > /dev/null || fail "the store is unreadable after a SIGKILL"
[ "$(done_in "$T/store/chain.db")" -ge 17 ] || fail "a SIGKILL lost runs that were in the store"

# 4. A copy in that fails: exit 1, the store untouched, no resubmission.
cp "$T/store/chain.db" "$T/good.db"
echo "not a catalog" > "$T/store/chain.db"
job 0 none; rc=$?
[ "$rc" -eq 1 ] || fail "a failed copy in exited $rc, not 1"
[ "$(cat "$T/store/chain.db")" = "not a catalog" ] || fail "a failed copy in replaced the store"
[ "$(wc -l < "$T/sbatch.log")" -eq 1 ] || fail "a failed copy in was resubmitted"
echo "slurm chain: ok (first snapshot held $first of 16 runs)"

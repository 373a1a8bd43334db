#!/bin/bash
# The Slurm scripts' whole chain, played locally with stub sbatch, scontrol and
# mpirun: a job stopped by SIGTERM (the time limit) snapshots its catalog to
# the store and resubmits itself; the next "allocation" resumes and finishes;
# a job killed hard (SIGKILL) leaves the last checked snapshot; a copy in that
# fails stops the job without touching the store or resubmitting; a sharded
# campaign's merge waits (resubmitting itself) until every shard is complete,
# then leaves one complete catalog, without WAL files, in the store.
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
echo "   Command=\${STUB_COMMAND:-$SCRIPTS/jamfarm-mpi.sbatch} WorkDir=/x"
STUB
cat > "$T/bin/mpirun" <<'STUB'
#!/bin/sh
exec "$@"
STUB
chmod +x "$T/bin/"*
export PATH="$T/bin:$PATH" JAMFARM="$JAMFARM" JAMFARM_STORE="$T/store" JAMFARM_SNAPSHOT_SECONDS=2 TMPDIR="$T/local"
export SLURM_JOB_ID=7 SLURM_JOB_NAME=jamfarm-chain
# Every run flows for its whole T_max (min_flow_time), ~2 s each: long enough
# that a signal sent when the store's snapshot (2 s behind) shows one finished
# run always lands mid-campaign. With runs stopped at convergence (~0.7 s) the
# whole campaign could finish first on an idle machine (seen in CI).
cat > "$T/chain.json" <<'JSON'
{"name": "chain", "geometry": {"lx": 5, "ly": 5, "lz": 3}, "preparation": {"plates": {"kind": "lattice"}},
 "phi_calibration": {"mode": "fixed", "dV": 0}, "protocols": {"creep": {"T_max": 30, "min_flow_time": 30}},
 "axes": {"phi": [0.55, 0.56, 0.57, 0.58], "sigma": [2e-3], "mu": [0.1], "seeds": 4}}
JSON
done_in() { "$JAMFARM" status --db "$1" --json | sed -n 's/.*"done": \([0-9]*\).*/\1/p' | tail -1; }
# run_script DB RUNS SIGNAL SCRIPT ARGS...: the batch script in its own process
# group, signalled once a snapshot of DB in the store holds RUNS more finished
# runs (0: never), then killed after the grace period as Slurm does.
run_script() {
  local db=$1 runs=$2 signal=$3 before=0
  shift 3
  [ -f "$db" ] && before=$(done_in "$db")
  setsid bash "$@" > "$T/job.log" 2>&1 &
  local pid=$!
  if [ "$runs" -gt 0 ]; then
    for _ in $(seq 240); do
      local now
      now=$(done_in "$db" 2>/dev/null)
      [ "${now:-0}" -ge $((${before:-0} + runs)) ] && break
      sleep 0.5
    done
    kill -"$signal" -- -"$pid" 2>/dev/null
    for _ in $(seq 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
    kill -KILL -- -"$pid" 2>/dev/null   # Slurm's SIGKILL after its grace period
  fi
  wait "$pid"
  return $?
}
job() { run_script "$T/store/chain.db" "$1" "$2" "$SCRIPTS/jamfarm-mpi.sbatch" "$T/chain.json"; }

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

# 5. Two shards and their merge. Shard 0 finishes; shard 1 is stopped and
#    resubmitted; the merge finds it incomplete and resubmits itself behind it;
#    once shard 1 has finished, the merge leaves the whole campaign in the store.
sed -e 's/"name": "chain"/"name": "sharded"/' -e 's/"seeds": 6/"seeds": 4/' "$T/chain.json" > "$T/sharded.json"
shard_db() { echo "$T/store/sharded.shard-$1-of-2.db"; }
: > "$T/sbatch.log"
export STUB_COMMAND=$SCRIPTS/jamfarm-shards.sbatch JAMFARM_SLURM_DIR=$SCRIPTS
SLURM_ARRAY_TASK_ID=0 run_script "$(shard_db 0)" 0 none "$SCRIPTS/jamfarm-shards.sbatch" "$T/sharded.json" 2; rc=$?
[ "$rc" -eq 0 ] || { cat "$T/job.log"; fail "shard 0 exited $rc"; }
SLURM_ARRAY_TASK_ID=1 run_script "$(shard_db 1)" 1 TERM "$SCRIPTS/jamfarm-shards.sbatch" "$T/sharded.json" 2; rc=$?
[ "$rc" -eq 3 ] || { cat "$T/job.log"; fail "shard 1 stopped by SIGTERM exited $rc, not 3"; }
grep -q -- "--array=1 .*jamfarm-shards.sbatch $T/sharded.json 2" "$T/sbatch.log" ||
  fail "shard 1 was not resubmitted as array task 1: $(cat "$T/sbatch.log")"
export STUB_COMMAND=$SCRIPTS/jamfarm-merge.sbatch
run_script "$T/store/sharded.db" 0 none "$SCRIPTS/jamfarm-merge.sbatch" "$T/sharded.json" 2; rc=$?
[ "$rc" -eq 3 ] || { cat "$T/job.log"; fail "a merge over an incomplete shard exited $rc, not 3"; }
grep -q "not complete yet" "$T/job.log" || fail "the merge did not say which shard is incomplete: $(cat "$T/job.log")"
grep -q -- "--dependency=singleton .*jamfarm-merge.sbatch $T/sharded.json 2" "$T/sbatch.log" ||
  fail "the merge did not resubmit itself behind the shards: $(cat "$T/sbatch.log")"
[ ! -f "$T/store/sharded.db" ] || fail "a merge over an incomplete shard wrote the merged catalog"
export STUB_COMMAND=$SCRIPTS/jamfarm-shards.sbatch
SLURM_ARRAY_TASK_ID=1 run_script "$(shard_db 1)" 0 none "$SCRIPTS/jamfarm-shards.sbatch" "$T/sharded.json" 2; rc=$?
[ "$rc" -eq 0 ] || { cat "$T/job.log"; fail "the resumed shard 1 exited $rc"; }
export STUB_COMMAND=$SCRIPTS/jamfarm-merge.sbatch
run_script "$T/store/sharded.db" 0 none "$SCRIPTS/jamfarm-merge.sbatch" "$T/sharded.json" 2; rc=$?
[ "$rc" -eq 0 ] || { cat "$T/job.log"; fail "the merge over complete shards exited $rc"; }
shard_runs=$(( $(done_in "$(shard_db 0)") + $(done_in "$(shard_db 1)") ))
[ "$shard_runs" -eq 16 ] || fail "the shards hold $shard_runs of 16 runs"
[ "$(done_in "$T/store/sharded.db")" -eq 16 ] || fail "the merged catalog holds $(done_in "$T/store/sharded.db") of 16 runs"
ls "$T/store" | grep -q -- "-wal\|-shm" && fail "WAL files in the store: $(ls "$T/store")"
echo "slurm chain: ok (first snapshot held $first of 16 runs; two shards merged after a stop)"

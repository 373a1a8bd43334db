# The part of a jamfarm batch job that the sbatch scripts share (sourced, bash).
# The catalog is written on node-local disk; it reaches shared storage as a
# checked snapshot every JAMFARM_SNAPSHOT_MINUTES (default 10) and at the end
# (jamfarm snapshot: VACUUM INTO a new file, quick_check, then moved into place,
# the previous one kept as .prev), so a job killed at its time limit, by
# scancel or by a node failure loses at most the time since the last snapshot.
# Needs: DB (the catalog's file name), STORE (shared storage), jamfarm on PATH.

JAMFARM=${JAMFARM:-jamfarm}
SNAPSHOT_SECONDS=$(( ${JAMFARM_SNAPSHOT_MINUTES:-10} * 60 ))
[ -n "${JAMFARM_SNAPSHOT_SECONDS:-}" ] && SNAPSHOT_SECONDS=$JAMFARM_SNAPSHOT_SECONDS
# Node-local scratch: the site's job directory when there is one, else TMPDIR;
# a directory of our own, removed at the end.
LOCAL=$(mktemp -d "${SLURM_TMPDIR:-${TMPDIR:-/tmp}}/jamfarm-${SLURM_JOB_ID:-local}-XXXXXX") || exit 1
SNAPSHOTTER=
cleanup() {
  [ -n "$SNAPSHOTTER" ] && kill "$SNAPSHOTTER" 2>/dev/null
  rm -rf "$LOCAL"
}
trap cleanup EXIT
mkdir -p "$STORE" || exit 1

# The catalog from shared storage, checked; a failed copy stops the job (it
# would otherwise start a fresh catalog and later replace the good one).
copy_in() {
  if [ -f "$STORE/$DB" ]; then
    "$JAMFARM" snapshot --db "$STORE/$DB" --to "$LOCAL/$DB" > /dev/null ||
      { echo "jamfarm-job: could not copy $STORE/$DB to $LOCAL: stopping, nothing changed" >&2; exit 1; }
  fi
}

snapshot_out() {
  [ -f "$LOCAL/$DB" ] || return 0
  "$JAMFARM" snapshot --db "$LOCAL/$DB" --to "$STORE/$DB" > /dev/null
}

# Stopped by TERM: at once while it sleeps, after the snapshot it is taking
# otherwise (a trap runs when the foreground command is done), so that the
# final snapshot never races a periodic one.
start_snapshots() {
  ( sleeper=
    trap '[ -n "$sleeper" ] && kill "$sleeper" 2>/dev/null; exit 0' TERM
    while :; do
      sleep "$SNAPSHOT_SECONDS" &
      sleeper=$!
      wait "$sleeper"
      sleeper=
      snapshot_out || echo "jamfarm-job: a snapshot to $STORE/$DB failed; the previous one is kept" >&2
    done ) &
  SNAPSHOTTER=$!
}

# Runs "$@" (jamfarm run, or mpirun jamfarm run) in the background and waits
# for it. USR1 (sent ahead of the time limit by --signal=B:USR1@...) and TERM
# (the time limit itself, scancel, preemption) are passed on as USR1: every
# run checkpoints or stops within seconds and jamfarm exits 3. Sets RC.
run_farm() {
  "$@" &
  local pid=$!
  trap "kill -USR1 $pid 2>/dev/null" USR1 TERM
  wait "$pid"; RC=$?
  while kill -0 "$pid" 2>/dev/null; do wait "$pid"; RC=$?; done   # wait again after a trap
  kill "$SNAPSHOTTER" 2>/dev/null
  wait "$SNAPSHOTTER" 2>/dev/null
  SNAPSHOTTER=
}

# The final snapshot; then, when jamfarm stopped on request (3) and the
# snapshot is safe, the same job again: it resumes from the snapshot. The
# script resubmitted is the one first submitted (scontrol names it; Slurm runs
# a spool copy), with the same arguments.
finish() {
  if ! snapshot_out; then
    echo "jamfarm-job: the final snapshot to $STORE/$DB failed: not resubmitting (the last good snapshot is kept)" >&2
    exit 1
  fi
  if [ "$RC" -eq 3 ]; then
    local script
    script=$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=\([^ ]*\).*/\1/p')
    [ -n "$script" ] || script=${JAMFARM_SCRIPT:?jamfarm-job: cannot tell which script to resubmit: set JAMFARM_SCRIPT}
    sbatch --parsable "${RESUBMIT_OPTIONS[@]}" "$script" "${JOB_ARGS[@]}" ||
      { echo "jamfarm-job: resubmitting $script failed: resubmit it by hand" >&2; exit 1; }
  fi
  exit "$RC"
}

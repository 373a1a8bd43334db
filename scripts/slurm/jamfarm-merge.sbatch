#!/bin/bash
# Merges the shard catalogs into one, once every shard is complete. Submit it
# under the shards' job name: --dependency=singleton starts it after every
# shard job of that name launched before it has ended; a shard that stopped
# and was resubmitted is found incomplete, and the merge resubmits itself
# behind it. Merges on local disk, then snapshots (no WAL) to shared storage.
#   sbatch --job-name=jamfarm-NAME jamfarm-merge.sbatch SPEC.json 16
#SBATCH --job-name=jamfarm-shard
#SBATCH --dependency=singleton
#SBATCH --ntasks=1
#SBATCH --time=01:00:00
set -u
SPEC=$(realpath "${1:?usage: sbatch --job-name=SHARDS-JOB-NAME jamfarm-merge.sbatch SPEC.json N}")
N=${2:?number of shards}
NAME=$(basename "$SPEC" .json)
DB=$NAME.db
STORE=${JAMFARM_STORE:-$HOME/jamfarm}
JOB_ARGS=("$SPEC" "$N")
RESUBMIT_OPTIONS=(--job-name="${SLURM_JOB_NAME:-jamfarm-shard}" --dependency=singleton)
source "${JAMFARM_SLURM_DIR:-$(dirname "$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=\([^ ]*\).*/\1/p')")}/jamfarm-job.sh"

SHARDS=()
for i in $(seq 0 $((N - 1))); do
  s=$STORE/$NAME.shard-$i-of-$N.db
  if [ ! -f "$s" ] || ! "$JAMFARM" status --db "$s" | grep -q "total: 0 pending, 0 running"; then
    echo "jamfarm-merge: $s is not complete yet: merging later"
    RC=3
    finish   # resubmits this merge behind the shard jobs
  fi
  SHARDS+=("$s")
done
copy_in
"$JAMFARM" merge --into "$LOCAL/$DB" "${SHARDS[@]}"; RC=$?
[ "$RC" -eq 0 ] || { echo "jamfarm-merge: the merge failed (exit $RC); $STORE/$DB is unchanged" >&2; exit "$RC"; }
finish

#!/bin/bash
# A campaign as independent shards (no long MPI job): array task i runs the
# hash-based share i/n of the tasks into its own catalog, on one node.
# Submit: sbatch --array=0-15 jamfarm-shards.sbatch SPEC.json 16
# Then:   sbatch --dependency=afterany:<jobid> jamfarm-merge.sbatch SPEC.json 16
#SBATCH --job-name=jamfarm-shard
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=32
#SBATCH --time=24:00:00
#SBATCH --signal=B:USR1@600
set -u
SPEC=${1:?usage: sbatch --array=0-N-1 jamfarm-shards.sbatch SPEC.json N}
N=${2:?number of shards}
I=$SLURM_ARRAY_TASK_ID
NAME=$(basename "$SPEC" .json)
STORE=${JAMFARM_STORE:-$HOME/jamfarm}
LOCAL=${SLURM_TMPDIR:-/tmp/$USER-$SLURM_JOB_ID}
DB=$NAME.shard-$I-of-$N.db
mkdir -p "$STORE" "$LOCAL"
[ -f "$STORE/$DB" ] && cp "$STORE/$DB" "$LOCAL/$DB"

jamfarm run "$SPEC" --db "$LOCAL/$DB" --shard "$I/$N" --threads "$SLURM_CPUS_PER_TASK" &
PID=$!
trap 'kill -USR1 $PID' USR1
wait $PID; RC=$?
while kill -0 $PID 2>/dev/null; do wait $PID; RC=$?; done

[ -s "$LOCAL/$DB" ] && sqlite3 "$LOCAL/$DB" ".backup '$STORE/$DB.new'" && mv "$STORE/$DB.new" "$STORE/$DB"
# Exit code 3: stopped on request: resubmit this array index; it resumes.
[ $RC -eq 3 ] && (cd "$SLURM_SUBMIT_DIR" && sbatch --array="$I" jamfarm-shards.sbatch "$SPEC" "$N")
exit $RC

#!/bin/bash
# A grid campaign as independent shards (no long MPI job): array task i runs
# the hash-based share i/n of the tasks into its own catalog, on one node.
#   sbatch --array=0-15 --job-name=jamfarm-NAME jamfarm-shards.sbatch SPEC.json 16
#   then jamfarm-merge.sbatch (docs/cluster.md)
#SBATCH --job-name=jamfarm-shard
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=32
#SBATCH --time=24:00:00
#SBATCH --signal=B:USR1@600
set -u
SPEC=$(realpath "${1:?usage: sbatch --array=0-N-1 jamfarm-shards.sbatch SPEC.json N}")
N=${2:?number of shards}
I=${SLURM_ARRAY_TASK_ID:?run as an array job: --array=0-$((N - 1))}
DB=$(basename "$SPEC" .json).shard-$I-of-$N.db
STORE=${JAMFARM_STORE:-$HOME/jamfarm}
JOB_ARGS=("$SPEC" "$N")
RESUBMIT_OPTIONS=(--array="$I" --job-name="${SLURM_JOB_NAME:-jamfarm-shard}")
source "${JAMFARM_SLURM_DIR:-$(dirname "$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=\([^ ]*\).*/\1/p')")}/jamfarm-job.sh"

copy_in
start_snapshots
run_farm "$JAMFARM" run "$SPEC" --db "$LOCAL/$DB" --shard "$I/$N" --threads "${SLURM_CPUS_PER_TASK:-1}"
finish

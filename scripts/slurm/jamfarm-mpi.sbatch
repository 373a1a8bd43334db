#!/bin/bash
# One campaign over many nodes: rank 0 owns the catalog, the others run tasks.
# Name the job after the catalog: --dependency=singleton then keeps two jobs
# (a double submission, a resubmission) from ever running on one catalog.
#   sbatch --job-name=jamfarm-NAME jamfarm-mpi.sbatch /path/to/SPEC.json
# Chains itself until the campaign is done (docs/cluster.md). Ranks: one per
# core (--ntasks-per-node = the cores of a node; 32 here: set yours).
#SBATCH --job-name=jamfarm
#SBATCH --dependency=singleton
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=B:USR1@600
set -u
SPEC=$(realpath "${1:?usage: sbatch --job-name=jamfarm-NAME jamfarm-mpi.sbatch SPEC.json}")
DB=$(basename "$SPEC" .json).db
STORE=${JAMFARM_STORE:-$HOME/jamfarm}             # shared storage: the catalog between allocations
JOB_ARGS=("$SPEC")
RESUBMIT_OPTIONS=(--job-name="${SLURM_JOB_NAME:-jamfarm}")
source "${JAMFARM_SLURM_DIR:-$(dirname "$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=\([^ ]*\).*/\1/p')")}/jamfarm-job.sh"

copy_in
start_snapshots
# mpirun forwards USR1 to every rank (Open MPI; tested with it). With srun:
# srun --mpi=pmix jamfarm run ... (a plain srun without an MPI plugin is refused).
run_farm ${JAMFARM_MPIRUN:-mpirun} "$JAMFARM" run "$SPEC" --db "$LOCAL/$DB"
finish

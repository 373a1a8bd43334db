#!/bin/bash
# One campaign over many nodes: rank 0 owns the catalog, the others run tasks.
# Submit from the folder that holds this script:
#   sbatch jamfarm-mpi.sbatch /path/to/campaigns/paper-phase-diagram-mu0.1.json
# Chains itself until the campaign is done (see docs/cluster.md).
#SBATCH --job-name=jamfarm
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --signal=B:USR1@600
set -u
SPEC=${1:?usage: sbatch jamfarm-mpi.sbatch SPEC.json}
NAME=$(basename "$SPEC" .json)
STORE=${JAMFARM_STORE:-$HOME/jamfarm}             # where the catalog is kept between allocations
LOCAL=${SLURM_TMPDIR:-/tmp/$USER-$SLURM_JOB_ID}   # node-local disk of the first node: rank 0 writes here
mkdir -p "$STORE" "$LOCAL"
[ -f "$STORE/$NAME.db" ] && cp "$STORE/$NAME.db" "$LOCAL/$NAME.db"

# USR1 arrives 10 minutes before the end: pass it to mpirun, which forwards it
# to every rank; in-flight creep runs checkpoint, rank 0 commits and exits.
mpirun jamfarm run "$SPEC" --db "$LOCAL/$NAME.db" &
PID=$!
trap 'kill -USR1 $PID' USR1
wait $PID; RC=$?
while kill -0 $PID 2>/dev/null; do wait $PID; RC=$?; done   # wait again after the trap

# Copy back with SQLite's backup (consistent even if a WAL is present).
[ -s "$LOCAL/$NAME.db" ] && sqlite3 "$LOCAL/$NAME.db" ".backup '$STORE/$NAME.db.new'" && mv "$STORE/$NAME.db.new" "$STORE/$NAME.db"
# Exit code 3: stopped on request with everything stored: the next
# allocation resumes from the catalog. 0: done. Anything else: an error.
# ($0 is Slurm's spool copy: resubmit the script from where it was submitted.)
[ $RC -eq 3 ] && (cd "$SLURM_SUBMIT_DIR" && sbatch jamfarm-mpi.sbatch "$SPEC")
exit $RC

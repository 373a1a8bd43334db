#!/bin/bash
# Merges the shard catalogs into one (safe to re-run: what is there stays).
#SBATCH --job-name=jamfarm-merge
#SBATCH --ntasks=1
#SBATCH --time=01:00:00
set -eu
SPEC=${1:?usage: sbatch jamfarm-merge.sbatch SPEC.json N}
N=${2:?number of shards}
NAME=$(basename "$SPEC" .json)
STORE=${JAMFARM_STORE:-$HOME/jamfarm}
cd "$STORE"
jamfarm merge --into "$NAME.db" $(for i in $(seq 0 $((N - 1))); do echo "$NAME.shard-$i-of-$N.db"; done)
jamfarm status --db "$NAME.db"

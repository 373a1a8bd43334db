#!/bin/sh
# Installs what is missing, builds, and runs the main job: the reference scene
# (16 x 16 x 8, the paper's parameters, nominal phi 0.60) prepared, sheared at
# sigma = 2e-3, mu = 0.1 for 1 tau, with its outcome printed.
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
./build/app/jamfarm bench --phi 0.60 --sigma 2e-3 --mu 0.1 --steps 10000 --profile

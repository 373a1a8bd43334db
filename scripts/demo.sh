#!/bin/sh
# Installs what is missing, builds, and runs the main job: the demo campaign
# (campaigns/demo.json) into a catalog, then the phase diagram exported from
# it (tables and plots in out/demo/).
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p out
./build/app/jamfarm plan campaigns/demo.json
./build/app/jamfarm run campaigns/demo.json --db out/demo.db
./build/app/jamfarm status --db out/demo.db
./build/app/jamfarm export --db out/demo.db --out out/demo

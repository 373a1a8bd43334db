#!/bin/sh
# Installs every Debian package jamfarm's build, tests, demo and benchmarks need.
# Safe to run twice: apt-get skips what is already installed.
set -eu
PACKAGES="cmake g++ make pkg-config
  libeigen3-dev libsqlite3-dev sqlite3 nlohmann-json3-dev libgtest-dev libomp-dev
  libcli11-dev libxxhash-dev gnuplot-nox
  libopenmpi-dev openmpi-bin"
# lammps is only needed by bench/ (the reference peer); pass --bench to get it.
if [ "${1:-}" = "--bench" ]; then PACKAGES="$PACKAGES lammps python3 bc"; fi

missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing

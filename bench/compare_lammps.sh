#!/bin/bash
# Speed and physics of jamfarm against LAMMPS (pair_style gran/hooke/history)
# on the same packings, in one invocation, interleaved run by run so that the
# machine's load affects both codes alike. Reports ratios, not absolute times.
#
#   bench/compare_lammps.sh            # speed at phi 0.60 and 0.63, physics at 0.60
#   REPS=5 STEPS=20000 bench/compare_lammps.sh
#
# Needs: lmp (scripts/install-deps.sh --bench), a built jamfarm (scripts/build.sh),
# the reference harness (JAMFARM_LAMMPS_HARNESS, default ../shared/lammps).
# Both codes run the harness's packings: LAMMPS prepares them (in.prep), jamfarm
# reads the data files. The harness' top plate gives its contacts m_eff = M/2,
# so jamfarm runs with --lammps-plate-mass here.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
harness=${JAMFARM_LAMMPS_HARNESS:-$root/../shared/lammps}
jamfarm=${JAMFARM:-$root/build/app/jamfarm}
REPS=${REPS:-3}
STEPS=${STEPS:-10000}
PHIS=${PHIS:-"0.60 0.63"}
SKINS=${SKINS:-"0.2 0.3 0.4 0.5"}
PHYS_PHI=${PHYS_PHI:-0.60}
PHYS_SEEDS=${PHYS_SEEDS:-"1 2 3 4"}
PHYS_STEPS=${PHYS_STEPS:-50000}
out=${OUT:-$root/bench/results}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_NUM_THREADS=1

command -v lmp > /dev/null || { echo "lmp not found: run scripts/install-deps.sh --bench" >&2; exit 1; }
[ -x "$jamfarm" ] || { echo "$jamfarm not found: run scripts/build.sh" >&2; exit 1; }
[ -f "$harness/in.shear" ] || { echo "no LAMMPS harness at $harness (set JAMFARM_LAMMPS_HARNESS)" >&2; exit 1; }
cp -r "$harness"/. "$work"/ && chmod -R u+w "$work" && mkdir -p "$work/data" "$work/logs" "$out"
cd "$work"

prepare() {  # phi seed
  local tag=phi$1_L16_s$2
  [ -f data/prep_$tag.data ] || lmp -in in.prep -var phi "$1" -var L 16 -var lz 8 -var seed "$2" \
      -log logs/prep_$tag.log -screen none
}

raw=$out/speed_raw.txt
: > "$raw"
echo "# $(date -u +%FT%TZ) host $(uname -n) cpus $(getconf _NPROCESSORS_ONLN) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)" >> "$raw"
echo "# lammps $(dpkg-query -W -f='${Version}' lammps 2>/dev/null || echo '?'), jamfarm $($jamfarm --version)" >> "$raw"
for phi in $PHIS; do prepare "$phi" 1; done
for rep in $(seq "$REPS"); do
  for phi in $PHIS; do
    data=data/prep_phi${phi}_L16_s1.data
    for skin in $SKINS; do
      lmp -in in.shear -var phi "$phi" -var L 16 -var lz 8 -var seed 1 -var nsteps "$STEPS" -var nthermo "$STEPS" \
          -var nlog "$STEPS" -var skin "$skin" -var out logs/bench -log logs/bench.log -screen none
      loop=$(awk '/^Loop time of/{print $4; exit}' logs/bench.log)
      natoms=$(awk '/^Loop time of/{for(i=1;i<=NF;i++) if($i=="with"){print $(i+1); exit}}' logs/bench.log)
      echo "lammps $phi $skin $rep $(python3 -c "print($natoms*$STEPS/$loop)")" >> "$raw"
      rate=$("$jamfarm" bench --scene "$data" --lammps-plate-mass --steps "$STEPS" --skin "$skin" --json |
             python3 -c "import json,sys; print(json.load(sys.stdin)['particle_steps_per_s'])")
      echo "jamfarm $phi $skin $rep $rate" >> "$raw"
    done
  done
done

phys=$out/physics_raw.txt
: > "$phys"
for seed in $PHYS_SEEDS; do
  prepare "$PHYS_PHI" "$seed"
  tag=phi${PHYS_PHI}_L16_s$seed
  lmp -in in.shear -var phi "$PHYS_PHI" -var L 16 -var lz 8 -var seed "$seed" -var nsteps "$PHYS_STEPS" \
      -var nlog 1000 -var out logs/phys_$tag -log logs/phys_$tag.log -screen none
  # <out>_v.dat: step, vx_top averaged over each 1000-step window, P_top
  awk '!/^#/{print "lammps", '"$seed"', $1 * 1e-4, $2}' logs/phys_${tag}_v.dat >> "$phys"
  "$jamfarm" bench --scene data/prep_$tag.data --lammps-plate-mass --steps "$PHYS_STEPS" --series logs/j_$tag.csv \
      --every 100 > /dev/null
  # the series' columns: t,sigma,x,v,... (protocols/time_series.hpp)
  awk -F, -v s="$seed" 'NR > 1 {print "jamfarm", s, $1, $4}' logs/j_$tag.csv >> "$phys"
done

python3 "$root/bench/compare_lammps.py" "$raw" "$phys" | tee "$out/compare_lammps.txt"

#!/usr/bin/env bash
# The foundation example: quality of the shipped glass and density accuracy of every kernel.
#   bash examples/glass/run.sh [LMP] [--remake]
# --remake first regenerates glass_16.data from its recorded seed (about a minute on 1 core).
# Writes out/summary.md and out/glass_64.dump (plot with plot_density.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$here/../../build/lmp}
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
mkdir -p "$here/out"
cd "$here/out"
export LAMMPS_POTENTIALS="$here/../../potentials"
if [ "${2:-}" = "--remake" ]; then
  "$lmp" -in "$here/../../tools/glass/glass.in" -var nx 16 -var ny 16 -var nz 16 -var seed 4711 \
    -var out "$here/glass_16.data" -log glass_make.log -screen none
  grep GLASS_QUALITY glass_make.log
fi
{
  echo "# Glass and kernel density report"
  echo
  echo "Produced by \`bash examples/glass/run.sh\` on $(date -u +%Y-%m-%d) ($(nproc) cores)."
  echo
  echo "## Shipped glass glass_16.data (4096 particles, seed 4711), Wendland C4"
  echo
  echo "| neighbours | h definition | mean rho | std(rho)/mean(rho) | N_eff min..max | inside 2h min..max | C fallbacks | max cond |"
  echo "|---|---|---|---|---|---|---|---|"
  for hdef in smooth count; do
    for n in 32 64 128; do
      dump=0
      [ "$n" = 64 ] && [ "$hdef" = smooth ] && dump=1
      "$lmp" -in "$here/in.quality" -var data "$here/glass_16.data" -var nngb $n -var hdef $hdef \
        -var dump $dump -log q.log -screen none > /dev/null
      q=$(grep '^QUALITY' q.log)
      val() { echo "$q" | sed -n "s/.*$1=\([^ ]*\).*/\1/p"; }
      echo "| $n | $hdef | $(val mean_rho) | $(val std_over_mean) | $(val neff) | $(val inside2h) | $(val fallbacks) | $(val maxcond) |"
    done
  done
  echo
  echo "## Density error on a perfect cubic lattice (exact rho = 1), 64 neighbours, smooth h"
  echo
  echo "| kernel | rho error |"
  echo "|---|---|"
  for k in cubic quintic wendland/c2 wendland/c4 wendland/c6; do
    "$lmp" -in "$here/in.lattice" -var kernel $k -var nngb 64 -log l.log -screen none > /dev/null
    echo "| $k | $(sed -n 's/^LATTICE.*rho_error_percent=\(.*\)/\1/p' l.log) % |"
  done
} | tee summary.md
echo "wrote $here/out/summary.md; plot: /usr/bin/python3 $here/plot_density.py $here/out/glass_64.dump"

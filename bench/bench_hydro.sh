#!/usr/bin/env bash
# Benchmark (not a test): time per particle-step of GDSPH/LESPH hydro (pair_style hypdiff/hydro
# with the KDK of fix hypdiff/fluid) against LAMMPS' pair sph/rhosum + sph/idealgas with fix sph,
# on the same particles; LESPH and reconstruction overheads; the cost of an unused module.
#
#   bash bench/bench_hydro.sh [LMP] [NSTEPS]
#
# Environment: RANKS (default "1 2"), REP (replication of the 4096-particle glass per dimension,
# default 2 -> 32768 particles), HC_FACTOR (sph/idealgas runs NSTEPS x HC_FACTOR steps,
# default 5), MPIRUN. Writes bench/results/hydro_vs_idealgas.md
# and the LAMMPS logs to bench/results/logs_hydro/ (ignored by git).
set -euo pipefail
NAME=bench_hydro
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"

# name:gradient:recon:extra:balsara (gdsph_no_balsara: without the velocity-gradient pass, the
# work closest to the baseline's, which has neither that pass nor an h solve)
VARIANTS="gdsph:sph:no:none:yes gdsph_no_balsara:sph:no:none:no lesph:lesph:no:none:yes lesph_recon:lesph:yes:none:yes gdsph_unused_bfield:sph:no:bfield:yes gdsph_kappa0_diffusion:sph:no:diffusion:yes"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for np in $RANKS; do
  for v in $VARIANTS; do
    IFS=: read -r name grad recon extra balsara <<< "$v"
    run "$name" "$np" "$NSTEPS" hypdiff_hydro.in -var data "$GLASS" -var grad "$grad" -var recon "$recon" -var extra "$extra" -var balsara "$balsara"
  done
  run idealgas "$np" "$((NSTEPS * HC_FACTOR))" sph_idealgas.in -var data "$WORK/glass_sph.data" -var H "$H"
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

OUT="$RESULTS/hydro_vs_idealgas.md"
{
  echo "# Hydro step: pair_style hypdiff/hydro + fix hypdiff/fluid against sph/rhosum + sph/idealgas + fix sph"
  echo
  machine_header "$@"
  echo "$((4096 * REP * REP * REP)) particles of the shipped glass as a gas (u = 1, small shear velocity), fixed step."
  echo "hypdiff/hydro: every step h from the neighbour number, density, (LESPH: C_i), velocity gradients,"
  echo "Balsara, forces over a half list. Baseline: fixed-h density (sph/rhosum, full list) and ideal-gas"
  echo "forces (sph/idealgas, half list), support H = $H (~64 neighbours). 'unused' rows: an unused d2_B"
  echo "field declared, and a kappa = 0 diffusion channel, on top of gdsph."
  echo "Times are wall-clock microseconds per particle-step (Loop time / (steps x particles))."
  echo
  echo "| variant | ranks | us/particle-step | ratio to sph/rhosum + sph/idealgas |"
  echo "|---|---|---|---|"
  for np in $RANKS; do
    hc="$(usps "$LOGS/idealgas_np${np}.log")"
    for v in $VARIANTS; do
      name="${v%%:*}"
      t="$(usps "$LOGS/${name}_np${np}.log")"
      echo "| hypdiff/hydro $name | $np | $t | $(awk -v a="$t" -v b="$hc" 'BEGIN {printf "%.2f", a/b}') |"
    done
    echo "| sph/rhosum + sph/idealgas | $np | $hc | 1 |"
  done
} > "$OUT"
scrub_logs
cat "$OUT"

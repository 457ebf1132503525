#!/usr/bin/env bash
# Benchmark (not a test): time per particle-step of diffusion on a static glass, SPH-HYPDIFF's
# fix hypdiff/diffusion (variants) against LAMMPS' pair sph/heatconduction on the same particles.
#
#   bash bench/bench_diffusion.sh [LMP] [NSTEPS]
#
# Environment: RANKS (default "1 2"), REP (replication of the 4096-particle glass per dimension,
# default 2 -> 32768 particles), HC_FACTOR (sph/heatconduction runs NSTEPS x HC_FACTOR steps,
# default 5), MPIRUN. Writes bench/results/diffusion_vs_heatconduction.md
# and the LAMMPS logs to bench/results/logs_diffusion/ (ignored by git).
set -euo pipefail
NAME=bench_diffusion
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"

VARIANTS="lesph_recon:lesph:yes:hyperbolic lesph_recon_compact:lesph:yes:hyperbolic:compact sph_recon:sph:yes:hyperbolic lesph:lesph:no:hyperbolic sph:sph:no:hyperbolic parabolic_lesph:lesph:no:parabolic"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for np in $RANKS; do
  for v in $VARIANTS; do
    IFS=: read -r name grad recon mode pairs <<< "$v"
    run "$name" "$np" "$NSTEPS" hypdiff_diffusion.in -var data "$GLASS" -var grad "$grad" -var recon "$recon" -var mode "$mode" -var pairs "${pairs:-auto}"
  done
  run heatconduction "$np" "$((NSTEPS * HC_FACTOR))" sph_heatconduction.in -var data "$WORK/glass_sph.data" -var H "$H"
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

OUT="$RESULTS/diffusion_vs_heatconduction.md"
{
  echo "# Diffusion step: fix hypdiff/diffusion against pair sph/heatconduction"
  echo
  machine_header "$@"
  echo "$((4096 * REP * REP * REP)) particles of the shipped glass, 64 neighbours, static (geometry, h and"
  echo "the pair list are set up once and not timed). sph/heatconduction: isotropic, explicit, one"
  echo "pass over a half list, support H = $H (~64 neighbours)."
  echo "Times are wall-clock microseconds per particle-step (Loop time / (steps x particles))."
  echo
  echo "| variant | ranks | us/particle-step | ratio to sph/heatconduction |"
  echo "|---|---|---|---|"
  for np in $RANKS; do
    hc="$(usps "$LOGS/heatconduction_np${np}.log")"
    for v in $VARIANTS; do
      name="${v%%:*}"
      t="$(usps "$LOGS/${name}_np${np}.log")"
      echo "| hypdiff $name | $np | $t | $(awk -v a="$t" -v b="$hc" 'BEGIN {printf "%.2f", a/b}') |"
    done
    echo "| sph/heatconduction | $np | $hc | 1 |"
  done
} > "$OUT"
scrub_logs
cat "$OUT"

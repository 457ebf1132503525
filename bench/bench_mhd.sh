#!/usr/bin/env bash
# Benchmark (not a test): the cost of SPMHD (pair_style hypdiff/hydro mhd yes) per particle-step
# against the same hydro without it, on the same particles, and (with BASE_LMP) the cost of MHD
# compiled in but not declared: the same hydro inputs on a binary built from the commit before
# MHD (bench_versions.sh compares more inputs that way). Variants are interleaved and repeated
# (REPEAT); the table gives the minimum and the median of each.
#
#   bash bench/bench_mhd.sh [LMP] [NSTEPS]
#
# Environment: BASE_LMP (optional: lmp built from the commit before MHD), REPEAT (3), RANKS ("1"),
# REP (2 -> 32768 particles), MPIRUN. Writes bench/results/mhd_vs_hydro.md
# and the LAMMPS logs to bench/results/logs_mhd/ (ignored by git).
set -euo pipefail
NAME=bench_mhd
RANKS="${RANKS:-1}"
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"
REPEAT="${REPEAT:-3}"
BASE_LMP="${BASE_LMP:-}"
[ -z "$BASE_LMP" ] || BASE_LMP="$(cd "$(dirname "$BASE_LMP")" && pwd)/$(basename "$BASE_LMP")"

# name:gradient:recon:extra
VARIANTS="${VARIANTS:-gdsph:sph:no:none gdsph_mhd:sph:no:mhd lesph_recon:lesph:yes:none lesph_recon_mhd:lesph:yes:mhd}"
BASE_VARIANTS="gdsph:sph:no:none lesph_recon:lesph:yes:none"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for np in $RANKS; do
  for r in $(seq 1 "$REPEAT"); do
    for v in $VARIANTS; do
      IFS=: read -r name grad recon extra <<< "$v"
      run "${name}_r$r" "$np" "$NSTEPS" hypdiff_hydro.in -var data "$GLASS" -var grad "$grad" -var recon "$recon" -var extra "$extra"
      if [ -n "$BASE_LMP" ] && [ "$extra" = none ]; then
        LMP_SAVE="$LMP"; LMP="$BASE_LMP"
        run "base_${name}_r$r" "$np" "$NSTEPS" hypdiff_hydro.in -var data "$GLASS" -var grad "$grad" -var recon "$recon" -var extra none
        LMP="$LMP_SAVE"
      fi
    done
  done
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

OUT="$RESULTS/mhd_vs_hydro.md"
{
  echo "# SPMHD step against the hydro step (pair_style hypdiff/hydro mhd yes / no)"
  echo
  machine_header "$@"
  echo "$((4096 * REP * REP * REP)) particles of the shipped glass as a gas (u = 1, small shear velocity), fixed step;"
  echo "mhd rows: B = (0.3, 0.1, 0), beta ~ 13, cleaning (sigma 1) and resistivity (alpha_B 1) on, Borve correction."
  [ -n "$BASE_LMP" ] && echo "base rows: the same hydro inputs on \`$(basename "$BASE_LMP")\` built from the commit before the fluid-core restructuring and MHD (BASE_LMP)."
  echo "Wall-clock microseconds per particle-step (Loop time / (steps x particles)), $REPEAT interleaved repeats: min / median."
  echo
  echo "| variant | ranks | min | median | ratio (median) |"
  echo "|---|---|---|---|---|"
  for np in $RANKS; do
    for pair in "gdsph gdsph" "gdsph_mhd gdsph" "lesph_recon lesph_recon" "lesph_recon_mhd lesph_recon"; do
      set -- $pair
      read -r mn md <<< "$(stats "$1" "$np")"
      read -r rmn rmd <<< "$(stats "$2" "$np")"
      echo "| $1 | $np | $mn | $md | $(awk -v a="$md" -v b="$rmd" 'BEGIN {printf "%.3f", a/b}') (to $2) |"
    done
    if [ -n "$BASE_LMP" ]; then
      for name in gdsph lesph_recon; do
        read -r mn md <<< "$(stats "base_$name" "$np")"
        read -r nmn nmd <<< "$(stats "$name" "$np")"
        echo "| base $name | $np | $mn | $md | now/base $(awk -v a="$nmd" -v b="$md" 'BEGIN {printf "%.3f", a/b}') (median), $(awk -v a="$nmn" -v b="$mn" 'BEGIN {printf "%.3f", a/b}') (min) |"
      done
    fi
  done
} > "$OUT"
scrub_logs
cat "$OUT"

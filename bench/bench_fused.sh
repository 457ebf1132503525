#!/usr/bin/env bash
# Benchmark (not a test): the cost of a conducting channel of u in a moving gas, pairs shared (the
# fix's own passes over the hydro's recorded pairs) against pairs fused (a module of the hydro's
# pair loop, issue 22), against the hydro alone, on the same particles; interleaved runs.
#
#   bash bench/bench_fused.sh [LMP] [NSTEPS]
#
# Environment: REPEAT (default 3), REP (replication of the 4096-particle glass, default 2 ->
# 32768 particles), GRAD (lesph), RECON (yes), MPIRUN. Writes bench/results/fused_channel.md and
# the logs to bench/results/logs_fused/ (ignored by git).
set -euo pipefail
NAME=bench_fused
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"
REPEAT="${REPEAT:-3}"
GRAD="${GRAD:-lesph}"
RECON="${RECON:-yes}"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
VARIANTS="hydro:none:auto shared:channel:shared fused:channel:fused"
for k in $(seq 1 "$REPEAT"); do
  for v in $VARIANTS; do
    IFS=: read -r name extra pairs <<< "$v"
    run "${name}_r$k" 1 "$NSTEPS" hypdiff_hydro.in -var data "$GLASS" -var grad "$GRAD" -var recon "$RECON" \
      -var extra "$extra" -var pairs "$pairs" -var uwave 0.1
  done
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"
OUT="$RESULTS/fused_channel.md"
{
  echo "# A conducting channel of u in a moving gas: pairs shared against pairs fused"
  echo
  machine_header "$@"
  echo "$((4096 * REP * REP * REP)) particles of the shipped glass as a gas (u = 1 + 0.1 sin(2 pi x/lx), small"
  echo "shear), pair_style hypdiff/hydro gradient $GRAD recon $RECON, fixed step 0.02, $NSTEPS steps, 1 rank;"
  echo "channel: fix hypdiff/diffusion kappa_par 0.05 speed sound 1 align isotropic. $REPEAT interleaved repeats."
  echo "Wall-clock microseconds per particle-step (Loop time / (steps x particles))."
  echo
  echo "| variant | min | median | min / hydro min |"
  echo "|---|---|---|---|"
  read -r hmin hmed <<< "$(stats hydro 1)"
  for v in $VARIANTS; do
    name="${v%%:*}"
    read -r mn md <<< "$(stats "$name" 1)"
    echo "| $name | $mn | $md | $(awk -v a="$mn" -v b="$hmin" 'BEGIN {printf "%.2f", a/b}') |"
  done
} > "$OUT"
cat "$OUT"

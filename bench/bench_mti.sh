#!/usr/bin/env bash
# Benchmark (not a test): the MTI workload (examples/mti/in.mti at nx 16: 9216 particles, LESPH +
# recon, SPMHD with cleaning and resistivity, the field-aligned hyperbolic conduction channel, 128
# neighbours, the eigenmode seed) per particle-step, and the neighbour candidates each particle
# walks against its kernel neighbours. With BASE_LMP the same runs on another binary, interleaved
# (REPEAT rounds of: this binary, the base), so that the ratio sees the same machine load.
#
#   bash bench/bench_mti.sh [LMP] [TEND]
#
# TEND: the run's length in t_buoy (default 0.05, about 60 steps, ~15 s a run on one core).
# Environment: BASE_LMP (optional), REPEAT (3), NX (16), VARS (more in.mti variables, e.g.
# "-var fextra 'pairs compact'"). Writes bench/results/mti.md and the logs to bench/results/logs_mti/.
set -euo pipefail
NAME=bench_mti
# LMP, LOGS (emptied), WORK, usps, stats, scrub_logs; its NSTEPS ($2) is this script's TEND
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"
TEND="${2:-0.05}"
REPEAT="${REPEAT:-3}"
NX="${NX:-16}"
VARS="${VARS:-}"
BASE_LMP="${BASE_LMP:-}"
[ -z "$BASE_LMP" ] || BASE_LMP="$(cd "$(dirname "$BASE_LMP")" && pwd)/$(basename "$BASE_LMP")"
MTI="$ROOT/examples/mti"
glass="../hydrostatic/glass_16x9x16.data"
[ "$NX" = 8 ] && glass="../hydrostatic/glass_8x9x8.data"
one() {    # name binary
  echo "  $1 ..." >&2
  # shellcheck disable=SC2086
  (cd "$MTI" && eval "\"$2\" -in in.mti -var nx $NX -var glass $glass -var seed eigen -var eps 1e-3 \
     -var tend $TEND -var out $WORK/out -var tag $1 $VARS -log $LOGS/${1}_np1.log -screen none") ||
    { echo "bench_mti: $1 failed, see $LOGS/${1}_np1.log" >&2; exit 1; }
}
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq 1 "$REPEAT"); do
  one "now_r$r" "$LMP"
  [ -z "$BASE_LMP" ] || one "base_r$r" "$BASE_LMP"
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"
# candidates: the engine's full list (Ave neighs/atom of the log) against the kernel neighbours
cand() { awk '/^Ave neighs\/atom/ {a=$4} END {printf "%.1f", a}' "$1"; }
OUT="$BENCH/results/mti.md"
{
  echo "# The MTI workload per particle-step (examples/mti/in.mti, nx $NX)"
  echo
  echo "Command: \`bash bench/bench_mti.sh $*\` (TEND=$TEND t_buoy, REPEAT=$REPEAT, NX=$NX${VARS:+, VARS=$VARS}${BASE_LMP:+, BASE_LMP=$(basename "$(dirname "$BASE_LMP")")/$(basename "$BASE_LMP")})."
  echo "Date $(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD), $(nproc) cores"
  echo "($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')), load before/after: $LOAD_BEFORE / $LOAD_AFTER."
  echo "One rank; wall-clock microseconds per particle-step (Loop time / (steps x particles)) of the main run,"
  echo "$REPEAT interleaved repeats: min / median. Candidates: the engine's full neighbour list per particle"
  echo "(cutoff auto 1.2 x the largest support + skin 0.6 spacings) against the 128 kernel neighbours."
  echo
  echo "| binary | min | median | ratio (median) | candidates / particle | candidates / kernel neighbours |"
  echo "|---|---|---|---|---|---|"
  read -r mn md <<< "$(stats now 1)"
  c="$(cand "$LOGS/now_r1_np1.log")"
  echo "| this | $mn | $md | 1 | $c | $(awk -v c="$c" 'BEGIN {printf "%.2f", c/128}') |"
  if [ -n "$BASE_LMP" ]; then
    read -r bmn bmd <<< "$(stats base 1)"
    c="$(cand "$LOGS/base_r1_np1.log")"
    echo "| base | $bmn | $bmd | $(awk -v a="$bmd" -v b="$md" 'BEGIN {printf "%.3f", a/b}') | $c | $(awk -v c="$c" 'BEGIN {printf "%.2f", c/128}') |"
  fi
} > "$OUT"
scrub_logs
cat "$OUT"

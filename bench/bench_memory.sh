#!/usr/bin/env bash
# Memory per particle (issue 12 §3): peak resident memory of one lmp process at two sizes, for
# static diffusion (LESPH + recon, hyperbolic) and the hydro (LESPH), and the slope
#   KB/particle = (RSS(N2) - RSS(N1)) / (N2 - N1),
# which removes LAMMPS' fixed overhead (the binary, the input, MPI). One rank, a few steps.
#   bash bench/bench_memory.sh [LMP]       env: REPS ("2 4": 32768 and 262144 particles), NSTEPS (5),
#                                          BASE_LMP (another binary: its slope beside this one's)
set -euo pipefail
NAME=bench_memory
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"
REPS="${REPS:-2 4}"
NSTEPS="${2:-5}"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"

rss_kb() {    # lmp name rep input -var...: peak RSS in kB of one run (GNU time)
  local lmp="$1" name="$2" rep="$3" input="$4"; shift 4
  echo "  $name, rep $rep ($lmp) ..." >&2
  (cd "$WORK" && /usr/bin/time -f "%M" -o "$WORK/rss_${name}_${rep}" "$lmp" -in "$BENCH/inputs/$input" \
     -var rep "$rep" -var nsteps "$NSTEPS" "$@" -log "$LOGS/${name}_rep${rep}.log" -screen none) ||
    { echo "$NAME: $name rep=$rep failed, see $LOGS/${name}_rep${rep}.log" >&2; exit 1; }
  cat "$WORK/rss_${name}_${rep}"
}
if [ -n "${BASE_LMP:-}" ]; then
  [ -x "$BASE_LMP" ] || { echo "$NAME: BASE_LMP '$BASE_LMP' not found" >&2; exit 1; }
  BASE_LMP="$(cd "$(dirname "$BASE_LMP")" && pwd)/$(basename "$BASE_LMP")"
fi
slope() { awk -v a="$1" -v b="$2" -v n1="$N1" -v n2="$N2" 'BEGIN {printf "%.2f", (b-a)*1.024/(n2-n1)}'; }

declare -A RSS BRSS
VARIANTS="diffusion_lesph_recon:hypdiff_diffusion.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes,-var,mode,hyperbolic
diffusion_lesph_recon_compact:hypdiff_diffusion.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes,-var,mode,hyperbolic,-var,pairs,compact
diffusion_parabolic_lesph:hypdiff_diffusion.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,no,-var,mode,parabolic
hydro_lesph_recon:hypdiff_hydro.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes
hydro_lesph_recon_diffusion:hypdiff_hydro.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes,-var,extra,diffusion"
while IFS=: read -r name input args; do
  IFS=, read -r -a a <<< "$args"
  for rep in $REPS; do
    RSS["$name,$rep"]="$(rss_kb "$LMP" "$name" "$rep" "$input" "${a[@]}")"
    [ -n "${BASE_LMP:-}" ] && BRSS["$name,$rep"]="$(rss_kb "$BASE_LMP" "${name}_base" "$rep" "$input" "${a[@]}")"
  done
done <<< "$VARIANTS"
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

read -r R1 R2 <<< "$REPS"
N1=$((4096 * R1 * R1 * R1)); N2=$((4096 * R2 * R2 * R2))
OUT="$RESULTS/memory.md"
{
  echo "# Memory per particle"
  echo
  machine_header "$@"
  echo "Peak resident set (GNU time %M) of one lmp process, $NSTEPS steps, at $N1 and $N2 particles"
  echo "of the shipped glass (64 neighbours); KB/particle is the slope between the two sizes."
  echo
  if [ -n "${BASE_LMP:-}" ]; then
    echo "BASE_LMP: \`$(basename "$(dirname "$BASE_LMP")")/$(basename "$BASE_LMP")\` (commit $(cat "$(dirname "$BASE_LMP")/BUILD_COMMIT" 2>/dev/null | cut -c1-12 || echo unknown)), run after this build's run of each size."
    echo
    echo "| run | RSS at $N1 (MB) | RSS at $N2 (MB) | KB/particle | base KB/particle | this/base |"
    echo "|---|---|---|---|---|---|"
  else
    echo "| run | RSS at $N1 (MB) | RSS at $N2 (MB) | KB/particle |"
    echo "|---|---|---|---|"
  fi
  while IFS=: read -r name input args; do
    r1="${RSS[$name,$R1]}"; r2="${RSS[$name,$R2]}"
    row="| $name | $(awk -v a="$r1" 'BEGIN {printf "%.0f", a/1024}') | $(awk -v a="$r2" 'BEGIN {printf "%.0f", a/1024}') | $(slope "$r1" "$r2") |"
    if [ -n "${BASE_LMP:-}" ]; then
      b="$(slope "${BRSS[$name,$R1]}" "${BRSS[$name,$R2]}")"
      row="$row $b | $(awk -v n="$(slope "$r1" "$r2")" -v b="$b" 'BEGIN {printf "%.2f", n/b}') |"
    fi
    echo "$row"
  done <<< "$VARIANTS"
} > "$OUT"
scrub_logs
cat "$OUT"

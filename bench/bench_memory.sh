#!/usr/bin/env bash
# Memory per particle (issue 12 §3): peak resident memory of one lmp process at two sizes, for
# static diffusion (LESPH + recon, hyperbolic) and the hydro (LESPH), and the slope
#   KB/particle = (RSS(N2) - RSS(N1)) / (N2 - N1),
# which removes LAMMPS' fixed overhead (the binary, the input, MPI). One rank, a few steps.
#   bash bench/bench_memory.sh [LMP]       env: REPS ("2 4": 32768 and 262144 particles), NSTEPS (5)
set -euo pipefail
NAME=bench_memory
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"
REPS="${REPS:-2 4}"
NSTEPS="${2:-5}"
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"

rss_kb() {    # name rep input -var...: peak RSS in kB of one run (GNU time)
  local name="$1" rep="$2" input="$3"; shift 3
  echo "  $name, rep $rep ..." >&2
  (cd "$WORK" && /usr/bin/time -f "%M" -o "$WORK/rss_${name}_${rep}" "$LMP" -in "$BENCH/inputs/$input" \
     -var rep "$rep" -var nsteps "$NSTEPS" "$@" -log "$LOGS/${name}_rep${rep}.log" -screen none) ||
    { echo "$NAME: $name rep=$rep failed, see $LOGS/${name}_rep${rep}.log" >&2; exit 1; }
  cat "$WORK/rss_${name}_${rep}"
}

declare -A RSS
VARIANTS="diffusion_lesph_recon:hypdiff_diffusion.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes,-var,mode,hyperbolic
diffusion_lesph_recon_compact:hypdiff_diffusion.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes,-var,mode,hyperbolic,-var,pairs,compact
diffusion_parabolic_lesph:hypdiff_diffusion.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,no,-var,mode,parabolic
hydro_lesph_recon:hypdiff_hydro.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes
hydro_lesph_recon_diffusion:hypdiff_hydro.in:-var,data,$GLASS,-var,grad,lesph,-var,recon,yes,-var,extra,diffusion"
while IFS=: read -r name input args; do
  IFS=, read -r -a a <<< "$args"
  for rep in $REPS; do RSS["$name,$rep"]="$(rss_kb "$name" "$rep" "$input" "${a[@]}")"; done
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
  echo "| run | RSS at $N1 (MB) | RSS at $N2 (MB) | KB/particle |"
  echo "|---|---|---|---|"
  while IFS=: read -r name input args; do
    r1="${RSS[$name,$R1]}"; r2="${RSS[$name,$R2]}"
    echo "| $name | $(awk -v a="$r1" 'BEGIN {printf "%.0f", a/1024}') | $(awk -v a="$r2" 'BEGIN {printf "%.0f", a/1024}') | $(awk -v a="$r1" -v b="$r2" -v n1="$N1" -v n2="$N2" 'BEGIN {printf "%.2f", (b-a)*1.024/(n2-n1)}') |"
  done <<< "$VARIANTS"
} > "$OUT"
scrub_logs
cat "$OUT"

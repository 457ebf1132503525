#!/usr/bin/env bash
# Benchmark (not a test): the same hydro and diffusion inputs on two binaries, interleaved and
# repeated, to show that a restructuring made nothing slower: LMP (this checkout's build) against
# BASE_LMP (built from an earlier commit, e.g. in a git worktree).
#
#   BASE_LMP=/path/to/old/lmp bash bench/bench_versions.sh [LMP] [NSTEPS]
#
# Environment: BASE_LMP (required), REPEAT (3), RANKS ("1"), REP (2 -> 32768 particles), MPIRUN,
# SUFFIX (a second comparison kept beside the first: versions_SUFFIX.md, logs_versions_SUFFIX/),
# ONLY (an extended regex: only the variants whose name matches, e.g. ONLY='^hydro_gdsph').
# Writes bench/results/versions.md: min and median per variant and binary, and the ratio new/base
# of each; the LAMMPS logs go to bench/results/logs_versions[_SUFFIX]/ (ignored by git).
set -euo pipefail
NAME=bench_versions${SUFFIX:+_$SUFFIX}
RANKS="${RANKS:-1}"
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/bench_common.sh"
REPEAT="${REPEAT:-3}"
[ -n "${BASE_LMP:-}" ] || { echo "$NAME: set BASE_LMP to the binary to compare with" >&2; exit 1; }
BASE_LMP="$(cd "$(dirname "$BASE_LMP")" && pwd)/$(basename "$BASE_LMP")"
NEW_LMP="$LMP"

# name|input|-var settings
VARIANTS=(
  "hydro_gdsph|hypdiff_hydro.in|-var grad sph -var recon no -var extra none"
  "hydro_lesph_recon|hypdiff_hydro.in|-var grad lesph -var recon yes -var extra none"
  "hydro_gdsph_kappa0_diffusion|hypdiff_hydro.in|-var grad sph -var recon no -var extra diffusion"
  "diffusion_lesph_recon|hypdiff_diffusion.in|-var grad lesph -var recon yes -var mode hyperbolic"
  "diffusion_sph|hypdiff_diffusion.in|-var grad sph -var recon no -var mode hyperbolic"
  "diffusion_parabolic_lesph|hypdiff_diffusion.in|-var grad lesph -var recon no -var mode parabolic"
  "diffusion_lesph_recon_compact|hypdiff_diffusion.in|-var grad lesph -var recon yes -var mode hyperbolic -var pairs compact"
  # the parabolic mode on the hyperbolic row's operators (its reconstructed Eq. 11 dissipation,
  # alpha 1): against diffusion_lesph_recon, the cost of the hyperbolic closure alone
  "diffusion_parabolic_lesph_recon_alpha1|hypdiff_diffusion.in|-var grad lesph -var recon yes -var mode parabolic -var alpha 1"
)
if [ -n "${ONLY:-}" ]; then
  KEEP=()
  for v in "${VARIANTS[@]}"; do [[ "${v%%|*}" =~ $ONLY ]] && KEEP+=("$v"); done
  [ "${#KEEP[@]}" -gt 0 ] || { echo "$NAME: ONLY='$ONLY' matches no variant" >&2; exit 1; }
  VARIANTS=("${KEEP[@]}")
fi
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for np in $RANKS; do
  for r in $(seq 1 "$REPEAT"); do
    for v in "${VARIANTS[@]}"; do
      IFS='|' read -r name input vars <<< "$v"
      # shellcheck disable=SC2086
      LMP="$NEW_LMP" run "new_${name}_r$r" "$np" "$NSTEPS" "$input" -var data "$GLASS" $vars
      # shellcheck disable=SC2086
      LMP="$BASE_LMP" run "base_${name}_r$r" "$np" "$NSTEPS" "$input" -var data "$GLASS" $vars
    done
  done
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

OUT="$RESULTS/versions${SUFFIX:+_$SUFFIX}.md"
{
  echo "# The same inputs on two binaries: this build against BASE_LMP"
  echo
  machine_header "$@"
  echo "BASE_LMP: \`$(basename "$(dirname "$(dirname "$BASE_LMP")")")/$(basename "$(dirname "$BASE_LMP")")/$(basename "$BASE_LMP")\` ($(sha256sum "$BASE_LMP" | cut -c1-12)); this build $(sha256sum "$NEW_LMP" | cut -c1-12)."
  echo "$((4096 * REP * REP * REP)) particles of the shipped glass (bench/inputs/hypdiff_hydro.in, hypdiff_diffusion.in)."
  echo "Wall-clock microseconds per particle-step, $REPEAT interleaved repeats (new, base, new, base, ...): min / median."
  echo
  echo "| variant | ranks | new min | new median | base min | base median | new/base (median) | new/base (min) |"
  echo "|---|---|---|---|---|---|---|---|"
  for np in $RANKS; do
    for v in "${VARIANTS[@]}"; do
      name="${v%%|*}"
      read -r nmn nmd <<< "$(stats "new_$name" "$np")"
      read -r bmn bmd <<< "$(stats "base_$name" "$np")"
      echo "| $name | $np | $nmn | $nmd | $bmn | $bmd | $(awk -v a="$nmd" -v b="$bmd" 'BEGIN {printf "%.3f", a/b}') | $(awk -v a="$nmn" -v b="$bmn" 'BEGIN {printf "%.3f", a/b}') |"
    done
  done
} > "$OUT"
scrub_logs
cat "$OUT"

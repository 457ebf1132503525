#!/usr/bin/env bash
# Shared set-up of bench_diffusion.sh and bench_hydro.sh (sourced, not run). Before sourcing set
# NAME (the benchmark's name, for messages and the log folder); after it the caller has:
#   BENCH ROOT LMP NSTEPS RANKS REP HC_FACTOR MPIRUN GLASS RESULTS LOGS WORK H
#   run NAME RANKS NSTEPS INPUT -var...   one LAMMPS run, log in $LOGS/NAME_npRANKS.log
#                                         ($LOGS = bench/results/logs_<name>/, ignored by git)
#   usps LOG                              us per particle-step of the log's last run
#   stats PREFIX RANKS                    "min median" of usps over the REPEAT repeats of a run
#   machine_header ARGS...                the date / commit / machine / load lines of a result
BENCH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$BENCH/.." && pwd)"
LMP="${1:-$ROOT/build/lmp}"
NSTEPS="${2:-50}"
RANKS="${RANKS:-1 2}"
REP="${REP:-2}"
HC_FACTOR="${HC_FACTOR:-5}"
MPIRUN="${MPIRUN:-mpirun}"
GLASS="$ROOT/examples/glass/glass_16.data"
[ -x "$LMP" ] || { echo "$NAME: LAMMPS binary '$LMP' not found" >&2; exit 1; }
LMP="$(cd "$(dirname "$LMP")" && pwd)/$(basename "$LMP")"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
RESULTS="$BENCH/results"
LOGS="$RESULTS/logs_${NAME#bench_}"
mkdir -p "$LOGS"
rm -f "$LOGS"/*.log
WORK="$(mktemp -d "$BENCH/.work.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
# the same positions for atom_style sph (the LAMMPS baselines)
awk -f "$BENCH/atomic_to_sph.awk" "$GLASS" > "$WORK/glass_sph.data"
# support holding 64 neighbours at the glass's number density (unit spacing): (3*64/(4 pi))^(1/3)
H="$(awk 'BEGIN {printf "%.12g", (3*64/(4*atan2(0,-1)))^(1/3)}')"

run() {    # name ranks nsteps input -var...
  local name="$1" np="$2" nsteps="$3" input="$4"; shift 4
  echo "  $name, $np rank(s), $nsteps steps ..." >&2
  (cd "$WORK" && "$MPIRUN" --oversubscribe -np "$np" "$LMP" -in "$BENCH/inputs/$input" \
     -var rep "$REP" -var nsteps "$nsteps" "$@" -log "$LOGS/${name}_np${np}.log" -screen none) ||
    { echo "$NAME: $name np=$np failed, see $LOGS/${name}_np${np}.log" >&2; exit 1; }
}
# stats PREFIX NP: "min median" of us per particle-step over the repeats PREFIX_r1..r$REPEAT
stats() {
  local prefix="$1" np="$2" r
  for r in $(seq 1 "${REPEAT:-1}"); do usps "$LOGS/${prefix}_r${r}_np${np}.log"; echo; done |
    sort -g | awk '{a[NR]=$1} END {m=(NR%2)?a[(NR+1)/2]:(a[NR/2]+a[NR/2+1])/2; printf "%s %s", a[1], m}'
}
usps() { awk '/^Loop time of/ {t=$4; s=$9; n=$12} END {printf "%.4g", t/(s*n)*1e6}' "$1"; }
machine_header() {
  echo "Command: \`bash bench/$NAME.sh $*\` (REP=$REP, NSTEPS=$NSTEPS, HC_FACTOR=$HC_FACTOR)."
  echo "Date $(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD), $(nproc) cores"
  echo "($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')), load before/after: $LOAD_BEFORE / $LOAD_AFTER."
}
# the logs name no machine paths (they can be passed on as they are): the checkout becomes <repo>
scrub_logs() { sed -i "s|$ROOT|<repo>|g" "$LOGS"/*.log; }

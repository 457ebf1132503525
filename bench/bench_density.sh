#!/usr/bin/env bash
# Benchmark (not a test): time per particle-step of the SPH-HYPDIFF density (+ LESPH geometry)
# pass at 64 neighbours against LAMMPS' pair sph/rhosum on the same particles, 1 and 2 MPI ranks.
#
#   bash bench/bench_density.sh [LMP] [NSTEPS]
#
#   LMP     LAMMPS binary with SPH-HYPDIFF and SPH (default: <repo>/build/lmp)
#   NSTEPS  timed steps of the hypdiff runs (default 100); sph/rhosum runs
#           NSTEPS x RHOSUM_FACTOR steps (it is much cheaper per step), so that
#           every run lasts long enough to time.
#
# Environment: RHOSUM_FACTOR (default 10), RANKS (default "1 2"), REP (replication per
# dimension of the 4096-particle glass, default 2 -> 32768 particles), MPIRUN (default mpirun).
# Writes bench/results/density_vs_rhosum.md and the LAMMPS logs to bench/results/logs_density/
# (ignored by git: the table is committed, the logs are not).
set -euo pipefail

BENCH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$BENCH/.." && pwd)"
CMDLINE="bash bench/bench_density.sh $*"
for v in MPIRUN REP RANKS RHOSUM_FACTOR; do
  if [ -n "${!v+x}" ]; then CMDLINE="$v=\"${!v}\" $CMDLINE"; fi
done
LMP="${1:-$ROOT/build/lmp}"
NSTEPS="${2:-100}"
RHOSUM_FACTOR="${RHOSUM_FACTOR:-10}"
RANKS="${RANKS:-1 2}"
REP="${REP:-2}"
MPIRUN="${MPIRUN:-mpirun}"
GLASS="$ROOT/examples/glass/glass_16.data"

[ -x "$LMP" ] || { echo "bench_density: LAMMPS binary '$LMP' not found or not executable" >&2; exit 1; }
[ -f "$GLASS" ] || { echo "bench_density: glass data '$GLASS' missing" >&2; exit 1; }
LMP="$(cd "$(dirname "$LMP")" && pwd)/$(basename "$LMP")"

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
RESULTS="$BENCH/results"
LOGS="$RESULTS/logs_density"
mkdir -p "$RESULTS" "$LOGS"
rm -f "$LOGS"/*.log
WORK="$(mktemp -d "$BENCH/.work.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

# same positions for both atom styles: the sph data file copies the coordinate text verbatim
awk -f "$BENCH/atomic_to_sph.awk" "$GLASS" > "$WORK/glass_sph.data"

# number density of the glass and the support H holding ~64 neighbours at it
read -r NATOMS0 VOL < <(awk '/ atoms$/ {n=$1} / xlo xhi/ {lx=$2-$1} / ylo yhi/ {ly=$2-$1}
                             / zlo zhi/ {lz=$2-$1} END {print n, lx*ly*lz}' "$GLASS")
H="$(awk -v n="$NATOMS0" -v v="$VOL" 'BEGIN {printf "%.12g", (3*64/(4*atan2(0,-1)*n/v))^(1/3)}')"

# run <name> <ranks> <nsteps> <input> <extra -var args...>
run() {
  local name="$1" np="$2" nsteps="$3" input="$4"; shift 4
  local log="$LOGS/${name}_np${np}.log"
  echo "  $name, $np rank(s), $nsteps steps ..." >&2
  (cd "$WORK" && "$MPIRUN" --oversubscribe -np "$np" "$LMP" -in "$BENCH/inputs/$input" \
     -var rep "$REP" -var nsteps "$nsteps" -var posdump "$WORK/pos_${name}_np${np}.txt" "$@" \
     -log "$log" -screen none) || { echo "bench_density: run $name np=$np failed, see $log" >&2; exit 1; }
}

# last timing block of a log: steps atoms loop pair(avg) neighs/atom %CPU-use
parse() {
  awk '/^Loop time of/ {loop=$4; procs=$6; steps=$9; atoms=$12}
       /^Pair +\|/ {split($0, f, "|"); pair=f[3]+0}
       /^Ave neighs\/atom/ {nb=$4}
       /CPU use with/ {cpu=$1}
       END {print steps, atoms, loop, pair, nb, cpu}' "$1"
}
diag() { grep '^BENCH_DIAG' "$1" | tail -1 | sed 's/^BENCH_DIAG //'; }
field() { echo "$1" | tr ' ' '\n' | awk -F= -v k="$2" '$1 == k {print $2}'; }

echo "bench_density: LMP=$LMP NSTEPS=$NSTEPS rhosum steps=$((NSTEPS * RHOSUM_FACTOR)) H=$H" >&2
LOAD_BEFORE="$(cut -d' ' -f1-3 /proc/loadavg)"
for np in $RANKS; do
  run lesph  "$np" "$NSTEPS" hypdiff_density.in -var data "$GLASS" -var grad lesph
  run sph    "$np" "$NSTEPS" hypdiff_density.in -var data "$GLASS" -var grad sph
  run rhosum "$np" "$((NSTEPS * RHOSUM_FACTOR))" sph_rhosum.in -var data "$WORK/glass_sph.data" -var H "$H"
done
LOAD_AFTER="$(cut -d' ' -f1-3 /proc/loadavg)"

# identical positions in every run: checksum of the id-sorted %.17g position dumps
REF_SUM=""
CHECK="identical"
for f in "$WORK"/pos_*.txt; do
  s="$(md5sum < "$f" | cut -d' ' -f1)"
  [ -z "$REF_SUM" ] && REF_SUM="$s"
  [ "$s" = "$REF_SUM" ] || CHECK="DIFFERENT ($(basename "$f"))"
done
NATOMS="$(awk 'NR == 4 {print $1}' "$(ls "$WORK"/pos_*.txt | head -1)")"

CPU="$(awk -F': ' '/^model name/ {print $2; exit}' /proc/cpuinfo)"
{
  echo "## density pass: pair hypdiff vs pair sph/rhosum"
  echo
  echo "- date: $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
  echo "- machine: $(nproc) cores (nproc), CPU: ${CPU:-unknown}; load average before/after: $LOAD_BEFORE / $LOAD_AFTER"
  echo "- LAMMPS: $("$LMP" -h | awk -F' - ' '/^Large-scale/ {print $2; exit}'), $("$LMP" -h | awk '/^Compiler:/ {sub(/^Compiler: /, ""); print; exit}')$(cd "$ROOT" && git rev-parse --short HEAD 2>/dev/null | sed 's/^/, project commit /')"
  echo "- command: \`$CMDLINE\` (LMP=${LMP/#$ROOT/<repo>}, binary md5 $(md5sum < "$LMP" | cut -c1-12), modified $(date -u -r "$LMP" '+%Y-%m-%d %H:%M UTC'))"
  echo "- particles: $NATOMS (glass_16.data replicated ${REP}x${REP}x${REP}); position checksum (md5 of id-sorted dumps, all runs): $REF_SUM, $CHECK"
  echo "- ours: \`pair_style hypdiff kernel wendland/c4 neighbors 64 gradient lesph|sph\`, fix hypdiff/fluid static no (cutoff auto, factor 1.3); rhosum: \`pair_style sph/rhosum 1\`, \`pair_coeff * * $H\` (H = (3*64/(4 pi n))^(1/3)); skin 0.3, no rebuilds during the timed run"
  echo "- times are wall-clock; us/particle-step = time / (particles x steps); Pair = avg over ranks of the Pair row of the timing breakdown; Loop = \"Loop time of\""
  echo
  echo "| ranks | run | steps | Pair [s] | Loop [s] | Pair us/particle-step | Loop us/particle-step | Pair ratio ours/rhosum | Loop ratio ours/rhosum | list neighs/atom | inside support: mean [min, max] | inside / list | N_eff min/max | CPU use |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
  for np in $RANKS; do
    read -r rs ra rl rp rnb rcpu < <(parse "$LOGS/rhosum_np${np}.log")
    rd="$(diag "$LOGS/rhosum_np${np}.log")"
    rpus="$(awk -v t="$rp" -v n="$ra" -v s="$rs" 'BEGIN {printf "%.4f", 1e6*t/(n*s)}')"
    rlus="$(awk -v t="$rl" -v n="$ra" -v s="$rs" 'BEGIN {printf "%.4f", 1e6*t/(n*s)}')"
    for name in lesph sph; do
      read -r s a l p nb cpu < <(parse "$LOGS/${name}_np${np}.log")
      d="$(diag "$LOGS/${name}_np${np}.log")"
      awk -v np="$np" -v name="$name" -v s="$s" -v a="$a" -v l="$l" -v p="$p" -v nb="$nb" \
          -v rp="$rpus" -v rl="$rlus" -v cm="$(field "$d" count_mean)" -v c0="$(field "$d" count_min)" \
          -v c1="$(field "$d" count_max)" -v cpu="$cpu" -v n0="$(field "$d" nngb_min)" -v n1="$(field "$d" nngb_max)" \
          'BEGIN {pu = 1e6*p/(a*s); lu = 1e6*l/(a*s);
                  printf "| %d | hypdiff gradient %s | %d | %.3f | %.3f | %.4f | %.4f | %.2f | %.2f | %.1f | %.2f [%d, %d] (r < 2h) | %.3f | %s / %s | %s |\n",
                         np, name, s, p, l, pu, lu, pu/rp, lu/rl, nb, cm, c0, c1, cm/nb, n0, n1, cpu}'
    done
    awk -v np="$np" -v s="$rs" -v l="$rl" -v p="$rp" -v nb="$rnb" -v pu="$rpus" -v lu="$rlus" \
        -v cm="$(field "$rd" inside_mean)" -v c0="$(field "$rd" inside_min)" -v c1="$(field "$rd" inside_max)" -v cpu="$rcpu" \
        'BEGIN {printf "| %d | sph/rhosum | %d | %.3f | %.3f | %.4f | %.4f | 1 | 1 | %.1f | %.2f [%d, %d] (r < H) | %.3f | - | %s |\n",
                       np, s, p, l, pu, lu, nb, cm, c0, c1, cm/nb, cpu}'
  done
  echo
  echo "CPU use: LAMMPS' \"% CPU use\" of the timed run (per rank); well below 100% means the ranks shared cores with other processes and the timings of that row are inflated."
  echo "Logs: bench/results/logs_density/ (written by the run, not committed). Inputs: bench/inputs/hypdiff_density.in, bench/inputs/sph_rhosum.in."
} > "$RESULTS/density_vs_rhosum.md"

sed -i "s|$ROOT|<repo>|g" "$LOGS"/*.log    # no machine paths in the logs
cat "$RESULTS/density_vs_rhosum.md"
[ "$CHECK" = "identical" ] || { echo "bench_density: positions differ between runs" >&2; exit 2; }

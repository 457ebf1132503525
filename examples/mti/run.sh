#!/bin/bash
# The MTI cases of README.md, one lmp after the other (each on NP ranks), then the growth-rate fit
# and plot.  bash run.sh [lmp] [nx] [tend/t_buoy] [np]
#   nx 16 (9216 particles, 128 neighbours): about 4 min per t_buoy on one core, 2.5 on two.
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
NX=${2:-16}
TEND=${3:-4}
NP=${4:-2}
OUT=${OUT:-out}
PY=${PY:-/usr/bin/python3}
mkdir -p $OUT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
glass=../hydrostatic/glass_8x9x8.data
[ $((NX % 16)) -eq 0 ] && glass=../hydrostatic/glass_16x9x16.data
run() {    # tag, then -var arguments
  local tag=$1; shift
  local t0=$(date +%s%N)
  mpirun -np $NP --oversubscribe $LMP -in in.mti -var nx $NX -var glass $glass -var tend $TEND \
    -var out $OUT -var tag $tag "$@" -log $OUT/$tag.log -screen none
  echo "WALL tag=$tag seconds=$(( ($(date +%s%N) - t0) / 1000000000 )) np=$NP"
  grep -h "^RESULT" $OUT/$tag.log
}
{
run case1_lesph_recon
run sph_norecon -var gradient sph -var recon no
run sph_recon -var gradient sph -var recon yes
if [ "$ALL" = 1 ]; then
  run case2_full_seed -var seed full
  run case4_tau10 -var taufac 10 -var tend $((2 * TEND))
  run case5_iso_held -var conduction iso -var hold 1
fi
$PY fit_growth.py $OUT/*.hist --png $OUT/growth.png
} | tee $OUT/summary_nx$NX.txt

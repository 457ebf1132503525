#!/bin/bash
# Runs the hydrostatic-atmosphere cases one after the other (one lmp at a time) and collects
# the HIST/RESULT lines in out/summary_nx<NX>.txt.
#   bash run.sh [lmp] [nx] [tend]        the five cases of the README table
#   EXTRA=1 bash run.sh [lmp] [nx] [tend]   also the checks of the README notes
# nx 8: 1.5-2.5 min a case (4 min with 128 neighbours and conduction) on one core.
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
NX=${2:-8}
TEND=${3:-8.660254037844386}
mkdir -p out
run() {   # tag, end time, then -var arguments
  local tag=$1 tend=$2; shift 2
  $LMP -in in.hydrostatic -var nx $NX -var tend $tend -var tag $tag "$@" -log out/$tag.log -screen none
  grep -h "^HIST\|^RESULT" out/$tag.log
}
{
for c in "sph no 0" "sph yes 0" "lesph no 0" "lesph yes 0" "lesph yes 1"; do
  set -- $c
  run hs_nx${NX}_$1_recon$2_c$3_n64 $TEND -var gradient $1 -var recon $2 -var conduct $3
done
if [ "$EXTRA" = 1 ]; then
  run hs_nx${NX}_lesph_reconyes_c1_n64_a0 $TEND -var gradient lesph -var recon yes -var conduct 1 -var alpha 0
  run hs_nx${NX}_sph_reconyes_c1_n64 $TEND -var gradient sph -var recon yes -var conduct 1
  run hs_nx${NX}_lesph_reconyes_c0_n128 $TEND -var gradient lesph -var recon yes -var nngb 128
  run hs_nx${NX}_lesph_reconyes_c1_n128 $TEND -var gradient lesph -var recon yes -var nngb 128 -var conduct 1
fi
} | tee out/summary_nx${NX}.txt

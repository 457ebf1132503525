#!/bin/bash
# The shipped LESPH glass examples/glass/glass_16_lesph.data (issue 21): examples/glass/glass_16.data
# (relaxed under the SPH force) relaxed three times in a row with in.relax under the LESPH hydro
# with the LESPH-optimised kernel of Wissing et al. (2025) at 64 neighbours
# (potentials/wissing_n64_lesph.kernel); ~1 min of one core per pass. Bitwise reproducible with
# the same binary. rms |f| at v = 0 after the passes: 2.59e-4, 1.50e-4, 1.20e-4 (the SPH glass
# under the same force: 3.3e-3).
#   bash relax_lesph.sh [lmp] [out]
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
OUT=${2:-out/glass_16_lesph.data}
K="file ../../potentials/wissing_n64_lesph.kernel"
mkdir -p out
prev=../glass/glass_16.data
for pass in 1 2 3; do
  $LMP -in in.relax -var gradient lesph -var nngb 64 -var kernel "$K" -var glass $prev \
    -var out out/glass_lesph_pass$pass.data -log out/relax_lesph_pass$pass.log -screen none
  grep '^RELAXED' out/relax_lesph_pass$pass.log
  prev=out/glass_lesph_pass$pass.data
done
cp $prev "$OUT"

#!/bin/bash
# Gresho vortex (issue 21): SPH and LESPH with reconstruction, each viscosity switch, n = 32, t = 1,
# on the shipped glass with Wendland C4 (the defaults), and LESPH on the LESPH glass with the
# LESPH-optimised kernel of Wissing et al. (2025). One run at a time, ~1 min each on one core.
#   bash run.sh [lmp]; then /usr/bin/python3 gresho_error.py --plot out/*.dump
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
mkdir -p out
for g in sph lesph; do
  for sw in balsara none gasoline2; do
    dx=""; [ $sw = gasoline2 ] && dx="d_alpha"
    $LMP -in in.gresho -var gradient $g -var switch $sw -var dumpx "$dx" -log out/gresho_${g}_$sw.log -screen none
    grep '^RESULT' out/gresho_${g}_$sw.log
  done
done
for sw in balsara none gasoline2; do
  dx=""; [ $sw = gasoline2 ] && dx="d_alpha"
  tag=gresho_n32_lesph_reconyes_${sw}_w64glass
  $LMP -in in.gresho -var switch $sw -var glass ../glass/glass_16_lesph.data -var dumpx "$dx" \
    -var kernel "file ../../potentials/wissing_n64_lesph.kernel" -var tag $tag -log out/$tag.log -screen none
  grep '^RESULT' out/$tag.log
done
/usr/bin/python3 gresho_error.py out/gresho_n32_*.dump

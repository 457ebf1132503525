#!/bin/bash
# Kelvin-Helmholtz growth (issue 21): SPH and LESPH with reconstruction, each viscosity switch,
# n = 48, t = 1.0 (~2-4 min each on one core, one at a time), against the linear rate of kh_linear.py.
#   bash run.sh [lmp]
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
mkdir -p out
for g in lesph sph; do
  for sw in balsara none gasoline2; do
    tag=kh_n48_${g}_reconyes_$sw
    $LMP -in in.kh -var gradient $g -var switch $sw -var tend 1.0 -log out/$tag.log -screen none
    grep '^RESULT' out/$tag.log
  done
done
/usr/bin/python3 kh_linear.py --k 6.283185307179586
/usr/bin/python3 kh_growth.py out/kh_n48_*.txt --t0 0.2 --t1 0.9 --sigma 1.659 --png out/kh_growth.png

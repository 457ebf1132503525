#!/bin/bash
# Runs the Alfven-wave convergence set one run after the other (one lmp at a time) and writes
# the L1 errors and slopes to out/alfven_summary.txt (alfven_error.py).
#   bash run.sh [lmp]            aligned and rotated, nx 16 32 64 (LESPH, cleaning on): ~3 min
#   FULL=1 bash run.sh [lmp]     also aligned nx 128 (~20 s; rotated nx 128 would take ~20 min)
#   EXTRA=1 bash run.sh [lmp]    also the variants: gradient sph, clean no (aligned nx 16 32 64)
# Other -var settings can be passed in VARS, e.g. VARS="-var recon yes" bash run.sh
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
mkdir -p out
runs=()
run() {   # geom nx, then -var arguments
  local geom=$1 nx=$2; shift 2
  local log=out/alfven_${geom}_nx${nx}$(echo "$@" $VARS | tr -d ' -' | sed 's/var/_/g').log
  /usr/bin/time -f "WALL $geom nx=$nx $* : %e s" $LMP -in in.alfven -var geom $geom -var nx $nx \
    "$@" $VARS -log $log -screen none
  grep -h "^RESULT" $log
  runs+=("$(sed -n 's/^RESULT.* tag=\([^ ]*\).*/out\/\1.dump/p' $log)")
}
{
for nx in 16 32 64; do run aligned $nx; done
for nx in 16 32 64; do run rotated $nx; done
if [ "$FULL" = 1 ]; then
  run aligned 128
fi
if [ "$EXTRA" = 1 ]; then
  for nx in 16 32 64; do run aligned $nx -var gradient sph; done
  for nx in 16 32 64; do run aligned $nx -var clean no; done
fi
/usr/bin/python3 alfven_error.py "${runs[@]}" -o out/alfven_summary.txt > /dev/null
cat out/alfven_summary.txt
} 2>&1 | tee out/alfven_run.txt

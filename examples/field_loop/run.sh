#!/bin/bash
# Runs the field-loop advection with and without divergence cleaning (and with the fast-speed
# resistivity signal), one run after the other (one lmp at a time); prints the RESULT lines at
# one and two crossings and the LOOP lines of plot_field_loop.py, and writes
# out/loop_n<N>.png. Everything goes to out/loop_run_n<N>.txt as well.
#   bash run.sh [lmp] [n]          n = particles per unit length (default 32: 64 x 32 x 4)
#   EXTRA=1 bash run.sh [lmp] [n]  also on the glass (lattice glass, n a multiple of 8: 2n x n x 8),
#                                  with and without cleaning (resist_speed cross)
# Other -var settings can be passed in VARS, e.g. VARS="-var gradient sph" bash run.sh
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
N=${2:-32}
mkdir -p out
runs=()
SUF=$(echo $VARS | tr -d ' -' | sed 's/var/_/g')    # VARS="-var gradient sph" -> _gradientsph
{
cases="sc:yes:cross sc:no:cross sc:yes:fast"
[ "$EXTRA" = 1 ] && cases="$cases glass:yes:cross glass:no:cross"
for c in $cases; do
  set -- ${c//:/ }
  tag=loop_$1_n${N}_clean$2_$3${SUF}
  /usr/bin/time -f "WALL lattice=$1 n=$N clean=$2 resist_speed=$3 : %e s" $LMP -in in.field_loop \
    -var lattice $1 -var n $N -var clean $2 -var rspeed $3 -var tag $tag $VARS -log out/$tag.log -screen none
  grep -h "^LOOP_INIT\|^RESULT" out/$tag.log
  runs+=(out/$tag)
done
/usr/bin/python3 plot_field_loop.py "${runs[@]}" -o out/loop_n${N}${SUF}.png
} 2>&1 | tee out/loop_run_n${N}${SUF}.txt

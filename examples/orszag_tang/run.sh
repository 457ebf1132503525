#!/bin/bash
# Runs the Orszag-Tang vortex with and without divergence cleaning, one run after the other
# (one lmp at a time), writes out/ot_summary_n<N>.txt (ot_summary.py) and the plot
# out/ot_n<N>_t0.5.png (density at t = 0.5 with and without cleaning, div B and energy error).
#   bash run.sh [lmp] [n]        n = particles along x and y (default 32, slab 4 thick)
# Other -var settings can be passed in VARS, e.g. VARS="-var gradient sph" bash run.sh
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
N=${2:-32}
mkdir -p out
tags=()
SUF=$(echo $VARS | tr -d ' -' | sed 's/var/_/g')    # VARS="-var gradient sph" -> _gradientsph
{
for c in yes no; do
  tag=ot_n${N}_clean${c}${SUF}
  /usr/bin/time -f "WALL n=$N clean=$c : %e s" $LMP -in in.orszag_tang -var n $N -var clean $c \
    -var tag $tag $VARS -log out/$tag.log -screen none
  grep -h "^RESULT" out/$tag.log
  tags+=($tag)
done
/usr/bin/python3 ot_summary.py $(for t in "${tags[@]}"; do echo out/$t.txt; done) -o out/ot_summary_n${N}${SUF}.txt > /dev/null
cat out/ot_summary_n${N}${SUF}.txt
/usr/bin/python3 plot_orszag_tang.py $(for t in "${tags[@]}"; do echo out/${t}_tmap.dump; done) -o out/ot_n${N}${SUF}_t0.5.png
} 2>&1 | tee out/ot_run_n${N}${SUF}.txt

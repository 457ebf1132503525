#!/bin/bash
# Noise floor of issue 10 §1: bash run.sh [lmp]   (two runs at a time, ~3 min on 2 cores)
# Writes out/<tag>.txt per run and prints the tables (noise_table.py).
#   base_*   : the defaults (balsara yes, av_alpha 1, courant 0.4, wendland/c4), SPH / LESPH, recon no / yes, 64 / 128
#   nobal_*  : the same with balsara no (the setting that reaches <= 1e-3 with LESPH + recon at 128)
#   *_t10    : LESPH + recon and SPH + recon at 128, balsara no, to t = 10 t_cross (saturation)
#   shear_*  : a v_z = 0.01 sin(2 pi x/L) shear wave (the MTI seed's form): how much of it the setting damps
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
run() { $LMP -in in.noise -log none -screen none "$@"; }
for bal in yes no; do
  pre=base; [ $bal = no ] && pre=nobal
  for n in 64 128; do
    run -var balsara $bal -var gradient sph -var recon no -var nngb $n -var tag ${pre}_sph_recon_no_n$n &
    run -var balsara $bal -var gradient lesph -var recon no -var nngb $n -var tag ${pre}_lesph_recon_no_n$n &
    wait
    run -var balsara $bal -var gradient sph -var recon yes -var nngb $n -var tag ${pre}_sph_recon_yes_n$n &
    run -var balsara $bal -var gradient lesph -var recon yes -var nngb $n -var tag ${pre}_lesph_recon_yes_n$n &
    wait
  done
done
run -var balsara no -var gradient lesph -var recon yes -var nngb 128 -var tend 10 -var tag nobal_lesph_recon_yes_n128_t10 &
run -var balsara no -var gradient sph -var recon yes -var nngb 128 -var tend 10 -var tag nobal_sph_recon_yes_n128_t10 &
wait
run -var balsara yes -var gradient lesph -var recon yes -var nngb 128 -var seed 0.01 -var tag shear_lesph_recon_yes_n128_balsara_yes &
run -var balsara no -var gradient lesph -var recon yes -var nngb 128 -var seed 0.01 -var tag shear_lesph_recon_yes_n128_balsara_no &
wait
/usr/bin/python3 noise_table.py out/base_*.txt out/nobal_*.txt
for f in out/shear_*.txt; do
  awk -v f="$f" 'NR == 2 {a0 = $11} {t = $1; a = $11} END {printf "%s: shear-wave amplitude %.4e -> %.4e at t = %.2f (%.1f %% lost)\n", f, a0, a, t, 100 * (1 - a / a0)}' "$f"
done

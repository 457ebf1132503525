#!/bin/bash
# Issue 21: total energy of an LESPH MHD glass at rest (uniform field B = x-hat, P = 0.1, rho = 1,
# beta = 0.2, no wave), 1000 steps at 16, 32, 64 particles per wavelength, with the magnetic
# energy terms of before issue 21 (mhd_energy gdsph) and the exact ones (the default), on the
# shipped SPH glass with Wendland C4 and on the LESPH glass with the LESPH-optimised kernel.
# One run at a time (~17 s, 35 s, 80 s on one core). Writes out/rest_<tag>.log; summary:
#   /usr/bin/python3 rest_drift.py out/rest_*.log     (table, and out/rest_drift.png)
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
mkdir -p out
K="kernel file ../../potentials/wissing_n64_lesph.kernel"
run() {    # tag args...
  local tag=$1; shift
  $LMP -in in.alfven -var lattice glass -var amp 0 -var nsteps 1000 -var out out -var tag rest_$tag \
    -log out/rest_$tag.log -screen none "$@"
}
for nx in 16 32 64; do
  run c4_gdsph_nx$nx -var nx $nx -var extra "mhd_energy gdsph"
  run c4_exact_nx$nx -var nx $nx
  run w64lesphglass_exact_nx$nx -var nx $nx -var glass ../glass/glass_16_lesph.data -var extra "$K"
done

#!/bin/bash
# Noise of a uniform gas at rest, issue 21: LESPH + recon and SPH + recon, each viscosity switch
# (av_switch balsara | none | gasoline2), at 64 and 128 neighbours on the shipped SPH glass with
# Wendland C4 (the defaults), and at 64 on the LESPH glass (../glass/glass_16_lesph.data, made by
# relax_lesph.sh) with the LESPH-optimised kernel of Wissing et al. (2025); ~10-20 s a run, one at
# a time. Then: /usr/bin/python3 noise_table.py out/m_*.txt; /usr/bin/python3 plot_issue21.py
cd "$(dirname "$0")"
LMP=${1:-../../build/lmp}
K64="file ../../potentials/wissing_n64_lesph.kernel"
K128="file ../../potentials/wissing_n128_lesph.kernel"
LG=../glass/glass_16_lesph.data
mkdir -p out
nrun() { tag=$1; shift; $LMP -in in.noise -var out out -var tag $tag -log none -screen none "$@"; }
for n in 64 128; do
  for sw in balsara none gasoline2; do
    nrun m_sph_c4_${sw}_n$n -var gradient sph -var nngb $n -var extra "av_switch $sw"
    nrun m_lesph_c4_${sw}_n$n -var nngb $n -var extra "av_switch $sw"
  done
done
for sw in balsara none gasoline2; do
  nrun m_lesph_w64lg_${sw}_n64 -var nngb 64 -var kernel "$K64" -var glass $LG -var extra "av_switch $sw"
  nrun m_sph_c4lg_${sw}_n64 -var gradient sph -var nngb 64 -var glass $LG -var extra "av_switch $sw"
  nrun m_lesph_w128_${sw}_n128 -var nngb 128 -var kernel "$K128" -var extra "av_switch $sw"
done

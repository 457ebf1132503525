#!/usr/bin/env bash
# The package's headline in a few minutes on 2 cores (the README's example command):
#  1. the magneto-thermal instability, scaled down (examples/mti, nx 16: 9216 particles, 128
#     neighbours, 0.6 t_buoy), LESPH + reconstruction against plain SPH, one core each, side by side;
#  2. diffusion around a ring along a toroidal field (examples/ring, N 32) against its exact solution.
# Writes out/summary.md (growth rates against Balbus' 2/t_buoy, <B_z^2/B^2>, ring L1, wall times)
# and out/mti_growth.png, out/ring.png.
#   bash examples/headline/run.sh [LMP] [tend in t_buoy, default 0.6]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$here/../../build/lmp}
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
tend=${2:-0.6}
py=/usr/bin/python3
out=$here/out
mkdir -p "$out"
export LAMMPS_POTENTIALS="$here/../../potentials"
mti=$here/../mti
nx=${NX:-16}    # NX=8 for a quick look (nothing grows at 8 particles per wavelength)
glass=../hydrostatic/glass_16x9x16.data
[ "$nx" = 8 ] && glass=../hydrostatic/glass_8x9x8.data
t0=$(date +%s)
run_mti() {    # tag, then -var arguments; prints the wall time into out/<tag>.wall
  local tag=$1; shift
  local s=$(date +%s%N)
  (cd "$mti" && "$lmp" -in in.mti -var nx $nx -var glass $glass -var tend "$tend" -var out "$out" \
     -var tag "$tag" "$@" -log "$out/$tag.log" -screen none)
  echo $(( ($(date +%s%N) - s) / 1000000000 )) > "$out/$tag.wall"
}
echo "headline: MTI (LESPH + recon and SPH, nx $nx, to $tend t_buoy) and the ring, in $out"
run_mti mti_lesph_recon &
run_mti mti_sph -var gradient sph -var recon no &
wait
s=$(date +%s%N)
(cd "$here/../ring" && "$lmp" -in in.ring -var N 32 -var out "$out" -log "$out/ring.log" -screen none)
ring_wall=$(( ($(date +%s%N) - s) / 1000000000 ))
$py "$mti/fit_growth.py" "$out/mti_lesph_recon.hist" "$out/mti_sph.hist" --t1 0.17 --t2 "$tend" \
  --png "$out/mti_growth.png" --linear 1.60 > "$out/growth.txt"
ring_dump=$(ls -t "$out"/*.dump | head -1)
$py "$here/../ring/plot_ring.py" "$ring_dump" -o "$out/ring.png" > /dev/null
ringres=$(grep "^RESULT" "$out/ring.log")
val() { echo "$1" | tr ' ' '\n' | sed -n "s/^$2=//p"; }
{
  echo "# SPH-HYPDIFF headline"
  echo
  echo "Produced by \`bash examples/headline/run.sh\` on $(date -u +%Y-%m-%d) ($(nproc) cores), $(( $(date +%s) - t0 )) s in all."
  echo
  echo "## Magneto-thermal instability (examples/mti; README there for the set-up and the full cases)"
  echo
  echo "Seed dv_z = 0.01 c_s0 sin(2 pi x/L); E_kin of the unstable band in rho0 c_s0^2; Balbus (fast"
  echo "conduction): E_kin ~ exp(2 t/t_buoy); the local dispersion relation for this mode and kappa"
  echo "(tools/mti/mti_linear.py): 2 sigma t_buoy = 1.60. ekin_rate below: fitted 2 sigma t_buoy over 0.17-$tend t_buoy."
  echo
  echo "| variant | ekin_rate (2/t_buoy = 2) | E_kin(0) | E_kin(end) | <B_z^2/B^2> end | band contrast end | wall (s, 1 core) |"
  echo "|---|---|---|---|---|---|---|"
  for tag in mti_lesph_recon mti_sph; do
    g=$(grep "tag=$tag " "$out/growth.txt")
    echo "| $tag | $(val "$g" ekin_rate) | $(val "$g" ekin0) | $(val "$g" ekin_end) | $(val "$g" bz2_end) | $(val "$g" dTband_end) | $(cat "$out/$tag.wall") |"
  done
  echo
  echo "Plot: mti_growth.png (E_kin, <B_z^2/B^2> and the band's temperature contrast against t/t_buoy)."
  echo
  echo "Read with examples/mti/README.md: at this size LESPH + recon keeps the seed's motion and turns the"
  echo "field, where SPH's dissipation stops both (the paper's ordering); but the rise of E_kin is not yet"
  echo "the MTI's growth (an isotropic-conduction control rises almost alike, and the noise floor with the"
  echo "Balsara switch is 60 % of the seed's energy): the growth rate needs nx >= 32 (the paper: 64)."
  echo
  echo "## Field-aligned diffusion around a ring (examples/ring, N = 32, LESPH + recon)"
  echo
  echo "L1 against the exact solution $(val "$ringres" L1), heat outside the annulus $(val "$ringres" outside) of the initial excess,"
  echo "energy drift $(val "$ringres" drift), $(val "$ringres" steps) steps, $ring_wall s. Plot: ring.png."
} > "$out/summary.md"
cat "$out/summary.md"
echo "headline: wrote $out/summary.md, $out/mti_growth.png, $out/ring.png"

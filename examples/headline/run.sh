#!/usr/bin/env bash
# The package's headline in a few minutes on 2 cores (the README's example command):
#  1. the magneto-thermal instability's linear test, scaled down (examples/mti, nx 16: 9216 particles,
#     128 neighbours, to 1 t_buoy): the layer's growing eigenmode as the seed (1e-3 c_s0), LESPH +
#     reconstruction against plain SPH, one core each, side by side; the projected amplitude's rate
#     against the exact linear evolution of the same initial state (examples/mti/linear_test.py);
#  2. diffusion around a ring along a toroidal field (examples/ring, N 32) against its exact solution.
# Writes out/summary.md (rates against the exact ones, <B_z^2/B^2>, ring L1, wall times) and
# out/mti_linear.png, out/ring.png.
#   bash examples/headline/run.sh [LMP] [tend in t_buoy, default 1.0]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
lmp=${1:-$here/../../build/lmp}
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
tend=${2:-1.0}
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
run_mti mti_lesph_recon -var seed eigen -var eps 1e-3 &
run_mti mti_sph -var gradient sph -var recon no -var seed eigen -var eps 1e-3 &
wait
s=$(date +%s%N)
(cd "$here/../ring" && "$lmp" -in in.ring -var N 32 -var out "$out" -log "$out/ring.log" -screen none)
ring_wall=$(( ($(date +%s%N) - s) / 1000000000 ))
$py "$mti/linear_test.py" "$out/mti_lesph_recon.hist" "$out/mti_sph.hist" --t2 "$tend" \
  --label "LESPH + recon" --label "SPH" --png "$out/mti_linear.png" --json "$out/linear.json" > "$out/linear.txt"
ring_dump=$(ls -t "$out"/*.dump | head -1)
$py "$here/../ring/plot_ring.py" "$ring_dump" -o "$out/ring.png" > /dev/null
ringres=$(grep "^RESULT" "$out/ring.log")
val() { echo "$1" | tr ' ' '\n' | sed -n "s/^$2=//p"; }
{
  echo "# SPH-HYPDIFF headline"
  echo
  echo "Produced by \`bash examples/headline/run.sh\` on $(date -u +%Y-%m-%d) ($(nproc) cores), $(( $(date +%s) - t0 )) s in all."
  echo
  echo "## Magneto-thermal instability, the linear test (examples/mti; README there for the set-up and the full cases)"
  echo
  echo "Seed: the layer's growing eigenmode (every field, from tools/mti/mti_eigen.py), max |v_z| = 1e-3 c_s0."
  echo "Measured: the rate of the projected amplitude a = 2<v_z sgn(z) sin kx>_band (times 2: the E_kin rate,"
  echo "2 sigma t_buoy), fitted over the window; exact: the same fit to the exact linear evolution of the same"
  echo "initial state (the growing mode: 1.676). nx = $nx particles per wavelength."
  echo
  sed -n '/^| run /,$p' "$out/linear.txt"
  echo
  echo "Wall time (1 core each): LESPH + recon $(cat "$out/mti_lesph_recon.wall") s, SPH $(cat "$out/mti_sph.wall") s. Plot: mti_linear.png."
  echo
  echo "Read with examples/mti/README.md (the linear test at nx 16 and 32, and its dissipation budget): at 16"
  echo "particles per wavelength neither scheme reaches the exact rate. LESPH + recon keeps the mode and it"
  echo "grows, slowly: the scheme's damping at this resolution is of the order of the growth rate itself (at"
  echo "32 per wavelength it grows at 1.42-1.46 against 1.676). SPH does not grow at all: its projected"
  echo "amplitude changes sign within 0.3 t_buoy and oscillates, because a sheared SPH particle arrangement"
  echo "pushes back (the paper's ordering, for a reason beyond its viscosity)."
  echo
  echo "## Field-aligned diffusion around a ring (examples/ring, N = 32, LESPH + recon)"
  echo
  echo "L1 against the exact solution $(val "$ringres" L1), heat outside the annulus $(val "$ringres" outside) of the initial excess,"
  echo "energy drift $(val "$ringres" drift), $(val "$ringres" steps) steps, $ring_wall s. Plot: ring.png."
} > "$out/summary.md"
cat "$out/summary.md"
echo "headline: wrote $out/summary.md, $out/mti_linear.png, $out/ring.png"

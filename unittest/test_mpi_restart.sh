#!/usr/bin/env bash
# Rank-count agreement (1, 2, 4 MPI ranks) and restart continuation, with the built lmp.
#   test_mpi_restart.sh LMP DATA_DIR
set -u
lmp=$1
data=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cp "$data/glass_10.data" .
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
pass=0
fail=0
check() {    # name command...
  local name=$1
  shift
  if "$@" > "$name.out" 2>&1; then
    pass=$((pass + 1))
    echo "PASS $name"
  else
    fail=$((fail + 1))
    echo "FAIL $name"
    cat "$name.out"
  fi
}
for np in 1 2 4; do
  check "run_np$np" mpirun -np $np --oversubscribe "$lmp" -in "$here/inputs/fields.in" \
    -var tag np$np -log log.np$np -screen none
done
for np in 2 4; do
  # geometry is a fixed sum per particle: ranks change only the summation order
  check "static_np1_vs_np$np" python3 "$here/compare_dumps.py" static_np1.dump static_np$np.dump 1e-12
  # 40 steps of dynamics amplify round-off a little (measured ~1e-14)
  check "dynamic_np1_vs_np$np" python3 "$here/compare_dumps.py" dyn_np1.dump dyn_np$np.dump 1e-11
done
for np in 1 2; do
  check "restart_run_np$np" mpirun -np $np --oversubscribe "$lmp" -in "$here/inputs/restart.in" \
    -var tag np$np -log log.restart$np -screen none
  check "restart_continues_np$np" python3 "$here/compare_dumps.py" dyn_np$np.dump restarted_np$np.dump 1e-13
done
# a restart written on 2 ranks continues on 1
cp mid_np2.restart mid_x.restart
check "restart_np2_to_np1" mpirun -np 1 "$lmp" -in "$here/inputs/restart.in" -var tag x -log none -screen none
check "restart_np2_to_np1_agrees" python3 "$here/compare_dumps.py" dyn_np2.dump restarted_x.dump 1e-11
# ranks_and_restart NAME PREFIX RANK_TOL: inputs/NAME.in on 1, 2, 4 ranks writes PREFIXdyn_<tag>.dump
# and PREFIXmid_<tag>.restart; the dumps must agree to RANK_TOL, and inputs/NAME_restart.in,
# continuing the restart, must reproduce the dump to 1e-14
ranks_and_restart() {
  local name=$1 prefix=$2 rank_tol=$3
  for np in 1 2 4; do
    check "${name}_np$np" mpirun -np $np --oversubscribe "$lmp" -in "$here/inputs/$name.in" \
      -var tag np$np -log none -screen none
  done
  for np in 2 4; do
    check "${name}_np1_vs_np$np" python3 "$here/compare_dumps.py" ${prefix}dyn_np1.dump \
      ${prefix}dyn_np$np.dump "$rank_tol"
  done
  for np in 1 2; do
    check "${name}_restart_np$np" mpirun -np $np --oversubscribe "$lmp" \
      -in "$here/inputs/${name}_restart.in" -var tag np$np -log none -screen none
    check "${name}_restart_continues_np$np" python3 "$here/compare_dumps.py" ${prefix}dyn_np$np.dump \
      ${prefix}restarted_np$np.dump 1e-14
  done
}
# fix hypdiff/diffusion (static): u and the flux d2_flux_u
ranks_and_restart diffusion d 1e-12
# pair_style hypdiff/hydro + KDK with adaptive step; 30 dynamic steps amplify the
# summation-order round-off of the ranks
ranks_and_restart hydro h 1e-10
# hydro + a conduction channel on a subgroup, summing over the hydro's pairs (pairs auto = shared:
# ghost sides reverse-communicated); the channel's flux restored on restart
ranks_and_restart hydro_cond c 1e-10
# the same with pairs fused (the channel a module of the hydro's pair loop): the predicted flux and
# its step restored on restart
ranks_and_restart hydro_fused f 1e-10
# pair_style hypdiff/hydro mhd yes: B and psi evolved by the fluid's registry, restored on restart
ranks_and_restart mhd m 1e-10
# av_switch gasoline2: the per-particle alpha and the last shock indicator restored on restart
ranks_and_restart hydro_av a 1e-10
# cutoff auto growing during a run (a blast): the growth happens, at the same steps on every
# rank count (the neighbour machinery and the ghost cutoff are re-initialised on all ranks)
for np in 1 2 4; do
  check "hydro_grow_np$np" mpirun -np $np --oversubscribe "$lmp" -in "$here/inputs/hydro_grow.in" \
    -var tag np$np -log log.grow$np -screen none
done
check "hydro_grow_happened" grep -q "cutoff grown" log.grow1
for np in 2 4; do
  check "hydro_grow_np1_vs_np$np" python3 "$here/compare_dumps.py" ggrow_np1.dump ggrow_np$np.dump 1e-10
  check "hydro_grow_same_growths_np$np" bash -c "g1=\$(grep GROWTHS log.grow1); [ -n \"\$g1\" ] && [ \"\$g1\" = \"\$(grep GROWTHS log.grow$np)\" ]"
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

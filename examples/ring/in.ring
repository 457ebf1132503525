# Diffusion around a ring (paper §3.2, tests.md §2; Parrish & Stone 2005, Talbot et al. 2025):
# u = 12 on 0.5 < r < 0.7, |phi| < pi/12, u = 10 elsewhere, on a static planar glass N x N x 16
# over [-1,1]^2, diffusing only along the toroidal field b = phi-hat (r < 0.95; B = 0 outside,
# where D = 0). kappa_par = 0.01, kappa_perp = 0, tau = 0.1, t = 10.
#   lmp -in in.ring -var N 64 -var gradient lesph -var recon yes
variable glass    index ../glass/glass_16.data   # unit-spacing periodic tile (16^3)
variable N        index 64           # particles across [-1,1] (a multiple of 16)
variable gradient index lesph        # sph | lesph
variable recon    index yes
variable dtensor  index harmonic     # harmonic: the pair conductance (Eq. 8), mean, own: D_i
variable nngb     index 64
variable kappa    index 0.01
variable tau      index 0.1
variable mode     index hyperbolic   # hyperbolic | parabolic (explicit baseline, tau -> 0)
variable tend     index 10.0
variable courant  index 0.3
variable cpar     index 0.4          # courant_parabolic (parabolic mode, and the stiff regime of hyperbolic)
variable alpha    index -1           # < 0: the fix default (1 with recon, 0.5 without, 0 parabolic)
variable fextra   index ""           # more fix hypdiff/diffusion keywords (e.g. "vdiss kappa diss_select extrema")
variable out      index out
variable tag      index ring_N${N}_${gradient}_recon${recon}_${dtensor}_n${nngb}_tau${tau}_${mode}

units lj
atom_style atomic
atom_modify map array
boundary p p p
read_data ${glass}
variable side equal 32.0/${N}      # the tile's side: 16 spacings of 2/N
change_box all x final 0 ${side} y final 0 ${side} z final 0 ${side} remap units box
variable rep equal ${N}/16
replicate ${rep} ${rep} 1
change_box all x final -1 1 y final -1 1 remap units box
mass 1 $(8.0/v_N^3)
neighbor 0.0 bin

fix fluid all hypdiff/fluid static yes
fix Bfield all property/atom d2_B 3 ghost yes
pair_style hypdiff neighbors ${nngb} gradient ${gradient}
pair_coeff * *
variable r     atom sqrt(x*x+y*y)
variable uinit atom "10.0 + 2.0*(v_r > 0.5)*(v_r < 0.7)*(abs(atan2(y,x)) < PI/12.0)"
variable bx    atom "-1.0e-4*y/(v_r+1.0e-30)*(v_r < 0.95)"
variable by    atom "1.0e-4*x/(v_r+1.0e-30)*(v_r < 0.95)"
set group all d_u v_uinit
set group all d2_B[1] v_bx
set group all d2_B[2] v_by

if "${alpha} < 0" then "variable akw string ''" else "variable akw string 'diss_alpha ${alpha}'"
if "${mode} == parabolic" then &
  "fix diff all hypdiff/diffusion kappa_par ${kappa} kappa_perp 0 mode parabolic align field B recon ${recon} dtensor ${dtensor} courant ${courant} courant_parabolic ${cpar} ${akw} ${fextra}" &
else &
  "fix diff all hypdiff/diffusion kappa_par ${kappa} kappa_perp 0 tau ${tau} align field B recon ${recon} dtensor ${dtensor} courant ${courant} courant_parabolic ${cpar} ${akw} ${fextra}"
if "${mode} == parabolic" then "compute err all hypdiff/error u ring kappa_par ${kappa} mode parabolic images 1" &
  else "compute err all hypdiff/error u ring kappa_par ${kappa} tau ${tau} images 1"
# heat outside the annulus, as a fraction of the initial excess (prototype-findings §3.2)
variable outside atom "((v_r <= 0.5) || (v_r >= 0.7))*mass*(d_u - 10.0)"
compute outside all reduce sum v_outside

run 0 post no
variable e0 equal $(f_diff[2]:%.17g)
variable excess0 equal f_diff[2]-10.0*mass[1]*atoms
variable excess0 equal ${excess0}
variable nsteps equal ceil(${tend}/f_diff)
variable dt equal ${tend}/${nsteps}
timestep ${dt}
thermo_style custom step time f_diff[1] f_diff[2] f_diff[3] f_diff[4] c_err[1] c_err[2] c_err[3]
thermo_modify format float %.10g
thermo $(ceil(v_nsteps/5))
shell mkdir ${out}
timer sync
run ${nsteps}
print "RESULT test=ring tag=${tag} particles=$(atoms) nngb=${nngb} steps=${nsteps} dt=${dt} L1=$(c_err[1]:%.6e) L2=$(c_err[2]:%.6e) Linf=$(c_err[3]:%.6e) energy=$(f_diff[2]:%.15e) drift=$((f_diff[2]-v_e0)/v_e0:%.3e) umin=$(f_diff[3]:%.8f) umax=$(f_diff[4]:%.8f) outside=$(c_outside/v_excess0:%.4f)"
write_dump all custom ${out}/${tag}.dump id x y z d_u c_err modify sort id

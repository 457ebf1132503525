# in.alfven -var glass FILE: the glass (spacing 1, periodic cube of side n) scaled to spacing
# s = 1/nx and replicated nx/n times along x: box 1 x (n s) x (n s) (geom aligned only)
if "${geom} != aligned" then "print 'glass needs geom aligned'" "quit 1"
read_data ${glass}
variable ng equal $(round(lx))
variable nrep equal ${nx}/${ng}
if "$(v_nrep*v_ng) != ${nx}" then "print 'glass: nx = ${nx} must be a multiple of the glass side ${ng}'" "quit 1"
if "${nrep} > 1" then "replicate ${nrep} 1 1"
change_box all x final 0 1 y final 0 $(v_ng*v_s) z final 0 $(v_ng*v_s) remap units box

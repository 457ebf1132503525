# Convert a LAMMPS "Atoms # atomic" data file into "Atoms # sph" with the
# coordinate columns copied verbatim (text, no re-formatting), so both atom
# styles read bit-identical positions.  Columns written per atom:
#   atom-ID atom-type rho esph cv x y z [ix iy iz]
# with rho = 1, esph = 0, cv = 1 (placeholders: pair sph/rhosum overwrites rho).
# The Velocities section is dropped (the benchmark does not integrate).
# usage: awk -f atomic_to_sph.awk in.data > out.data
/^[A-Z][A-Za-z]*( |$)/ && NR > 1 {
  section = $1
  if (section == "Atoms") { print "Atoms # sph"; next }
  if (section == "Velocities") { skip = 1; next }
  skip = 0
}
skip { next }
section == "Atoms" && NF >= 5 {
  line = $1 " " $2 " 1.0 0.0 1.0 " $3 " " $4 " " $5
  for (k = 6; k <= NF; ++k) line = line " " $k
  print line
  next
}
{ print }

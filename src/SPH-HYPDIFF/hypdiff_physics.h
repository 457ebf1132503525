/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: what a physics style tells fix hypdiff/fluid.

   The fluid integrates a registry of evolved per-atom fields (u, and what the scene declares:
   B and psi with MHD, later cosmic-ray energy, ...). A physics style (a pair style or a fix)
   declares the fields it evolves with FixHypDiffFluid::declare_field() when it is defined, and
   implements this interface: the fluid finds it by a cast to this interface only (it knows no
   concrete physics class) and asks it for the rates of the last force evaluation and for its
   step limit. No LAMMPS header: the interface is plain C++.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_PHYSICS_H
#define LMP_HYPDIFF_PHYSICS_H

#include <limits>
#include <string>

namespace HypDiff {

class FluidPhysics {
 protected:
  // never deleted through this interface (the styles are LAMMPS objects, whose destructors may
  // throw): protected and non-virtual
  ~FluidPhysics() = default;

 public:
  // d(field)/dt of the last force evaluation for local atoms (ncomp values per atom, contiguous),
  // or nullptr when this style does not drive the field 'name'
  virtual const double *field_rate(const std::string & /*name*/) const { return nullptr; }
  // the largest stable step of this style on this rank (the fluid reduces over ranks); inf if none
  virtual double step_limit_local() const { return std::numeric_limits<double>::infinity(); }
  // the adiabatic index of the gas this style defines (0: it defines no equation of state)
  virtual double gas_gamma() const { return 0.0; }
};

}    // namespace HypDiff

#endif

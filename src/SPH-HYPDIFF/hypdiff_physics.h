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

// What fix hypdiff/fluid asks of the neighbour engine (pair_style hypdiff and the styles derived
// from it): its cutoff and the growth of cutoff auto, and its coverage of the type pairs. The
// fluid knows the engine through this interface only (it includes no engine header; the engine
// reads the state it owns through FixHypDiffFluid).
class NeighbourEngine {
 protected:
  ~NeighbourEngine() = default;

 public:
  virtual double neighbour_cutoff() const = 0;
  virtual int neighbour_cutoff_growths() const = 0;
  virtual double largest_support() const = 0;
  // cutoff auto: the density pass found the largest support near the cutoff's margin
  virtual bool cutoff_growth_pending() const = 0;
  // grows the cutoff now (at a reneighbouring, before the atoms migrate); false if it cannot
  virtual bool grow_neighbour_cutoff() = 0;
  virtual void clear_cutoff_growth() = 0;
  // error naming the first pair of atom types that does not reach the engine
  virtual void check_type_pairs() const = 0;
};

}    // namespace HypDiff

#endif

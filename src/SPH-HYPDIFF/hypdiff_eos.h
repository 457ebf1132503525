/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: the ideal-gas equation of state, one definition for every style (hydro forces,
   MHD signal speeds, the diffusion's Eq. 12 dissipation speed). Header-only pure functions.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_EOS_H
#define LMP_HYPDIFF_EOS_H

#include "hypdiff_inline.h"

#include <algorithm>
#include <cmath>

namespace HypDiff {

// P = (gamma - 1) rho u
HYPDIFF_PAIR_INLINE double ideal_gas_pressure(double rho, double u, double gamma) { return (gamma - 1.0) * rho * u; }
// c_s = sqrt(gamma (gamma - 1) u), 0 for u <= 0 (the styles report u <= 0 themselves)
HYPDIFF_PAIR_INLINE double ideal_gas_sound_speed(double u, double gamma)
{
  return std::sqrt(gamma * (gamma - 1.0) * std::max(u, 0.0));
}

}    // namespace HypDiff

#endif

/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: physics modules of the hydro's pair loop (issue 22). No LAMMPS header.

   pair_style hypdiff/hydro visits each interacting pair once (r < max(H_i, H_j)). At
   each visit it computes the pair's geometry and state once (PairVisit: r_ij, the kernel
   slopes, the pair gradient gbar, v_ij, the masses and densities) and hands it to its own
   terms (pressure, viscosity, MHD) and then to the scene's optional module. A module is a type:
     NACC                       per-atom sums it collects over its pairs (local + ghost atoms,
                                zeroed before the loop, ghosts' parts reverse-communicated);
     pair(visit, terms, acc_i, acc_j)
                                adds its force on i (the force on j is the exact negative) and
                                du/dt of both sides to terms, and its sums of both sides to
                                acc_i[0..NACC), acc_j[0..NACC);
     PARTS                      true: the loop forms gbar from its one-sided parts
                                (pair_gradient_parts) and hands them to the module;
     step_limit(acc_i, h_i, courant)
                                its explicit step limit of atom i from its sums (inf if none).
   The hydro's loop is a template over the module type: NoModule (no module declared) compiles to
   nothing, so a scene pays only for what it declares; the loop instance is chosen once, at init.
   ModulePack<A, B> runs two modules in one visit.
   A new module is its header, one line in the hydro's keyword parser and one in its instance
   table (pair_hypdiff_hydro.cpp, "modules"), its doc and its tests.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_MODULE_H
#define LMP_HYPDIFF_MODULE_H

#include "hypdiff_geometry.h"
#include "hypdiff_inline.h"

#include <limits>

namespace HypDiff {

// One visit of a pair (i, j), i local, j local or ghost; r_ij = x_i - x_j, v_ij = v_i - v_j.
struct PairVisit {
  Vec3 rij;
  double r;
  double wi, wj;    // half kernel slopes: W'(r, h_i)/(2r), W'(r, h_j)/(2r) (<= 0); the plain
                    // symmetric kernel gradient grad_i Wbar = (wi + wj) r_ij
  Vec3 gbar;        // the antisymmetric pair gradient of the hydro (SPH or LESPH)
  double hbar;      // (h_i + h_j)/2
  Vec3 vij;         // velocity difference of the force pass's (predicted) state
  double mi, mj, rhoi, rhoj;
  int i, j;         // the atoms (local i; j local or ghost): a module's own per-atom inputs
  // the one-sided parts of gbar, C_i r_ij and C_j r_ij (r_ij with SPH), for a module with
  // PARTS = true (nullptr otherwise): gbar = wi Ci_r + wj Cj_r, C_i grad_i W(h_i) = 2 wi Ci_r
  const PairGradientParts *parts;
};

// What a module's pair function adds for both sides of one visit.
struct PairTerms {
  Vec3 f_i = Vec3::Zero();    // m_i dv_i/dt from this pair (j gets -f_i: momentum exact)
  double du_i = 0.0, du_j = 0.0;
};

// The absent module: no sums, no pair term, no step limit. Its calls compile to nothing.
struct NoModule {
  static constexpr int NACC = 0;
  static constexpr bool PARTS = false;    // the visit carries gbar's one-sided parts
  HYPDIFF_PAIR_INLINE void pair(const PairVisit &, PairTerms &, double *, double *) const {}
  double step_limit(const double *, double, double) const { return std::numeric_limits<double>::infinity(); }
};

// Two modules in one loop (e.g. the physical viscosity and a fused diffusion channel): each
// pair visit calls A then B with the same visit and terms; their sums sit side by side in each
// atom's record (A's at [0, A::NACC), B's at [A::NACC, NACC)); the step limit is the smaller.
// The pack is itself a module, so a third one packs again.
template <class A, class B> struct ModulePack {
  static constexpr int NACC = A::NACC + B::NACC;
  static constexpr int OFFSET_B = A::NACC;    // where B's sums start in an atom's record
  static constexpr bool PARTS = A::PARTS || B::PARTS;
  A a;
  B b;
  HYPDIFF_PAIR_INLINE void pair(const PairVisit &p, PairTerms &t, double *acc_i, double *acc_j) const
  {
    a.pair(p, t, acc_i, acc_j);
    b.pair(p, t, acc_i + OFFSET_B, acc_j + OFFSET_B);
  }
  double step_limit(const double *acc_i, double h_i, double courant) const
  {
    const double la = a.step_limit(acc_i, h_i, courant), lb = b.step_limit(acc_i + OFFSET_B, h_i, courant);
    return la < lb ? la : lb;
  }
};

}    // namespace HypDiff

#endif

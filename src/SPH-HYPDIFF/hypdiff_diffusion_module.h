/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: a hyperbolic diffusion channel of u as a module of the hydro's pair loop
   (hypdiff_module.h; fix hypdiff/diffusion pairs fused, issue 22). No LAMMPS header.

   At the force evaluation of step n+1 (positions x^{n+1}, the fluid's predicted state u~) the
   module adds, for each pair once (both sides; the ghosts' sides reverse-communicated):
     du/dt   Eq. 6 with the predicted flux F~ = kick(F^{n+1/2}, G^n, dt/2) and Eq. 11 with u~ and
             its reconstruction gradient grad u~ (channel_pair_rate, hypdiff_diffusion.h: the
             fix's own passes use the same function);
     G^{n+1} the Eq. 8 sum of u~ (conduction_pair_both), 3 per atom in the module's sums.
   The per-atom inputs (F~, grad u~, the Eq. 12 speed, D, tau, 1/rho) are prepared by the fix
   before the loop (FusedChannel::fused_prepare, their ghosts sent in one forward comm); the fix
   kicks F with G in its initial_integrate/final_integrate, and fix hypdiff/fluid integrates u with
   the hydro's du/dt, which includes the module's.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_DIFFUSION_MODULE_H
#define LMP_HYPDIFF_DIFFUSION_MODULE_H

#include "hypdiff_diffusion.h"
#include "hypdiff_module.h"

#include <limits>

namespace HypDiff {

// The per-atom record the module reads (local + ghost), one per atom so that a pair loads two
// cache lines of j instead of one from each of seven arrays
struct ChannelRecord {
  enum {
    F = 0,         // F~ (3)
    GRAD = 3,      // grad u~ (3)
    VDISS = 6,     // Eq. 12 speed
    TAU = 7,
    B = 8,         // D: b (3), kpar, kperp
    KPAR = 11,
    KPERP = 12,
    INV_RHO = 13,
    U = 14,        // u~
    IN_GROUP = 15, // 1 in the fix's group, else 0
    SIZE = 16,
    COMM = 13      // what the forward comm sends: F~ .. D (the rest is known on every rank)
  };
};

struct DiffusionChannel {
  static constexpr int NACC = 3;        // G_i = (rho D.grad u~)_i, the Eq. 8 sum
  static constexpr bool PARTS = true;   // Eq. 8 needs C_i grad_i W(h_i) and C_j grad_j W(h_j)
  const double *rec = nullptr;          // ChannelRecord::SIZE per atom, local + ghost (the fix's)
  ChannelPairRules rules;
  PairTensorRule tensor_rule = PairTensorRule::HARMONIC;
  bool volume_j = true, diss_kernel = true;
  bool isotropic_harmonic = false;    // every D is kperp I (align isotropic) and the rule HARMONIC
  double epsilon = 0.01;
  // the jump clamp's statistics (the fix's output elements 6, 7): each pair is visited once over
  // the ranks, so it counts its two sides, as the shared passes do; the fix's, zeroed before
  // the loop (a pointer: the module is a const value in the loop)
  JumpCount *count = nullptr;

  static DiffusionTensor tensor(const double *a)
  {
    DiffusionTensor D;
    D.b = Vec3(a[ChannelRecord::B], a[ChannelRecord::B + 1], a[ChannelRecord::B + 2]);
    D.kpar = a[ChannelRecord::KPAR], D.kperp = a[ChannelRecord::KPERP];
    return D;
  }

  HYPDIFF_PAIR_INLINE void pair(const PairVisit &p, PairTerms &t, double *acc_i, double *acc_j) const
  {
    using R = ChannelRecord;
    const double *a = rec + static_cast<size_t>(p.i) * R::SIZE, *b = rec + static_cast<size_t>(p.j) * R::SIZE;
    if (a[R::IN_GROUP] * b[R::IN_GROUP] == 0.0) return;
    const double wri = 2.0 * p.wi, wrj = 2.0 * p.wj;    // W'(r, h)/r of both sides
    const Vec3 gfi = wri * p.parts->Ci_r;               // C_i grad_i W(h_i)
    const Vec3 gfj = (-wrj) * p.parts->Cj_r;            // C_j grad_j W(h_j)
    const double ii = a[R::INV_RHO], ij = b[R::INV_RHO];
    const PairDensities dens = pair_densities(p.rhoi, p.rhoj, ii, ij);
    const ChannelSide si{a[R::U], Vec3(a[R::F], a[R::F + 1], a[R::F + 2]), a + R::GRAD, a[R::VDISS], a[R::TAU]};
    const ChannelSide sj{b[R::U], Vec3(b[R::F], b[R::F + 1], b[R::F + 2]), b + R::GRAD, b[R::VDISS], b[R::TAU]};
    const Vec3 gui(a[R::GRAD], a[R::GRAD + 1], a[R::GRAD + 2]);
    const DiffusionTensor Di = tensor(a), Dj = tensor(b);
    const double q = channel_pair_rate<true>(
        rules, dens, p.rij, p.gbar, si, sj, gui, [&]() __attribute__((always_inline)) { return gfi; },
        [&]() __attribute__((always_inline)) {
          return eq11_geometry(diss_kernel, p.rij, wri, wrj, p.gbar, p.hbar, epsilon);
        },
        [&]() __attribute__((always_inline)) -> const DiffusionTensor & { return Di; },
        [&]() __attribute__((always_inline)) -> const DiffusionTensor & { return Dj; }, 2.0, *count);
    t.du_i += p.mj * q;
    t.du_j -= p.mi * q;
    // Eq. 8 of u~: G^{n+1}
    const double du = b[R::U] - a[R::U];
    const double Vj = p.mj * (volume_j ? ij : ii), Vi = p.mi * (volume_j ? ii : ij);
    Vec3 Gi, Gj;
    if (isotropic_harmonic)
      conduction_pair_both_isotropic(Di.kperp, Dj.kperp, p.rhoi, p.rhoj, Vj, Vi, du, gfi, gfj, Gi, Gj);
    else
      conduction_pair_both(Di, Dj, p.rhoi, p.rhoj, Vj, Vi, du, gfi, gfj, tensor_rule, Gi, Gj);
    acc_i[0] += Gi(0), acc_i[1] += Gi(1), acc_i[2] += Gi(2);
    acc_j[0] += Gj(0), acc_j[1] += Gj(1), acc_j[2] += Gj(2);
  }
  // the channel's step limit is the fix's (computed per atom before the loop)
  double step_limit(const double *, double, double) const { return std::numeric_limits<double>::infinity(); }
};

// What the hydro asks of the style that owns a fused channel (fix hypdiff/diffusion pairs fused).
class FusedChannel {
 protected:
  ~FusedChannel() = default;

 public:
  // where the hydro's gradient pass writes grad u~ (3 per atom, local atoms), nullptr if the
  // channel needs no reconstruction gradient
  virtual double *fused_gradient_target() = 0;
  // after the gradient pass, before the pair loop: the per-atom inputs and their ghosts (one
  // forward comm), the channel's step limit; fills the module. corrected: the gradient pass
  // multiplied grad u~ by C_i
  virtual void fused_prepare(DiffusionChannel &module, const double *u_state, bool corrected) = 0;
  // after the pair loop and its reverse comm: the module's sums (NACC of them at acc + stride i
  // for local atom i: stride is the loop module's record, larger when a pack holds the channel)
  virtual void fused_finish(const double *acc, int stride) = 0;
};

}    // namespace HypDiff

#endif

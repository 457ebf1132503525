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

struct DiffusionChannel {
  static constexpr int NACC = 3;        // G_i = (rho D.grad u~)_i, the Eq. 8 sum
  static constexpr bool PARTS = true;   // Eq. 8 needs C_i grad_i W(h_i) and C_j grad_j W(h_j)
  // per-atom inputs, local + ghost (set by the fix before each loop)
  const int *mask = nullptr;
  int groupbit = 0;
  const double *u = nullptr;        // u~ (the hydro's force-pass state)
  const double *flux = nullptr;     // F~, 3 per atom
  const double *grad = nullptr;     // grad u~, 3 per atom (read with recon)
  const double *vdiss = nullptr;    // Eq. 12 speed
  const double *tau = nullptr;
  const double *dten = nullptr;     // b (3), kpar, kperp: 5 per atom
  const double *inv_rho = nullptr;
  ChannelPairRules rules;
  PairTensorRule tensor_rule = PairTensorRule::HARMONIC;
  bool volume_j = true, diss_kernel = true;
  double epsilon = 0.01;

  DiffusionTensor tensor(int i) const
  {
    const double *d = dten + 5 * static_cast<size_t>(i);
    DiffusionTensor D;
    D.b = Vec3(d[0], d[1], d[2]), D.kpar = d[3], D.kperp = d[4];
    return D;
  }

  HYPDIFF_PAIR_INLINE void pair(const PairVisit &p, PairTerms &t, double *acc_i, double *acc_j) const
  {
    const int i = p.i, j = p.j;
    if (!(mask[i] & groupbit) || !(mask[j] & groupbit)) return;
    const double wri = 2.0 * p.wi, wrj = 2.0 * p.wj;    // W'(r, h)/r of both sides
    const Vec3 gfi = wri * p.parts->Ci_r;               // C_i grad_i W(h_i)
    const Vec3 gfj = (-wrj) * p.parts->Cj_r;            // C_j grad_j W(h_j)
    const double ii = inv_rho[i], ij = inv_rho[j];
    const PairDensities dens = pair_densities(p.rhoi, p.rhoj, ii, ij);
    const ChannelSide si{u[i], Vec3(flux[3 * i], flux[3 * i + 1], flux[3 * i + 2]), grad + 3 * i, vdiss[i], tau[i]};
    const ChannelSide sj{u[j], Vec3(flux[3 * j], flux[3 * j + 1], flux[3 * j + 2]), grad + 3 * j, vdiss[j], tau[j]};
    const Vec3 gui = rules.reconstruct ? Vec3(grad[3 * i], grad[3 * i + 1], grad[3 * i + 2]) : Vec3(Vec3::Zero());
    JumpCount none;
    const double q = channel_pair_rate<false>(
        rules, dens, p.rij, p.gbar, si, sj, gui, [&]() { return gfi; },
        [&]() { return eq11_geometry(diss_kernel, p.rij, wri, wrj, p.gbar, p.hbar, epsilon); },
        [&]() { return tensor(i); }, [&]() { return tensor(j); }, 1.0, none);
    t.du_i += p.mj * q;
    t.du_j -= p.mi * q;
    // Eq. 8 of u~: G^{n+1}
    const double du = u[j] - u[i];
    const double Vj = p.mj * (volume_j ? ij : ii), Vi = p.mi * (volume_j ? ii : ij);
    Vec3 Gi, Gj;
    conduction_pair_both(tensor(i), tensor(j), p.rhoi, p.rhoj, Vj, Vi, du, gfi, gfj, tensor_rule, Gi, Gj);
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
  // after the pair loop and its reverse comm: the module's sums (NACC per atom, local atoms)
  virtual void fused_finish(const double *acc) = 0;
};

}    // namespace HypDiff

#endif

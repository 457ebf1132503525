/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: hyperbolic, field-aligned diffusion, physics.md Eqs 3, 6-8, 11-12, 15-16.
   Header-only pure functions: they sit in the pair loops of fix hypdiff/diffusion and are
   unit-tested without LAMMPS (unittest/test_diffusion.cpp).

   Conventions (as everywhere in the package): r_ij = x_i - x_j; grad_i W_ij(h) = W'(r,h) r_ij/r
   points from i to j; support H = 2h; u is the diffused quantity per unit mass; F its flux;
   G_i = (rho D.grad u)_i the parabolic flux with the sign removed, so the target flux is -G.
------------------------------------------------------------------------- */

#ifndef LMP_HYPDIFF_DIFFUSION_H
#define LMP_HYPDIFF_DIFFUSION_H

#include "hypdiff_eos.h"
#include "hypdiff_geometry.h"
#include "hypdiff_inline.h"
#include "hypdiff_limiter.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace HypDiff {

// Eq. 3: D = kpar b b + kperp (I - b b), stored as (b, kpar, kperp); b is a unit vector, or zero
// for an isotropic tensor (then D = kperp I).
struct DiffusionTensor {
  Vec3 b = Vec3::Zero();
  double kpar = 0.0, kperp = 0.0;
  // inline, not forced: forced into the fix's static pass A its tensor products made the pass
  // ~1.6x slower (bench_versions.sh, issue 22); the compiler inlines it where it pays
  Vec3 apply(const Vec3 &g) const { return kperp * g + ((kpar - kperp) * b.dot(g)) * b; }
};

// What D is where the field vanishes (|B| <= bmin): b-hat is undefined there.
enum class ZeroFieldRule {
  NONE,         // D = 0: no physical diffusion where there is no field (default)
  ISOTROPIC     // D = kpar I
};

// D_i from a field vector B (any magnitude; only its direction is used).
inline DiffusionTensor aligned_tensor(const Vec3 &B, double kpar, double kperp, double bmin,
                                      ZeroFieldRule rule)
{
  DiffusionTensor D;
  const double Bn = B.norm();
  if (Bn > bmin && Bn > 0.0) {
    D.b = B / Bn;
    D.kpar = kpar, D.kperp = kperp;
  } else if (rule == ZeroFieldRule::ISOTROPIC) {
    D.kpar = D.kperp = kpar;
  }
  return D;
}

inline DiffusionTensor isotropic_tensor(double kappa)
{
  DiffusionTensor D;
  D.kpar = D.kperp = kappa;
  return D;
}

// Eq. 8 pair tensor (fix keyword dtensor):
enum class PairTensorRule {
  HARMONIC,   // pair: the series conductance of the pair (default), below
  MEAN,       // mean: rho_i (D_i + D_j)/2, the paper's pair average taken literally
  OWN         // own:  rho_i D_i
};
// The largest eigenvalue of D: the diffusivity that sets the particle's wave speed and step.
HYPDIFF_PAIR_INLINE double tensor_magnitude(const DiffusionTensor &D) { return std::max(D.kpar, D.kperp); }

// The pair's conductivity tensor applied to g, the term K_ij.g of the target flux G_i = sum_j V_j
// (u_j - u_i) K_ij.g_ij (Eq. 8 with the density inside). With K = rho k (k = tensor_magnitude,
// the conductivity of the gas), HARMONIC is the pair average of the two directions with the
// magnitude of the harmonic mean of K_i, K_j:
//   K_ij = H (D_i/k_i + D_j/k_j)/2 = (rho_i K_j D_i + rho_j K_i D_j)/(K_i + K_j),
//   H = 2 K_i K_j/(K_i + K_j),
// the series conductance of two media (Cleary & Monaghan 1999 for SPH heat conduction). Where
// rho and k are the same on both sides it is rho (D_i + D_j)/2, the paper's choice (to
// round-off). Its eigenvalues stay <= 2 min(K_i, K_j), so particle i's flux target never
// carries more than twice its own conductivity: its wave speed and step limit stay its own.
// MEAN carries rho_i (k_i + k_j)/2, unbounded against K_i: with kappa changing by decades
// between neighbours the wave regime grows (tools/stability 4w); and where a dense cold gas
// meets a hot dilute one, the dense particle next to the jump claims a flux rho_dense kappa
// grad u that its dilute neighbours cannot supply, and goes negative (tools/stability 7).
// Across a pair with K_i = 0 (bzero none) HARMONIC gives 0: an insulator conducts nothing.
// The products rho_i K_j D_i.g overflow for conductivities near 1e154 (1e160 stopped a run with
// a NaN where OWN ran): where they do, the weights K_j/(K_i + K_j), K_i/(K_i + K_j) are formed
// first (harmonic_weights), so that HARMONIC is finite wherever OWN is. Only the overflowing
// pairs take that form: every other result is the same to the bit.
HYPDIFF_PAIR_INLINE void harmonic_weights(double Ki, double Kj, double &wi, double &wj)
{
  const double m = std::max(Ki, Kj);
  const double a = Ki / m, b = Kj / m, s = 1.0 / (a + b);
  wi = b * s, wj = a * s;    // K_j/(K_i + K_j), K_i/(K_i + K_j)
}
// The overflow paths of the HARMONIC rule (conductivities near 1e154): rare, kept out of the pair
// loops (inlined, their tensor products double the loops' code, which made the static passes
// ~1.6x slower, issue 22)
[[gnu::cold, gnu::noinline]] inline Vec3 harmonic_apply_weighted(const DiffusionTensor &Di, const DiffusionTensor &Dj,
                                                                double rhoi, double rhoj, double Ki, double Kj,
                                                                const Vec3 &g)
{
  double wi, wj;
  harmonic_weights(Ki, Kj, wi, wj);
  return Vec3((rhoi * wi) * Di.apply(g) + (rhoj * wj) * Dj.apply(g));
}
[[gnu::cold, gnu::noinline]] inline void harmonic_apply_both_weighted(const DiffusionTensor &Di,
                                                                     const DiffusionTensor &Dj, double rhoi,
                                                                     double rhoj, double Ki, double Kj,
                                                                     const Vec3 &gi, const Vec3 &gj, Vec3 &Kgi,
                                                                     Vec3 &Kgj)
{
  double wi, wj;
  harmonic_weights(Ki, Kj, wi, wj);
  const double ai = rhoi * wi, aj = rhoj * wj;
  Kgi = ai * Di.apply(gi) + aj * Dj.apply(gi);
  Kgj = aj * Dj.apply(gj) + ai * Di.apply(gj);
}

HYPDIFF_PAIR_INLINE Vec3 pair_conductivity_apply(const DiffusionTensor &Di, const DiffusionTensor &Dj,
                                    double rhoi, double rhoj, const Vec3 &g, PairTensorRule rule)
{
  switch (rule) {
    case PairTensorRule::OWN: return rhoi * Di.apply(g);
    case PairTensorRule::MEAN: return Vec3((0.5 * rhoi) * (Di.apply(g) + Dj.apply(g)));
    default: {
      const double Ki = rhoi * tensor_magnitude(Di), Kj = rhoj * tensor_magnitude(Dj);
      const double Ksum = Ki + Kj;
      if (!(Ksum > 0.0)) return Vec3::Zero();
      const Vec3 out = ((rhoi * Kj) * Di.apply(g) + (rhoj * Ki) * Dj.apply(g)) * (1.0 / Ksum);
      if (std::isfinite(out.sum())) return out;
      return harmonic_apply_weighted(Di, Dj, rhoi, rhoj, Ki, Kj, g);
    }
  }
}

// Both sides of a pair at once (the half pair list): K_ij.g_i and K_ji.g_j, the same numbers as
// two calls of pair_conductivity_apply with (i, j) swapped. HARMONIC's tensor is symmetric in
// i <-> j, so its weights are computed once.
HYPDIFF_PAIR_INLINE void pair_conductivity_apply_both(const DiffusionTensor &Di, const DiffusionTensor &Dj,
                                                      double rhoi, double rhoj, const Vec3 &gi,
                                                      const Vec3 &gj, PairTensorRule rule, Vec3 &Kgi,
                                                      Vec3 &Kgj)
{
  if (rule != PairTensorRule::HARMONIC) {
    Kgi = pair_conductivity_apply(Di, Dj, rhoi, rhoj, gi, rule);
    Kgj = pair_conductivity_apply(Dj, Di, rhoj, rhoi, gj, rule);
    return;
  }
  const double Ki = rhoi * tensor_magnitude(Di), Kj = rhoj * tensor_magnitude(Dj);
  const double Ksum = Ki + Kj;
  if (!(Ksum > 0.0)) {
    Kgi = Kgj = Vec3::Zero();
    return;
  }
  const double ci = rhoi * Kj, cj = rhoj * Ki, s = 1.0 / Ksum;
  Kgi = (ci * Di.apply(gi) + cj * Dj.apply(gi)) * s;
  Kgj = (cj * Dj.apply(gj) + ci * Di.apply(gj)) * s;
  if (std::isfinite(Kgi.sum() + Kgj.sum())) return;
  // the products overflow (conductivities near 1e154): the weights first
  harmonic_apply_both_weighted(Di, Dj, rhoi, rhoj, Ki, Kj, gi, gj, Kgi, Kgj);
}

// Eqs 15-16, one semi-implicit kick of the flux over dt_kick (half a step in the KDK scheme):
//   F' = [F - (dt/tau) G] / (1 + dt/tau),
// backward Euler in the relaxation term: unconditionally stable and monotone for any dt/tau
// (no overshoot of -G); tau <= 0 is the parabolic limit F' = -G.
inline double flux_kick(double F, double G, double dt_kick, double tau)
{
  if (!(tau > 0.0)) return -G;
  const double s = dt_kick / tau;
  return (F - s * G) / (1.0 + s);
}

// Eq. 12, the speed in the dissipation term. Readings (physics.md §2, prototype-findings §4):
enum class SpeedRule {
  MIN,       // (a) min(sqrt(kappa/tau), beta c_s)   (default)
  SOUND,     // (b) beta c_s
  SIGNAL,    // (c) sqrt(kappa/tau)  (Paper 1; unstable in the stiff limit)
  KAPPA      // (d) (a) capped at kappa/h: min(sqrt(kappa/tau), beta c_s, kappa/h), Owens's ChaNGa
             //     hypcond (physics.md Eq. 12, corrected reading; there sqrt(kappa/tau) = c_s): the
             //     numerical diffusivity alpha v h/2 never exceeds alpha kappa/2
};
HYPDIFF_PAIR_INLINE double signal_speed(double kappa, double tau)
{
  if (!(kappa > 0.0)) return 0.0;
  if (!(tau > 0.0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(kappa / tau);
}
// h: the particle's smoothing length (SpeedRule::KAPPA only)
inline double dissipation_speed(double kappa, double tau, double cs, double beta, SpeedRule rule,
                                double h = 0.0)
{
  switch (rule) {
    case SpeedRule::SOUND: return beta * cs;
    case SpeedRule::SIGNAL: return signal_speed(kappa, tau);
    case SpeedRule::KAPPA:
      return kappa > 0.0 && h > 0.0 ? std::min({signal_speed(kappa, tau), beta * cs, kappa / h}) : 0.0;
    default: return std::min(signal_speed(kappa, tau), beta * cs);
  }
}

// Eq. 12 along one pair (fix keyword diss_aligned yes): the waves of the hyperbolic system
// travel along r-hat at sqrt(r.D.r / (r^2 tau)), so that is the Kurganov-Tadmor speed of the pair
// direction; capped at the particle's isotropic Eq. 12 speed v_iso (whichever vdiss rule made it).
// Across a field with kappa_perp = 0 it is 0: the dissipation adds no transport the tensor does
// not have (the isotropic reading adds D_num ~ alpha v h / 2 in every direction, which erases the
// MTI layer's vertical temperature gradient, examples/hydrostatic). tau <= 0 (parabolic): v_iso
// wherever r.D.r > 0.
HYPDIFF_PAIR_INLINE double aligned_dissipation_speed(const DiffusionTensor &D, const Vec3 &rij, double r2,
                                        double tau, double v_iso)
{
  const double br = D.b.dot(rij);
  const double krr = D.kperp + (D.kpar - D.kperp) * (br * br / r2);
  if (!(krr > 0.0)) return 0.0;
  if (!(tau > 0.0)) return v_iso;
  return std::min(std::sqrt(krr / tau), v_iso);
}

// Eq. 6, one pair's flux-divergence term in du_i/dt: -m_j (F_i + F_j).gbar / (rho_i rho_j).
inline double flux_divergence_pair(double mj, double rhoi, double rhoj, const Vec3 &Fi,
                                   const Vec3 &Fj, const Vec3 &gbar)
{
  return -mj * (Fi + Fj).dot(gbar) / (rhoi * rhoj);
}

// Eq. 6 with the pair's harmonic-mean density (fix keyword pair_density harmonic, the default):
//   -m_j rho_h (f_i + f_j).gbar / (rho_i rho_j) = -m_j (F_i/rho_i + F_j/rho_j).gbar / rhobar,
// f = F/rho the flux per unit density (-D grad u in the parabolic limit), rho_h = 2 rho_i rho_j /
// (rho_i + rho_j), rhobar = (rho_i + rho_j)/2. Eq. 6 as written weights each flux by its own
// particle's density: F_j = rho_j f_j enters du_i/dt as V_j (rho_j/rho_i) f_j, so across a
// density jump of 1e3 the dilute particle receives its dense neighbour's conductivity x 1e3 and
// the explicit step is 1e3 too long for it (u < 0 in one step, tools/stability 7). The harmonic
// density is the series conductance of the pair (the Cleary & Monaghan 1999 mean of rho kappa
// for a uniform kappa): the weight of a neighbour is at most 2 V_j for either particle, as the
// Eq. 11 term's m_j/rhobar already is. Antisymmetric (energy conserving); where rho_i = rho_j
// it is Eq. 6; where rho varies smoothly it differs by O(|r_ij|^2).
inline double flux_divergence_pair_harmonic(double mj, double rhoi, double rhoj, const Vec3 &Fi,
                                            const Vec3 &Fj, const Vec3 &gbar)
{
  return -mj * (Fi / rhoi + Fj / rhoj).dot(gbar) / (0.5 * (rhoi + rhoj));
}
// the conjugate form (below) with the harmonic density
inline double flux_divergence_pair_conjugate_harmonic(double mj, double rhoi, double rhoj,
                                                      const Vec3 &Fi, const Vec3 &Fj,
                                                      const Vec3 &gi, const Vec3 &gj)
{
  return -mj * (Fi.dot(gi) / rhoi + Fj.dot(gj) / rhoj) / (0.5 * (rhoi + rhoj));
}

// The same term in the conjugate form of Biriukov & Price (2019), each flux with its own
// particle's gradient:  -m_j [F_i.g_i + F_j.g_j'] / (rho_i rho_j),  g_i = C_i grad_i W(h_i),
// g_j' = C_j grad_i W(h_j). Also antisymmetric (energy conserving), and the exact negative
// adjoint of the Eq. 8 difference gradient, so that in the parabolic limit with D_i
// (dtensor own) d/dt sum m u^2/2 = -sum V rho grad u.D grad u <= 0 on any particle set.
// (F_i + F_j).gbar with gbar = (g_i + g_j')/2 is the same up to the cross terms.
inline double flux_divergence_pair_conjugate(double mj, double rhoi, double rhoj, const Vec3 &Fi,
                                             const Vec3 &Fj, const Vec3 &gi, const Vec3 &gj)
{
  return -mj * (Fi.dot(gi) + Fj.dot(gj)) / (rhoi * rhoj);
}

// The geometric factor of Eq. 11, hbar r_ij.gbar / (r^2 + eps hbar^2) (< 0 for a positive
// definite pair gradient); it depends only on the pair geometry, so static runs store it.
HYPDIFF_PAIR_INLINE double dissipation_geometry(const Vec3 &rij, const Vec3 &gbar, double hbar, double eps)
{
  return hbar * rij.dot(gbar) / (rij.squaredNorm() + eps * hbar * hbar);
}

// Eq. 11, one pair's dissipation term in du_i/dt:
//   (m_j / rhobar) alpha vbar (u*_i - u*_j) [hbar r.gbar/(r^2 + eps hbar^2)],
// with jump the clamped reconstructed jump (hypdiff_limiter.h). Antisymmetric in i <-> j.
inline double dissipation_pair(double mj, double rhobar, double alpha, double vbar, double jump,
                               double geometry)
{
  return (mj / rhobar) * alpha * vbar * jump * geometry;
}

// The pair terms above with the pair's reciprocal densities computed once per pair: the same
// values to round-off (unit test PairTermsReciprocal), with one division per pair (1/rhobar)
// where the forms above take up to eight (Vec3 / double divides each component). The half-list
// pair loops of fix hypdiff/diffusion call these, with 1/rho per atom computed once per pass.
struct PairDensities {
  double inv_i, inv_j, inv_bar;    // 1/rho_i, 1/rho_j, 1/rhobar, rhobar = (rho_i + rho_j)/2
};
HYPDIFF_PAIR_INLINE PairDensities pair_densities(double rhoi, double rhoj, double inv_rhoi, double inv_rhoj)
{
  return {inv_rhoi, inv_rhoj, 2.0 / (rhoi + rhoj)};
}
HYPDIFF_PAIR_INLINE double flux_divergence_pair(double mj, const PairDensities &d, const Vec3 &Fi,
                                                const Vec3 &Fj, const Vec3 &gbar)
{
  return -mj * (Fi + Fj).dot(gbar) * (d.inv_i * d.inv_j);
}
HYPDIFF_PAIR_INLINE double flux_divergence_pair_harmonic(double mj, const PairDensities &d, const Vec3 &Fi,
                                                         const Vec3 &Fj, const Vec3 &gbar)
{
  return -mj * (Fi.dot(gbar) * d.inv_i + Fj.dot(gbar) * d.inv_j) * d.inv_bar;
}
HYPDIFF_PAIR_INLINE double flux_divergence_pair_conjugate(double mj, const PairDensities &d, const Vec3 &Fi,
                                                          const Vec3 &Fj, const Vec3 &gi, const Vec3 &gj)
{
  return -mj * (Fi.dot(gi) + Fj.dot(gj)) * (d.inv_i * d.inv_j);
}
HYPDIFF_PAIR_INLINE double flux_divergence_pair_conjugate_harmonic(double mj, const PairDensities &d,
                                                                   const Vec3 &Fi, const Vec3 &Fj,
                                                                   const Vec3 &gi, const Vec3 &gj)
{
  return -mj * (Fi.dot(gi) * d.inv_i + Fj.dot(gj) * d.inv_j) * d.inv_bar;
}
HYPDIFF_PAIR_INLINE double dissipation_pair(double mj, const PairDensities &d, double alpha, double vbar,
                                            double jump, double geometry)
{
  return mj * d.inv_bar * alpha * vbar * jump * geometry;
}

// ---- one pair of the channel, the same expressions for every pair loop that runs it (fix
// hypdiff/diffusion's own passes and its module of the hydro's pair loop, pairs fused) ----

// Eq. 11 geometric factor from the plain kernel gradient average (diss_kernel, fix keyword
// diss_gradient kernel) or from the pair gradient gbar; wri = W'(r, h_i)/r, wrj = W'(r, h_j)/r
HYPDIFF_PAIR_INLINE double eq11_geometry(bool diss_kernel, const Vec3 &rij, double wri, double wrj, const Vec3 &gbar,
                                         double hbar, double eps)
{
  return dissipation_geometry(rij, diss_kernel ? Vec3(0.5 * (wri * rij + wrj * rij)) : gbar, hbar, eps);
}

// Eq. 8, both sides of one pair: G_i += V_j (u_j - u_i) K_ij.g_i, G_j += -V_i (u_j - u_i) K_ji.g_j,
// g_i = C_i grad_i W(h_i), g_j = C_j grad_j W(h_j); Vj, Vi the volumes of the volume rule
HYPDIFF_PAIR_INLINE void conduction_pair_both(const DiffusionTensor &Di, const DiffusionTensor &Dj, double rhoi,
                                              double rhoj, double Vj, double Vi, double du, const Vec3 &gi,
                                              const Vec3 &gj, PairTensorRule rule, Vec3 &Gi, Vec3 &Gj)
{
  Vec3 Kgi, Kgj;
  pair_conductivity_apply_both(Di, Dj, rhoi, rhoj, gi, gj, rule, Kgi, Kgj);
  Gi = (Vj * du) * Kgi;
  Gj = (-Vi * du) * Kgj;
}

// conduction_pair_both for isotropic tensors (b = 0, D = kperp I: align isotropic), the HARMONIC
// rule's K_ij = (rho_i K_j k_i + rho_j K_i k_j)/(K_i + K_j) I applied as one scalar per side (the
// same tensor; the products formed in another order, so equal to round-off)
HYPDIFF_PAIR_INLINE void conduction_pair_both_isotropic(double ki, double kj, double rhoi, double rhoj, double Vj,
                                                        double Vi, double du, const Vec3 &gi, const Vec3 &gj,
                                                        Vec3 &Gi, Vec3 &Gj)
{
  const double Ki = rhoi * ki, Kj = rhoj * kj, Ksum = Ki + Kj;
  double k = Ksum > 0.0 ? (rhoi * Kj * ki + rhoj * Ki * kj) / Ksum : 0.0;
  if (!std::isfinite(k)) {
    double wi, wj;
    harmonic_weights(Ki, Kj, wi, wj);
    k = rhoi * wi * ki + rhoj * wj * kj;
  }
  Gi = (Vj * du * k) * gi;
  Gj = (-Vi * du * k) * gj;
}

// What the channel's pair term is: keywords divergence, pair_density, recon, diss_select,
// diss_aligned and the effective diss_alpha
struct ChannelPairRules {
  bool divsum = true, harmonic = true, reconstruct = true, extrema = false, aligned = false;
  double alpha = 0.0;    // effective alpha (0: no Eq. 11 dissipation)
};
// the reconstructed jumps that were counted (fix diagnostics: zeroed and capped fractions)
struct JumpCount {
  double active = 0.0, zeroed = 0.0, capped = 0.0;
};
// One side of the pair as the channel's pair term reads it (valid for ghosts)
struct ChannelSide {
  double u;           // the field
  Vec3 F;             // the flux
  const double *gu;   // the reconstruction gradient (3; read only with recon)
  double vdiss, tau;  // Eq. 12 speed, relaxation time
};

// q: the pair's du_i/dt per unit partner mass, Eq. 6 + Eq. 11 (side i gets m_j q, side j -m_i q:
// antisymmetric, sum m u conserved to round-off). gbar the Eq. 6 pair gradient; eq8_i() the Eq. 8
// gradient of side i (called only for divergence conjugate); geometry() the Eq. 11 factor (called
// only where the jump is not 0); Di(), Dj() the tensors (diss_aligned only). COUNT: the jump
// statistics, 'sides' per counted pair.
template <bool COUNT, class GF, class GEOM, class TI, class TJ>
HYPDIFF_PAIR_INLINE double channel_pair_rate(const ChannelPairRules &c, const PairDensities &dens, const Vec3 &rij,
                                             const Vec3 &gbar, const ChannelSide &si, const ChannelSide &sj,
                                             const Vec3 &gui, GF &&eq8_i, GEOM &&geometry, TI &&Di, TJ &&Dj,
                                             double sides, JumpCount &count)
{
  double q;
  if (c.divsum) {
    q = c.harmonic ? flux_divergence_pair_harmonic(1.0, dens, si.F, sj.F, gbar)
                   : flux_divergence_pair(1.0, dens, si.F, sj.F, gbar);
  } else {
    const Vec3 gf = eq8_i();
    const Vec3 gj(2.0 * gbar - gf);
    q = c.harmonic ? flux_divergence_pair_conjugate_harmonic(1.0, dens, si.F, sj.F, gf, gj)
                   : flux_divergence_pair_conjugate(1.0, dens, si.F, sj.F, gf, gj);
  }
  if (c.alpha > 0.0) {
    const double delta = si.u - sj.u;
    double jump = delta;
    if (c.reconstruct && delta != 0.0) {
      const double *gu = sj.gu;
      const double ai = gui.dot(rij);
      const double bj = gu[0] * rij(0) + gu[1] * rij(1) + gu[2] * rij(2);
      double dstar;
      if (c.extrema) {
        // Owens's ChaNGa hypcond: the term acts only where the minmod slope of the pair is 0 (the
        // slopes disagree: a local extremum or a discontinuity), there with the whole jump
        dstar = ai * bj <= 0.0 ? delta : 0.0;
      } else {
        const double phi = pair_limiter(ai, bj);
        double ui_star, uj_star;
        midpoint_values(si.u, sj.u, ai, bj, phi, ui_star, uj_star);
        dstar = ui_star - uj_star;
      }
      jump = clamp_jump(delta, dstar);
      if constexpr (COUNT) {
        count.active += sides;
        count.zeroed += jump == 0.0 ? sides : 0.0;
        count.capped += (jump != 0.0 && std::fabs(dstar) > std::fabs(delta)) ? sides : 0.0;
      }
    }
    if (jump != 0.0) {
      double vbar = 0.5 * (si.vdiss + sj.vdiss);
      if (c.aligned) {
        const double r2 = rij.squaredNorm();
        vbar = 0.5 * (aligned_dissipation_speed(Di(), rij, r2, si.tau, si.vdiss) +
                      aligned_dissipation_speed(Dj(), rij, r2, sj.tau, sj.vdiss));
      }
      q += dissipation_pair(1.0, dens, c.alpha, vbar, jump, geometry());
    }
  }
  return q;
}

// Courant-like step limits (physics.md §3, prototype-findings §6, tools/stability):
//  hyperbolic: the flux part is stable if the wave is resolved, dt <= C h/sqrt(kappa/tau), OR,
//    since the semi-implicit kick is unconditionally stable in the relaxation term, if the
//    explicit parabolic limit holds, dt <= C_par h^2/kappa (the stiff regime v tau < h, where
//    the scheme is the parabolic one): the larger of the two. The explicit Eq. 11 dissipation
//    always needs dt <= C h/(alpha v_i).
//  parabolic : C_par h^2 / kappa, and C h / (alpha v_i) if the dissipation is on.
// Infinite when nothing limits (kappa = 0 and no dissipation).
inline double hyperbolic_dt_limit(double h, double kappa, double tau, double alpha, double vdiss,
                                  double courant, double courant_parabolic)
{
  constexpr double INF = std::numeric_limits<double>::infinity();
  const double v = signal_speed(kappa, tau);
  double dt = INF;
  if (kappa > 0.0) dt = std::max(v > 0.0 ? courant * h / v : INF, courant_parabolic * h * h / kappa);
  if (alpha * vdiss > 0.0) dt = std::min(dt, courant * h / (alpha * vdiss));
  return dt;
}
inline double parabolic_dt_limit(double h, double kappa, double alpha, double vdiss, double courant,
                                 double courant_parabolic)
{
  double dt = std::numeric_limits<double>::infinity();
  if (kappa > 0.0) dt = courant_parabolic * h * h / kappa;
  if (alpha * vdiss > 0.0) dt = std::min(dt, courant * h / (alpha * vdiss));
  return dt;
}

// ---- RKL2 super-time-stepping for the parabolic baseline (Meyer, Balsara & Aslam 2012, 2014) ----
// One step dt of du/dt = L(u) in s stages; stable for dt <= dt_expl (s^2 + s - 2)/4, where
// dt_expl is the forward-Euler limit, and second-order accurate. Each stage is one evaluation of
// L (one ghost exchange of u and of the flux). With Y_0 = u^n:
//   Y_1 = Y_0 + mut_1 dt L(Y_0)
//   Y_j = mu_j Y_{j-1} + nu_j Y_{j-2} + (1 - mu_j - nu_j) Y_0 + mut_j dt L(Y_{j-1}) + gamt_j dt L(Y_0)
//   u^{n+1} = Y_s
// b_0 = b_1 = b_2 = 1/3, b_j = (j^2 + j - 2)/(2 j (j + 1)), a_j = 1 - b_j, w_1 = 4/(s^2 + s - 2),
// mut_1 = b_1 w_1, mu_j = (2j - 1)/j b_j/b_{j-1}, nu_j = -(j - 1)/j b_j/b_{j-2}, mut_j = mu_j w_1,
// gamt_j = -a_{j-1} mut_j. The weights of each stage sum to 1: a linear field (L = 0) and sum m u
// (sum m L = 0) are kept exactly.
inline double rkl2_b(int j) { return j < 2 ? 1.0 / 3.0 : (j * j + j - 2.0) / (2.0 * j * (j + 1.0)); }

inline double rkl2_max_ratio(int s) { return (static_cast<double>(s) * s + s - 2.0) / 4.0; }
// The smallest s >= 2 with (s^2 + s - 2)/4 >= ratio = dt/dt_expl, or s_cap + 1 when more than
// s_cap stages would be needed (or the ratio is not a number): the count is never formed as an
// int beyond s_cap, so a step far beyond the explicit limit cannot overflow it (it did: an int
// cast of 2e16, then an endless search). The real root, for messages: rkl2_stages_needed.
inline double rkl2_stages_needed(double ratio)
{
  return ratio > 1.0 ? std::ceil(0.5 * (-1.0 + std::sqrt(9.0 + 16.0 * ratio))) : 2.0;
}
inline int rkl2_stages(double ratio, int s_cap = 1 << 20)
{
  if (std::isnan(ratio) || ratio > rkl2_max_ratio(s_cap)) return s_cap + 1;
  if (!(ratio > 1.0)) return 2;
  // s^2 + s - (2 + 4 ratio) >= 0; the root is <= s_cap here
  int s = static_cast<int>(rkl2_stages_needed(ratio));
  while (rkl2_max_ratio(s) < ratio) ++s;
  return std::max(s, 2);
}

struct RKL2Stage {
  double mu = 0.0, nu = 0.0, mut = 0.0, gamt = 0.0;
};
// the coefficients of stage j (1 <= j <= s); for j = 1 only mut is used
inline RKL2Stage rkl2_stage(int j, int s)
{
  RKL2Stage c;
  const double w1 = 4.0 / (s * s + s - 2.0);
  if (j == 1) {
    c.mut = rkl2_b(1) * w1;
    return c;
  }
  c.mu = (2.0 * j - 1.0) / j * rkl2_b(j) / rkl2_b(j - 1);
  c.nu = -(j - 1.0) / j * rkl2_b(j) / rkl2_b(j - 2);
  c.mut = c.mu * w1;
  c.gamt = -(1.0 - rkl2_b(j - 1)) * c.mut;
  return c;
}

// the amplification factor of one RKL2 step on du/dt = lambda u, z = lambda dt (unit tests)
inline double rkl2_amplification(double z, int s)
{
  double y0 = 1.0, ym2 = 1.0, ym1 = 1.0 + rkl2_stage(1, s).mut * z;
  for (int j = 2; j <= s; ++j) {
    const RKL2Stage c = rkl2_stage(j, s);
    const double y = c.mu * ym1 + c.nu * ym2 + (1.0 - c.mu - c.nu) * y0 + c.mut * z * ym1 + c.gamt * z * y0;
    ym2 = ym1, ym1 = y;
  }
  return ym1;
}

}    // namespace HypDiff

#endif

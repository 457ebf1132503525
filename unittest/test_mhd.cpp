/* ----------------------------------------------------------------------
   SPH-HYPDIFF: unit tests of the GDSPH/LESPH MHD pair terms (hypdiff_mhd.h), no LAMMPS instance:
   the pair terms against the tensor form, momentum and total-energy conservation of the whole
   scheme (hydro + Lorentz force + induction + cleaning + resistivity) on a random particle
   cloud, the cleaning energy exchange and its damping, the resistivity (heating >= 0, the
   reconstructed jump), the Borve tensile correction, and derivative accuracy on a lattice.

   Conventions (as in the header): r_ij = x_i - x_j, v_ij = v_i - v_j, V_j = m_j/rho_j, mu_0 = 1,
   grad_i W(r, h) = W'(r, h)/r r_ij, w_i = W'(r, h_i)/(2r), g_i = C_i (2 w_i r_ij),
   g_j = C_j (2 w_j r_ij), gbar = (g_i + g_j)/2 = pair_gradient(w_i, C_i, w_j, C_j, r_ij),
   gk = (w_i + w_j) r_ij (the plain kernel-gradient average of the resistivity).
------------------------------------------------------------------------- */

#include "hypdiff_hydro.h"
#include "hypdiff_kernel.h"
#include "hypdiff_mhd.h"

#include "gtest/gtest.h"

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <vector>

using namespace HypDiff;

namespace {
const double PI = 3.14159265358979323846;

Vec3 random_vec(std::mt19937 &gen, double lo, double hi)
{
  std::uniform_real_distribution<double> U(lo, hi);
  const double a = U(gen), b = U(gen), c = U(gen);
  return Vec3(a, b, c);
}
Mat3 random_mat(std::mt19937 &gen, double lo, double hi)
{
  std::uniform_real_distribution<double> U(lo, hi);
  Mat3 M;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) M(a, b) = U(gen);
  return M;
}
// a random symmetric positive definite matrix, eigenvalues in about [0.5, 2]
Mat3 random_spd(std::mt19937 &gen)
{
  const Mat3 A = random_mat(gen, -0.5, 0.5);
  return 0.5 * Mat3::Identity() + A * A.transpose();
}
// the magnetic part of the stress tensor, T = B^2/2 I - B B^T
Mat3 magnetic_stress(const Vec3 &B) { return 0.5 * B.squaredNorm() * Mat3::Identity() - B * B.transpose(); }

// ---------------- a random cloud and all pair rates of the scheme ----------------
struct Cloud {
  int n = 0;
  std::vector<Vec3> x, v, B;
  std::vector<double> m, rho, h, P, cs, psit, alpha;
  std::vector<Mat3> C, M;    // LESPH correction matrices (I for SPH), field-gradient tensors
  double V(int i) const { return m[i] / rho[i]; }
  double ch(int i) const { return fast_speed(cs[i], B[i], rho[i]); }
};

Cloud random_cloud(int n, bool lesph, unsigned seed)
{
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Cloud c;
  c.n = n;
  for (int i = 0; i < n; ++i) {
    c.x.push_back(random_vec(gen, 0.0, 1.0));
    c.v.push_back(random_vec(gen, -1.0, 1.0));
    c.B.push_back(random_vec(gen, -1.0, 1.0));
    c.m.push_back(0.5 + U(gen));
    c.rho.push_back(0.8 + 0.4 * U(gen));
    c.h.push_back(0.3 + 0.2 * U(gen));
    c.P.push_back(0.5 + U(gen));
    c.cs.push_back(0.5 + U(gen));
    c.psit.push_back(2.0 * U(gen) - 1.0);
    c.alpha.push_back(0.5 + 0.5 * U(gen));
    c.C.push_back(lesph ? random_spd(gen) : Mat3::Identity());
    c.M.push_back(random_mat(gen, -3.0, 3.0));
  }
  return c;
}

struct Rates {
  std::vector<Vec3> F_hydro, F_mhd, dB_mhd, dB_clean, dB_res;
  std::vector<double> du_hydro, du_res, drho, divB;
  int pairs = 0;
  int partial_recon = 0;    // components with 0 < |dB*| < |dB| (reconstruction really used)
  Vec3 momentum = Vec3::Zero();
};

template <bool LESPH> Rates pair_rates(const Cloud &c, const Kernel &K, bool recon)
{
  const int n = c.n;
  Rates R;
  R.F_hydro.assign(n, Vec3::Zero());
  R.F_mhd.assign(n, Vec3::Zero());
  R.dB_mhd.assign(n, Vec3::Zero());
  R.dB_clean.assign(n, Vec3::Zero());
  R.dB_res.assign(n, Vec3::Zero());
  R.du_hydro.assign(n, 0.0);
  R.du_res.assign(n, 0.0);
  R.drho.assign(n, 0.0);
  R.divB.assign(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec3 rij = c.x[i] - c.x[j];
      const double r = rij.norm();
      if (!(r < std::max(Kernel::support(c.h[i]), Kernel::support(c.h[j])))) continue;
      ++R.pairs;
      const double w_i = K.dw_dr(r, c.h[i]) / (2 * r), w_j = K.dw_dr(r, c.h[j]) / (2 * r);
      double Ci6[6], Cj6[6];
      pack_symmetric(c.C[i], Ci6);
      pack_symmetric(c.C[j], Cj6);
      const Vec3 gbar = pair_gradient<LESPH>(w_i, Ci6, w_j, Cj6, rij);
      const Vec3 g_i = c.C[i] * (2 * w_i * rij), g_j = c.C[j] * (2 * w_j * rij);
      const Vec3 gk = (w_i + w_j) * rij;
      const Vec3 vij = c.v[i] - c.v[j];
      const double Vi = c.V(i), Vj = c.V(j);

      // hydro (no viscosity)
      const HydroPairBoth hy = hydro_pair_both(c.m[i], c.m[j], c.rho[i], c.rho[j], c.P[i], c.P[j], vij, gbar, 0.0);
      R.F_hydro[i] += hy.f_i;
      R.F_hydro[j] -= hy.f_i;
      R.du_hydro[i] += hy.du_i;
      R.du_hydro[j] += hy.du_j;

      // Lorentz force and induction
      const MHDPairBoth mh = mhd_pair_both((c.m[i]) / (c.rho[i]), (c.m[j]) / (c.rho[j]), c.B[i], c.B[j], vij, gbar);
      R.F_mhd[i] += mh.f_i;
      R.F_mhd[j] -= mh.f_i;
      R.dB_mhd[i] += mh.dB_i;
      R.dB_mhd[j] += mh.dB_j;

      // divergence cleaning, psi = c_h psit
      const CleaningPair cl = cleaning_pair_both(Vi, Vj, c.ch(i) * c.psit[i], c.ch(j) * c.psit[j], g_i, g_j);
      R.dB_clean[i] += cl.dB_i;
      R.dB_clean[j] += cl.dB_j;

      // artificial resistivity
      const Vec3 dB = c.B[i] - c.B[j];
      const Vec3 dBs = recon ? reconstructed_field_jump(c.B[i], c.B[j], c.M[i], c.M[j], rij) : dB;
      for (int a = 0; a < 3; ++a)
        if (dBs(a) != 0.0 && std::fabs(dBs(a)) < std::fabs(dB(a))) ++R.partial_recon;
      const double vsig = resistivity_speed_cross(vij, rij, r);
      const ResistivityPair rs = resistivity_pair_both((c.m[i]) / (c.rho[i]), (c.m[j]) / (c.rho[j]), 1.0 / (c.rho[i]), 1.0 / (c.rho[j]), 0.5 * (c.alpha[i] + c.alpha[j]), vsig, gk.dot(rij) / r, dB, dBs);
      R.dB_res[i] += rs.dB_i;
      R.dB_res[j] += rs.dB_j;
      R.du_res[i] += rs.du_i;
      R.du_res[j] += rs.du_j;

      // difference div B of each side: i uses g_i; j uses C_j grad_j W(r_ji, h_j) = -g_j
      R.divB[i] += Vj * (c.B[j] - c.B[i]).dot(g_i);
      R.divB[j] += Vi * (c.B[i] - c.B[j]).dot(-g_j);
      // GDSPH density rate: j sees v_ji = -v_ij and gbar_ji = -gbar, the same product
      R.drho[i] += c.rho[i] * Vj * vij.dot(gbar);
      R.drho[j] += c.rho[j] * Vi * vij.dot(gbar);
    }
  for (int i = 0; i < n; ++i) R.momentum += R.F_hydro[i] + R.F_mhd[i];
  return R;
}

// one budget term: its sum and the sum of the absolute values of its parts (the scale of
// the cancellation)
struct Budget {
  double sum = 0.0, abs = 0.0;
  void add(double x)
  {
    sum += x;
    abs += std::fabs(x);
  }
  void add(const Budget &b)
  {
    sum += b.sum;
    abs += b.abs;
  }
};

struct EnergyRates {
  Budget hydro, mhd, clean, res, total;
  double mhd_without_density_term = 0.0;    // a deliberately wrong budget: must NOT vanish
};

// dE/dt of E = sum m (v^2/2 + u + B^2/(2 rho)) + sum V psit^2/2, with dpsit from cleaning_rate
// without damping and div v term (and V held fixed in the cleaning energy)
EnergyRates energy_rates(const Cloud &c, const Rates &R)
{
  EnergyRates E;
  for (int i = 0; i < c.n; ++i) {
    const double Vi = c.V(i);
    E.hydro.add(c.v[i].dot(R.F_hydro[i]));
    E.hydro.add(c.m[i] * R.du_hydro[i]);
    const double force = c.v[i].dot(R.F_mhd[i]), ind = Vi * c.B[i].dot(R.dB_mhd[i]);
    const double dens = -c.m[i] * c.B[i].squaredNorm() / (2 * c.rho[i] * c.rho[i]) * R.drho[i];
    E.mhd.add(force);
    E.mhd.add(ind);
    E.mhd.add(dens);
    E.mhd_without_density_term += force + ind;
    const double dpsit = cleaning_rate(c.psit[i], c.ch(i), R.divB[i], 0.0, c.h[i], 0.0);
    E.clean.add(Vi * c.B[i].dot(R.dB_clean[i]));
    E.clean.add(Vi * c.psit[i] * dpsit);
    E.res.add(Vi * c.B[i].dot(R.dB_res[i]));
    E.res.add(c.m[i] * R.du_res[i]);
  }
  E.total.add(E.hydro);
  E.total.add(E.mhd);
  E.total.add(E.clean);
  E.total.add(E.res);
  return E;
}

template <bool LESPH> void check_energy_conservation(bool recon)
{
  const Kernel K = Kernel::from_name("wendland/c4");
  for (unsigned seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE(::testing::Message() << (LESPH ? "LESPH" : "SPH") << (recon ? " recon" : " raw") << " seed " << seed);
    const Cloud c = random_cloud(40, LESPH, seed);
    const Rates R = pair_rates<LESPH>(c, K, recon);
    ASSERT_GT(R.pairs, 300);    // of 780: most pairs interact
    if (recon) {
      EXPECT_GT(R.partial_recon, 50);
    }
    // momentum: the (non-tensile) forces are pairwise antisymmetric
    double fscale = 0.0;
    for (int i = 0; i < c.n; ++i) fscale += R.F_hydro[i].norm() + R.F_mhd[i].norm();
    EXPECT_LT(R.momentum.norm(), 1e-14 * fscale);
    const EnergyRates E = energy_rates(c, R);
    // every part of the scheme conserves on its own, and so does the whole
    EXPECT_LT(std::fabs(E.hydro.sum), 1e-12 * E.hydro.abs);
    EXPECT_LT(std::fabs(E.mhd.sum), 1e-12 * E.mhd.abs);
    EXPECT_LT(std::fabs(E.clean.sum), 1e-12 * E.clean.abs);
    EXPECT_LT(std::fabs(E.res.sum), 1e-12 * E.res.abs);
    EXPECT_LT(std::fabs(E.total.sum), 1e-12 * E.total.abs);
    // the terms are not trivially small, and the test can fail: without the B^2/(2 rho^2)
    // drho/dt term of the magnetic energy the budget is far off
    EXPECT_GT(E.res.abs, 1e-2 * E.total.abs);
    EXPECT_GT(E.clean.abs, 1e-2 * E.total.abs);
    EXPECT_GT(std::fabs(E.mhd_without_density_term), 1e-3 * E.mhd.abs);
  }
}
}    // namespace

// ---------------- wave speeds ----------------

TEST(MHDSpeeds, AlfvenFastAndMagneticEnergy)
{
  const Vec3 B(1.0, 2.0, 2.0);    // |B|^2 = 9
  EXPECT_DOUBLE_EQ(alfven_speed_sq(B, 4.0), 2.25);
  EXPECT_DOUBLE_EQ(fast_speed(2.0, B, 4.0), 2.5);
  EXPECT_DOUBLE_EQ(fast_speed(2.0, Vec3::Zero(), 4.0), 2.0);
  EXPECT_DOUBLE_EQ(magnetic_energy_density(B), 4.5);
}

// ---------------- the ideal-MHD pair terms ----------------

TEST(MHDPair, MatchesTensorFormAndBothHalves)
{
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const double mi = 1 + 0.5 * U(gen), mj = 1 + 0.5 * U(gen), ri = 1 + 0.3 * U(gen), rj = 1 + 0.3 * U(gen);
    const Vec3 Bi = random_vec(gen, -1, 1), Bj = random_vec(gen, -1, 1);
    const Vec3 vij = random_vec(gen, -1, 1), gbar = random_vec(gen, -1, 1);
    const MHDPairBoth p = mhd_pair_both((mi) / (ri), (mj) / (rj), Bi, Bj, vij, gbar);
    // m_i dv_i = -m_i m_j (T_i + T_j) gbar / (rho_i rho_j)
    const Vec3 f = -mi * mj / (ri * rj) * (magnetic_stress(Bi) + magnetic_stress(Bj)) * gbar;
    EXPECT_LT((p.f_i - f).norm(), 1e-14 * (1 + f.norm()));
    // dB_i = -V_j [v_ij (B_i.gbar) - B_i (v_ij.gbar)],  j: the same with v_ji, gbar_ji = -v_ij, -gbar
    const Vec3 dBi = -(mj / rj) * (vij * Bi.dot(gbar) - Bi * vij.dot(gbar));
    const Vec3 dBj = -(mi / ri) * ((-vij) * Bj.dot(-gbar) - Bj * (-vij).dot(-gbar));
    EXPECT_LT((p.dB_i - dBi).norm(), 1e-14 * (1 + dBi.norm()));
    EXPECT_LT((p.dB_j - dBj).norm(), 1e-14 * (1 + dBj.norm()));
    // the pair seen from j: exactly the negative force (momentum), the dB swapped
    const MHDPairBoth q = mhd_pair_both((mj) / (rj), (mi) / (ri), Bj, Bi, Vec3(-vij), Vec3(-gbar));
    EXPECT_LT((q.f_i + p.f_i).norm(), 1e-14 * (1 + f.norm()));
    EXPECT_LT((q.dB_i - p.dB_j).norm(), 1e-14 * (1 + dBj.norm()));
    EXPECT_LT((q.dB_j - p.dB_i).norm(), 1e-14 * (1 + dBi.norm()));
  }
}

TEST(MHDPair, MagneticPressureRepelsAndTensionAttracts)
{
  // a uniform field, a real kernel gradient (gbar points from i to j)
  const Kernel K = Kernel::from_name("wendland/c4");
  const Vec3 rij(0.3, 0.0, 0.0);
  const double w = K.dw_dr(0.3, 0.4) / (2 * 0.3);
  const Vec3 gbar = 2 * w * rij;
  ASSERT_LT(gbar.dot(rij), 0.0);
  // B perpendicular to r_ij: pure magnetic pressure, i is pushed away from j
  const Vec3 Bp(0.0, 1.0, 0.0);
  const MHDPairBoth perp = mhd_pair_both(1.0, 1.0, Bp, Bp, Vec3::Zero(), gbar);
  EXPECT_GT(perp.f_i.dot(rij), 0.0);
  EXPECT_NEAR((perp.f_i + gbar).norm(), 0.0, 1e-14 * gbar.norm());    // -B^2 gbar
  // B along r_ij: the tension exceeds the pressure, the pair attracts (tensile instability)
  const Vec3 Bl(1.0, 0.0, 0.0);
  const MHDPairBoth par = mhd_pair_both(1.0, 1.0, Bl, Bl, Vec3::Zero(), gbar);
  EXPECT_LT(par.f_i.dot(rij), 0.0);
  EXPECT_NEAR((par.f_i - gbar).norm(), 0.0, 1e-14 * gbar.norm());    // +B^2 gbar
  // the Borve correction with f = 1 removes the B (div B) part: pure pressure again, repulsive
  const TensilePair t = tensile_correction_both(1.0, 1.0, Bl, Bl, gbar, 1.0, 1.0);
  EXPECT_NEAR((par.f_i + t.f_i + gbar).norm(), 0.0, 1e-14 * gbar.norm());
  // with v = 0 there is no induction
  EXPECT_EQ(par.dB_i, Vec3::Zero());
  EXPECT_EQ(par.dB_j, Vec3::Zero());
}

// ---------------- conservation on a random cloud ----------------

TEST(MHDEnergy, TotalEnergyConservedSPH) { check_energy_conservation<false>(false); }
TEST(MHDEnergy, TotalEnergyConservedSPHReconstructedResistivity) { check_energy_conservation<false>(true); }
TEST(MHDEnergy, TotalEnergyConservedLESPH) { check_energy_conservation<true>(false); }
TEST(MHDEnergy, TotalEnergyConservedLESPHReconstructedResistivity) { check_energy_conservation<true>(true); }

TEST(MHDEnergy, CleaningExchangeIsExact)
{
  // v = 0, no resistivity: only the cleaning changes B, and the magnetic energy it removes
  // is exactly the cleaning energy sum V psit^2/2 gained (the two operators are conjugate)
  const Kernel K = Kernel::from_name("wendland/c4");
  for (bool lesph : {false, true}) {
    Cloud c = random_cloud(40, lesph, 21);
    for (auto &v : c.v) v.setZero();
    const Rates R = lesph ? pair_rates<true>(c, K, false) : pair_rates<false>(c, K, false);
    Budget mag, psi;
    for (int i = 0; i < c.n; ++i) {
      // v = 0: no induction, no resistivity (v_sig = |v_ij x rhat| = 0), no density change
      EXPECT_EQ(R.dB_mhd[i], Vec3::Zero());
      EXPECT_EQ(R.dB_res[i], Vec3::Zero());
      EXPECT_EQ(R.drho[i], 0.0);
      mag.add(c.V(i) * c.B[i].dot(R.dB_clean[i]));
      psi.add(c.V(i) * c.psit[i] * cleaning_rate(c.psit[i], c.ch(i), R.divB[i], 0.0, c.h[i], 0.0));
    }
    EXPECT_GT(std::fabs(mag.sum), 1e-2 * mag.abs) << "no net exchange: the test would be void";
    EXPECT_LT(std::fabs(mag.sum + psi.sum), 1e-13 * (mag.abs + psi.abs)) << (lesph ? "LESPH" : "SPH");
  }
}

TEST(MHDEnergy, CleaningDivVTermCompensatesTheVolumeChange)
{
  // with the volume change of the cleaning energy V psit^2/2 included (dV/dt = V div v with
  // (div v)_i = -(drho/dt)_i/rho_i), the -psit div v/2 term of cleaning_rate keeps it exact
  const Kernel K = Kernel::from_name("wendland/c4");
  const Cloud c = random_cloud(40, true, 5);
  const Rates R = pair_rates<true>(c, K, false);
  Budget E, Ewrong;
  for (int i = 0; i < c.n; ++i) {
    const double Vi = c.V(i), divv = -R.drho[i] / c.rho[i];
    const double dpsit = cleaning_rate(c.psit[i], c.ch(i), R.divB[i], divv, c.h[i], 0.0);
    const double vol = 0.5 * c.psit[i] * c.psit[i] * Vi * divv;
    E.add(Vi * c.B[i].dot(R.dB_clean[i]));
    E.add(Vi * c.psit[i] * dpsit);
    E.add(vol);
    Ewrong.add(vol);    // the volume change alone is not zero
  }
  EXPECT_LT(std::fabs(E.sum), 1e-13 * E.abs);
  EXPECT_GT(std::fabs(Ewrong.sum), 1e-3 * E.abs);
}

TEST(MHDEnergy, CleaningDampingOnlyRemovesEnergy)
{
  const Kernel K = Kernel::from_name("wendland/c4");
  const Cloud c = random_cloud(40, true, 9);
  const Rates R = pair_rates<true>(c, K, false);
  for (double sigma : {0.1, 0.5, 1.0}) {
    double dE = 0.0, expect = 0.0;
    for (int i = 0; i < c.n; ++i) {
      const double d0 = cleaning_rate(c.psit[i], c.ch(i), R.divB[i], 0.0, c.h[i], 0.0);
      const double ds = cleaning_rate(c.psit[i], c.ch(i), R.divB[i], 0.0, c.h[i], sigma);
      const double dEi = c.V(i) * c.psit[i] * (ds - d0);
      EXPECT_LE(dEi, 0.0);
      dE += dEi;
      expect -= c.V(i) * c.psit[i] * c.psit[i] * sigma * c.ch(i) / c.h[i];
    }
    EXPECT_LT(dE, 0.0);
    EXPECT_NEAR(dE, expect, 1e-13 * std::fabs(expect));
  }
}

TEST(Cleaning, RateFormula)
{
  // dpsit/dt = -c_h div B - psit sigma c_h / h - psit div v / 2
  EXPECT_NEAR(cleaning_rate(2.0, 3.0, 0.5, 0.4, 0.1, 0.2), -1.5 - 12.0 - 0.4, 1e-13);
  EXPECT_EQ(cleaning_rate(0.0, 3.0, 0.0, 0.4, 0.1, 0.2), 0.0);
  // cleaning pair: dB_i = -V_j (psi_i g_i + psi_j g_j), dB_j = +V_i (...), sum V dB = 0
  const Vec3 gi(0.1, -0.2, 0.3), gj(-0.4, 0.5, 0.25);
  const CleaningPair p = cleaning_pair_both(0.7, 1.3, 2.0, -1.5, gi, gj);
  const Vec3 s = 2.0 * gi - 1.5 * gj;
  EXPECT_NEAR((p.dB_i + 1.3 * s).norm(), 0.0, 1e-15);
  EXPECT_NEAR((p.dB_j - 0.7 * s).norm(), 0.0, 1e-15);
  EXPECT_NEAR((0.7 * p.dB_i + 1.3 * p.dB_j).norm(), 0.0, 1e-15);
}

// ---------------- Borve tensile correction ----------------

TEST(Tensile, CorrectionForces)
{
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  bool some_net_force = false;
  for (int trial = 0; trial < 200; ++trial) {
    const double mi = 1 + 0.5 * U(gen), mj = 1 + 0.5 * U(gen), ri = 1 + 0.3 * U(gen), rj = 1 + 0.3 * U(gen);
    const double fi = 0.5 + 0.5 * U(gen), fj = 0.5 + 0.5 * U(gen);
    const Vec3 Bi = random_vec(gen, -1, 1), Bj = random_vec(gen, -1, 1), gbar = random_vec(gen, -1, 1);
    const TensilePair t = tensile_correction_both((mi) / (ri), (mj) / (rj), Bi, Bj, gbar, fi, fj);
    const double s = mi * mj * (Bi + Bj).dot(gbar) / (ri * rj);
    EXPECT_LT((t.f_i + fi * s * Bi).norm(), 1e-14 * (1 + std::fabs(s)));
    EXPECT_LT((t.f_j - fj * s * Bj).norm(), 1e-14 * (1 + std::fabs(s)));
    // the same pair seen from j (gbar_ji = -gbar): f_i and f_j swap
    const TensilePair u = tensile_correction_both((mj) / (rj), (mi) / (ri), Bj, Bi, Vec3(-gbar), fj, fi);
    EXPECT_LT((u.f_i - t.f_j).norm(), 1e-14 * (1 + std::fabs(s)));
    EXPECT_LT((u.f_j - t.f_i).norm(), 1e-14 * (1 + std::fabs(s)));
    if ((t.f_i + t.f_j).norm() > 1e-3) some_net_force = true;    // not momentum conserving, by design
  }
  EXPECT_TRUE(some_net_force);
  // f = 0 (high beta): no correction
  const TensilePair z = tensile_correction_both(1.0, 1.0, Vec3(1, 2, 3), Vec3(3, 2, 1), Vec3(1, 1, 1), 0.0, 0.0);
  EXPECT_EQ(z.f_i, Vec3::Zero());
  EXPECT_EQ(z.f_j, Vec3::Zero());
}

TEST(Tensile, FactorOfBeta)
{
  // beta = 2P/B^2 with B^2 = 1: f = 1 below 2, (10 - beta)/8 up to 10, 0 above
  const double B2 = 1.0;
  EXPECT_EQ(tensile_factor(0.0, B2), 1.0);         // beta = 0
  EXPECT_EQ(tensile_factor(0.5, B2), 1.0);         // beta = 1
  EXPECT_DOUBLE_EQ(tensile_factor(3.0, B2), 0.5);  // beta = 6
  EXPECT_DOUBLE_EQ(tensile_factor(2.0, B2), 0.75); // beta = 4
  EXPECT_EQ(tensile_factor(5.0, B2), 0.0);         // beta = 10
  EXPECT_EQ(tensile_factor(50.0, B2), 0.0);        // beta = 100
  // continuous at beta = 2 and beta = 10
  const double eps = 1e-9;
  EXPECT_NEAR(tensile_factor(1.0 - eps, B2), tensile_factor(1.0 + eps, B2), 1e-9);
  EXPECT_NEAR(tensile_factor(5.0 - eps, B2), tensile_factor(5.0 + eps, B2), 1e-9);
  EXPECT_NEAR(tensile_factor(1.0 + eps, B2), 1.0, 1e-9);
  EXPECT_NEAR(tensile_factor(5.0 - eps, B2), 0.0, 1e-9);
  // the factor depends only on beta
  EXPECT_DOUBLE_EQ(tensile_factor(12.0, 4.0), tensile_factor(3.0, 1.0));
  // no field: no correction (and no division by zero)
  EXPECT_EQ(tensile_factor(1.0, 0.0), 0.0);
  EXPECT_EQ(tensile_factor(0.0, 0.0), 0.0);
}

// ---------------- artificial resistivity ----------------

TEST(Resistivity, SignalSpeedIsTheTransverseVelocity)
{
  const Vec3 rij(0.0, 0.0, 0.5);
  EXPECT_NEAR(resistivity_speed_cross(Vec3(0, 0, 3.0), rij, 0.5), 0.0, 1e-15);    // along r
  EXPECT_NEAR(resistivity_speed_cross(Vec3(3.0, 4.0, 7.0), rij, 0.5), 5.0, 1e-14);
}

TEST(Resistivity, HeatingNonNegativeAndFluxConserved)
{
  const Kernel K = Kernel::from_name("wendland/c4");
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
  int reconstructed = 0, zeroed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double mi = 1 + 0.5 * U(gen), mj = 1 + 0.5 * U(gen), ri = 1 + 0.3 * U(gen), rj = 1 + 0.3 * U(gen);
    const double hi = 0.3 + 0.2 * P(gen), hj = 0.3 + 0.2 * P(gen);
    Vec3 rij = random_vec(gen, -1, 1);
    rij *= (0.05 + 0.5 * P(gen)) / rij.norm();
    const double r = rij.norm();
    const Vec3 Bi = random_vec(gen, -1, 1), Bj = random_vec(gen, -1, 1), vij = random_vec(gen, -1, 1);
    const Mat3 Mi = random_mat(gen, -3, 3), Mj = random_mat(gen, -3, 3);
    const Vec3 dB = Bi - Bj;
    const Vec3 dBs = reconstructed_field_jump(Bi, Bj, Mi, Mj, rij);
    for (int c = 0; c < 3; ++c) {
      // same sign as the raw jump (or zero), never larger
      EXPECT_GE(dBs(c) * dB(c), 0.0);
      EXPECT_LE(std::fabs(dBs(c)), std::fabs(dB(c)));
      if (dBs(c) == 0.0) ++zeroed;
      else if (dBs(c) != dB(c)) ++reconstructed;
    }
    EXPECT_GE(dB.dot(dBs), 0.0);
    const double gk_r = 0.5 * (K.dw_dr(r, hi) + K.dw_dr(r, hj));    // rhat.gk
    ASSERT_LT(gk_r, 0.0);
    const double vsig = resistivity_speed_cross(vij, rij, r);
    for (const Vec3 &jump : {dB, dBs}) {
      const ResistivityPair p = resistivity_pair_both((mi) / (ri), (mj) / (rj), 1.0 / (ri), 1.0 / (rj), 0.8, vsig, gk_r, dB, jump);
      EXPECT_GE(p.du_i, 0.0);
      EXPECT_GE(p.du_j, 0.0);
      // the pair conserves sum V B (flux) and total energy, and the field energy only falls
      EXPECT_LT((mi / ri * p.dB_i + mj / rj * p.dB_j).norm(), 1e-14 * (1 + p.dB_i.norm()));
      const double dEB = mi / ri * Bi.dot(p.dB_i) + mj / rj * Bj.dot(p.dB_j);
      EXPECT_LE(dEB, 1e-15);
      EXPECT_NEAR(dEB + mi * p.du_i + mj * p.du_j, 0.0, 1e-13 * (1 + std::fabs(dEB)));
    }
  }
  // all three branches (kept, reconstructed, zeroed) were exercised
  EXPECT_GT(reconstructed, 500);
  EXPECT_GT(zeroed, 100);
}

TEST(Resistivity, ReconstructedJumpOfLinearFieldVanishes)
{
  // B = A x + c with M_i = M_j = A: both midpoint values are B((x_i + x_j)/2), the
  // reconstructed jump is ~0 (round-off), and clamp_jump maps an exact 0 (or a round-off value
  // of the wrong sign) to 0; never more than round-off of the raw jump
  Mat3 A;
  A << 0.4, -1.0, 0.3, 0.7, 0.2, -0.5, -0.6, 0.9, 0.1;
  const Vec3 c0(0.3, -0.2, 1.0);
  std::mt19937 gen(19);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 xi = random_vec(gen, 0, 1), xj = xi + random_vec(gen, -0.1, 0.1);
    const Vec3 rij = xi - xj, Bi = A * xi + c0, Bj = A * xj + c0;
    const Vec3 dB = Bi - Bj;
    const Vec3 j0 = reconstructed_field_jump(Bi, Bj, A, A, rij);
    for (int c = 0; c < 3; ++c) EXPECT_LE(std::fabs(j0(c)), 1e-13 * std::fabs(dB(c)) + 1e-16);
    // no slopes: the raw jump
    EXPECT_EQ(reconstructed_field_jump(Bi, Bj, Mat3::Zero(), Mat3::Zero(), rij), dB);
    // opposite slopes (a kink): phi = 0, the raw jump
    EXPECT_EQ(reconstructed_field_jump(Bi, Bj, A, Mat3(-A), rij), dB);
    // slopes in ratio 1/2: phi = van_leer(1/2) = 8/9, dB* = dB - (8/9)(1/2)(3/2) dB = dB/3
    const Vec3 jh = reconstructed_field_jump(Bi, Bj, A, Mat3(0.5 * A), rij);
    EXPECT_LT((jh - dB / 3.0).norm(), 1e-14 * dB.norm());
    // overshooting slopes (3x the jump): the reconstructed jump has the wrong sign -> 0
    EXPECT_EQ(reconstructed_field_jump(Bi, Bj, Mat3(3 * A), Mat3(3 * A), rij), Vec3::Zero());
  }
}

// ---------------- the explicit decay rates in the step limit (issue 23) ----------------

TEST(DecayStep, LimitFormula)
{
  // min(2 eta, 0.8)/lambda: 0.8/lambda at the default courant 0.4, capped above, inf for lambda 0
  EXPECT_DOUBLE_EQ(explicit_decay_dt(0.4, 4.0), 0.2);
  EXPECT_DOUBLE_EQ(explicit_decay_dt(0.2, 4.0), 0.1);
  EXPECT_DOUBLE_EQ(explicit_decay_dt(1.0, 4.0), 0.2);
  EXPECT_TRUE(std::isinf(explicit_decay_dt(0.4, 0.0)));
  // the cleaning rate: sigma c_h/h, and (div v)/2 only where the gas expands
  EXPECT_DOUBLE_EQ(cleaning_decay_rate(2.0, 3.0, 0.5, -7.0), 12.0);
  EXPECT_DOUBLE_EQ(cleaning_decay_rate(2.0, 3.0, 0.5, 4.0), 14.0);
  EXPECT_DOUBLE_EQ(cleaning_decay_rate(0.0, 3.0, 0.5, 0.0), 0.0);
}

TEST(DecayStep, ResistiveRateIsTheOperatorsDiagonalAndItsStepIsStable)
{
  // a random cloud of n particles: the resistive operator L on one component of B (dB_i/dt =
  // sum_j L_ij B_j, assembled column by column from resistivity_pair_both with unit fields) has
  // the diagonal -lambda_i = -sum_j V_j rate_ij; the kick-drift-kick (Heun) step at
  // explicit_decay_dt(courant, max lambda) is stable: every eigenvalue of I + dt L + (dt L)^2/2
  // has modulus <= 1 (also at the capped courant 1 and at a courant twice the cap, which the
  // cap keeps at 0.8)
  std::mt19937 gen(23);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int n = 12;
  std::vector<Vec3> x(n), v(n);
  std::vector<double> V(n), irho(n);
  for (int i = 0; i < n; ++i) {
    x[i] = random_vec(gen, 0.0, 1.0), v[i] = random_vec(gen, -1.0, 1.0);
    V[i] = 0.5 + U(gen), irho[i] = 0.5 + U(gen);
  }
  const double alpha = 3.0;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> lambda(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Vec3 rij = x[i] - x[j];
      const double r = rij.norm(), gk_r = -(0.3 + U(gen)) * r;    // rhat.gk r < 0, any kernel
      const double vsig = resistivity_speed_cross(v[i] - v[j], rij, r);
      // dB_i depends on B_i - B_j: the columns i and j from the unit jumps
      const ResistivityPair p = resistivity_pair_both(V[i], V[j], irho[i], irho[j], alpha, vsig, gk_r, Vec3::UnitX(),
                                                      Vec3::UnitX());
      EXPECT_GE(p.rate, 0.0);
      EXPECT_NEAR(p.rate, -alpha * vsig * gk_r, 1e-15);
      L(i, i) += p.dB_i(0), L(i, j) -= p.dB_i(0);
      L(j, i) += p.dB_j(0), L(j, j) -= p.dB_j(0);
      lambda[i] += V[j] * p.rate, lambda[j] += V[i] * p.rate;
    }
  double lmax = 0.0;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(L(i, i), -lambda[i], 1e-13 * lambda[i]);
    EXPECT_NEAR(L.row(i).sum(), 0.0, 1e-13 * lambda[i]);
    lmax = std::max(lmax, lambda[i]);
  }
  for (double eta : {0.4, 1.0, 2.0}) {
    const double dt = explicit_decay_dt(eta, lmax);
    const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) + dt * L + 0.5 * dt * dt * L * L;
    const Eigen::VectorXcd ev = A.eigenvalues();
    for (int k = 0; k < n; ++k) EXPECT_LE(std::abs(ev(k)), 1.0 + 1e-12) << "eta " << eta;
  }
}

// ---------------- derivative accuracy on a lattice ----------------
// An unbounded simple cubic lattice (spacing dx = 1/ppw, unit mass density m = dx^3, optionally
// with a fixed pseudo-random displacement of each site) evaluated at randomly chosen sites:
// rho (with self) and C are computed from the neighbours of the site and of its neighbours,
// so there are no edges and the cost does not grow with the resolution. The fields have
// wavelength 1 in every direction, plus linear parts:
//   B = (sin ky + 0.3 sin kx, sin kz + 0.1 x, cos kx + 0.2 cos kz)     (div B != 0)
//   v = (0.5 sin kx + cos ky, sin kz + 0.3 x, 0.4 cos kz + sin kx),     k = 2 pi.
namespace {
using Idx = std::array<int, 3>;

double site_noise(const Idx &I, int d)    // in [-1, 1), fixed per site and direction (splitmix64)
{
  uint64_t z = uint64_t(uint32_t(I[0])) * 0x9E3779B97F4A7C15ULL ^ uint64_t(uint32_t(I[1])) * 0xC2B2AE3D27D4EB4FULL ^
      uint64_t(uint32_t(I[2])) * 0x165667B19E3779F9ULL ^ uint64_t(d + 1) * 0x27D4EB2F165667C5ULL;
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-52 - 1.0;
}

struct LatticeResult {
  double divB = 0, curlB = 0, sdivB = 0, ind = 0;    // max errors, relative (see below)
  double rho_dev = 0;                                // max |rho - 1|
  int neighbours = 0;
  // per-sample values, to compare SPH with LESPH
  std::vector<double> div_num, cinv;
  std::vector<Vec3> ind_num;
};

LatticeResult lattice_derivatives(bool lesph, int ppw, double hfact, double jitter, int samples)
{
  const Kernel K = Kernel::from_name("wendland/c4");
  const double dx = 1.0 / ppw, h = hfact * dx, H = Kernel::support(h), k = 2 * PI, m = dx * dx * dx;
  const double reach = H + 2 * std::sqrt(3.0) * jitter * dx;    // beyond it no site can interact
  const int R = int(std::ceil(reach / dx));
  std::vector<Idx> off;
  for (int a = -R; a <= R; ++a)
    for (int b = -R; b <= R; ++b)
      for (int c = -R; c <= R; ++c)
        if (std::sqrt(double(a * a + b * b + c * c)) * dx < reach) off.push_back({a, b, c});
  auto add = [](const Idx &a, const Idx &b) { return Idx{a[0] + b[0], a[1] + b[1], a[2] + b[2]}; };
  auto pos = [&](const Idx &I) {
    return Vec3((I[0] + 0.5 + jitter * site_noise(I, 0)) * dx, (I[1] + 0.5 + jitter * site_noise(I, 1)) * dx,
                (I[2] + 0.5 + jitter * site_noise(I, 2)) * dx);
  };
  auto Bf = [&](const Vec3 &p) {
    return Vec3(std::sin(k * p(1)) + 0.3 * std::sin(k * p(0)), std::sin(k * p(2)) + 0.1 * p(0),
                std::cos(k * p(0)) + 0.2 * std::cos(k * p(2)));
  };
  auto JB = [&](const Vec3 &p) {    // dB_a/dx_b
    Mat3 J = Mat3::Zero();
    J(0, 0) = 0.3 * k * std::cos(k * p(0));
    J(0, 1) = k * std::cos(k * p(1));
    J(1, 0) = 0.1;
    J(1, 2) = k * std::cos(k * p(2));
    J(2, 0) = -k * std::sin(k * p(0));
    J(2, 2) = -0.2 * k * std::sin(k * p(2));
    return J;
  };
  auto vf = [&](const Vec3 &p) {
    return Vec3(0.5 * std::sin(k * p(0)) + std::cos(k * p(1)), std::sin(k * p(2)) + 0.3 * p(0),
                0.4 * std::cos(k * p(2)) + std::sin(k * p(0)));
  };
  auto Jv = [&](const Vec3 &p) {
    Mat3 J = Mat3::Zero();
    J(0, 0) = 0.5 * k * std::cos(k * p(0));
    J(0, 1) = -k * std::sin(k * p(1));
    J(1, 0) = 0.3;
    J(1, 2) = k * std::cos(k * p(2));
    J(2, 0) = k * std::cos(k * p(0));
    J(2, 2) = -0.4 * k * std::sin(k * p(2));
    return J;
  };
  std::map<Idx, double> rho_cache;
  std::map<Idx, Mat3> cinv_cache;
  auto rho = [&](const Idx &I) {
    auto it = rho_cache.find(I);
    if (it != rho_cache.end()) return it->second;
    const Vec3 xi = pos(I);
    double s = 0.0;
    for (const Idx &o : off) s += m * K.w((xi - pos(add(I, o))).norm(), h);    // with self
    return rho_cache[I] = s;
  };
  auto cinv = [&](const Idx &I) {    // C^-1 = -sum_j V_j (W'/r) r_ij r_ij^T
    auto it = cinv_cache.find(I);
    if (it != cinv_cache.end()) return it->second;
    const Vec3 xi = pos(I);
    Mat3 Ci = Mat3::Zero();
    for (const Idx &o : off) {
      if (o == Idx{0, 0, 0}) continue;
      const Idx J = add(I, o);
      const Vec3 rij = xi - pos(J);
      const double r = rij.norm();
      add_correction_inverse(Ci, m / rho(J), K.dw_dr(r, h) / r, rij);
    }
    return cinv_cache[I] = Ci;
  };
  auto C = [&](const Idx &I) -> Mat3 {
    if (!lesph) return Mat3::Identity();
    const Correction corr = invert_correction(cinv(I), 1e6);
    EXPECT_FALSE(corr.fallback);
    return corr.C;
  };

  LatticeResult res;
  res.neighbours = 0;
  std::mt19937 gen(1);
  std::uniform_int_distribution<int> site(0, ppw - 1);    // one wavelength in each direction
  double G = 0.0, S = 0.0;
  for (int s = 0; s < samples; ++s) {
    rho_cache.clear();
    cinv_cache.clear();
    const Idx I{site(gen), site(gen), site(gen)};
    const Vec3 xi = pos(I), Bi = Bf(xi), vi = vf(xi);
    const double rhoi = rho(I);
    res.rho_dev = std::max(res.rho_dev, std::fabs(rhoi - 1.0));
    const Mat3 Ci = C(I);
    res.cinv.push_back(cinv(I)(0, 0));
    double Ci6[6];
    pack_symmetric(Ci, Ci6);
    Mat3 M = Mat3::Zero();    // sum_j V_j (B_j - B_i) (x) grad_i W(h_i), then times C_i
    double sdiv = 0.0;        // sum_j V_j (B_i + B_j).gbar = (rho_i/m_i) sum_j s_ij of the tensile correction
    Vec3 dB = Vec3::Zero();   // induction: sum_j of mhd_pair_both's dB_i
    int nn = 0;
    for (const Idx &o : off) {
      if (o == Idx{0, 0, 0}) continue;
      const Idx J = add(I, o);
      const Vec3 xj = pos(J), rij = xi - xj;
      const double r = rij.norm();
      if (!(r < H)) continue;
      ++nn;
      const Vec3 Bj = Bf(xj), vj = vf(xj);
      const double rhoj = rho(J), Vj = m / rhoj;
      double Cj6[6];
      pack_symmetric(C(J), Cj6);
      const double w = K.dw_dr(r, h) / (2 * r);    // w_i = w_j: one h
      add_difference_gradient(M, Vj, Vec3(Bj - Bi), 2 * w, rij);
      const Vec3 gbar = pair_gradient(lesph, w, Ci6, w, Cj6, rij);
      sdiv += Vj * (Bi + Bj).dot(gbar);
      dB += mhd_pair_both((m) / (rhoi), (m) / (rhoj), Bi, Bj, vi - vj, gbar).dB_i;
    }
    res.neighbours = std::max(res.neighbours, nn);
    M = M * Ci;
    const Mat3 J = JB(xi), V = Jv(xi);
    const Vec3 ind = V * Bi - Bi * V.trace();    // (B.grad) v - B div v
    G = std::max(G, J.norm());
    S = std::max(S, ind.norm());
    res.divB = std::max(res.divB, std::fabs(divergence(M) - J.trace()));
    res.curlB = std::max(res.curlB, (curl(M) - curl(J)).norm());
    res.sdivB = std::max(res.sdivB, std::fabs(sdiv - J.trace()));
    res.ind = std::max(res.ind, (dB - ind).norm());
    res.div_num.push_back(divergence(M));
    res.ind_num.push_back(dB);
  }
  // errors relative to the field-gradient scale max |grad B| (Frobenius) and, for the
  // induction, to max |(B.grad) v - B div v|
  res.divB /= G;
  res.curlB /= G;
  res.sdivB /= G;
  res.ind /= S;
  return res;
}

void print(const char *what, const LatticeResult &L)
{
  std::printf("  %s: div B %.2e  curl B %.2e  symmetric div B %.2e  induction %.2e  (max |rho-1| %.1e)\n",
              what, L.divB, L.curlB, L.sdivB, L.ind, L.rho_dev);
}
const LatticeResult &lesph_96()
{
  static const LatticeResult L = lattice_derivatives(true, 96, 1.2, 0.0, 200);
  return L;
}
}    // namespace

// Measured (wendland/c4, h = 1.2 dx: 56 neighbours in 2h, as Phantom's hfact 1.2; 200 sites):
//   particles per wavelength      24              48              96
//   LESPH  div B / curl B      3.4e-3/1.2e-2   8.4e-4/2.9e-3   2.1e-4/7.3e-4
//          induction           1.2e-2          2.9e-3          7.2e-4
//   SPH    div B / curl B      1.2e-2/4.0e-2   9.1e-3/3.1e-2   8.5e-3/2.9e-2
//          induction           4.0e-2          3.1e-2          2.9e-2
// The LESPH errors converge as (dx/lambda)^2 (a second-order difference: already the nearest
// neighbours alone give (k dx)^2/6 ~ 1e-2 at 24 per wavelength, so 1e-3 is not reachable there);
// the plain SPH ones stall at the lattice normalisation error 1 - (C^-1)_xx = 2.9% of the
// gradient. Hence 96 particles per wavelength (the unbounded lattice keeps it cheap).
TEST(MHDDerivatives, LatticeLESPH)
{
  const LatticeResult &L = lesph_96();
  print("LESPH, 96 per wavelength", L);
  EXPECT_EQ(L.neighbours, 56);
  EXPECT_LT(L.rho_dev, 2e-2);    // measured 1.3e-2 (the lattice sum of W with self)
  EXPECT_LT(L.divB, 1e-3);
  EXPECT_LT(L.curlB, 1e-3);
  EXPECT_LT(L.sdivB, 1e-3);    // on a perfect lattice sum_j V_j gbar = 0: equals the difference form
  EXPECT_LT(L.ind, 2e-3);
  // second order: half the resolution, about four times the error
  const LatticeResult L2 = lattice_derivatives(true, 48, 1.2, 0.0, 200);
  print("LESPH, 48 per wavelength", L2);
  EXPECT_GT(L2.divB, 3.0 * L.divB);
  EXPECT_LT(L2.divB, 5.0 * L.divB);
  EXPECT_GT(L2.ind, 3.0 * L.ind);
  EXPECT_LT(L2.ind, 5.0 * L.ind);
}

TEST(MHDDerivatives, LatticeSPH)
{
  const LatticeResult S = lattice_derivatives(false, 96, 1.2, 0.0, 200);
  const LatticeResult &L = lesph_96();
  print("SPH, 96 per wavelength", S);
  // dominated by the normalisation error of the lattice sum (measured 8.5e-3, 2.9e-2, 2.9e-2)
  EXPECT_LT(S.divB, 1e-2);
  EXPECT_LT(S.curlB, 3.5e-2);
  EXPECT_LT(S.sdivB, 1e-2);
  EXPECT_LT(S.ind, 3.5e-2);
  EXPECT_NEAR(S.cinv[0], 0.97135, 1e-4);
  // on a perfect lattice C = I/c with c = (C^-1)_xx: the SPH sums are exactly c times the LESPH ones
  ASSERT_EQ(S.div_num.size(), L.div_num.size());
  for (std::size_t s = 0; s < S.div_num.size(); ++s) {
    const double c = L.cinv[s];
    EXPECT_NEAR(S.div_num[s], c * L.div_num[s], 1e-10 * (1 + std::fabs(S.div_num[s])));
    EXPECT_LT((S.ind_num[s] - c * L.ind_num[s]).norm(), 1e-10 * (1 + S.ind_num[s].norm()));
  }
}

TEST(MHDDerivatives, PerturbedLatticeLESPH)
{
  // sites displaced by up to 5% of dx: the LESPH difference div B and curl B stay linear-exact
  // and accurate (measured 9.4e-4, 9.8e-4; plain SPH 3.8e-2, 5.5e-2). The symmetric forms are
  // not linear-exact: the symmetric div B carries the O(1) error B_i.sum_j V_j gbar (measured
  // 2.3 of the gradient scale, useless as a div B estimate: only the difference form feeds the
  // cleaning), and the conservative induction has 2.2e-2 (plain SPH 4.5e-2).
  const LatticeResult L = lattice_derivatives(true, 96, 1.2, 0.05, 100);
  print("LESPH, perturbed lattice", L);
  EXPECT_LT(L.divB, 1.5e-3);
  EXPECT_LT(L.curlB, 2e-3);
  EXPECT_LT(L.ind, 5e-2);
  const LatticeResult S = lattice_derivatives(false, 96, 1.2, 0.05, 100);
  print("SPH, perturbed lattice", S);
  EXPECT_GT(S.divB, 10 * L.divB);    // the correction matters off the lattice
}

// Tests of pair_style hypdiff/hydro mhd yes inside a LAMMPS instance: momentum to round-off,
// the semi-discrete energy rate zero to round-off, total (kinetic + thermal + magnetic) energy to the time error, thermo energy
// includes the magnetic energy, a uniform field in a gas at rest stays put, the evolved B drives
// fix hypdiff/diffusion align field B, the fields are declared only where asked, bad inputs.
#include "atom.h"
#include "fix.h"
#include "force.h"
#include "lmp_fixture.h"
#include "modify.h"
#include "pair_hypdiff_hydro.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

namespace {

// the 10^3 test glass as a magnetised gas: u, v and B from formulas, gamma 5/3
void mhd_scene(Lmp &l, const std::string &pair_args, const std::string &fluid_args = "integrate yes")
{
  const bool psi = pair_args.find("clean no") == std::string::npos;
  read_glass(l);
  l.cmds({"neighbor 0.5 bin", "neigh_modify every 1 delay 0 check yes",
          "fix fl all hypdiff/fluid " + fluid_args,
          "pair_style hypdiff/hydro recon no density mass kernel wendland/c4 neighbors 64 cutoff auto 1.6 mhd yes " + pair_args,
          "pair_coeff * *", "variable u0 atom 1.0+0.3*sin(2*PI*x/10)", "set group all d_u v_u0",
          "variable vx0 atom 0.3*sin(2*PI*y/10)", "variable vy0 atom 0.2*cos(2*PI*z/10)",
          "velocity all set v_vx0 v_vy0 0",
          "variable bx atom 0.7+0.2*sin(2*PI*z/10)", "variable by atom 0.4*cos(2*PI*x/10)",
          "set group all d2_B[1] v_bx", "set group all d2_B[2] v_by",
          "variable mvx atom mass*vx", "variable mvy atom mass*vy", "variable mvz atom mass*vz",
          // total energy: kinetic + thermal + magnetic m B^2/(2 rho) + cleaning m psit^2/(2 rho)
          std::string("variable e atom mass*(0.5*(vx*vx+vy*vy+vz*vz)+d_u+0.5*(d2_B[1]^2+d2_B[2]^2+d2_B[3]^2") +
              (psi ? "+d_psi^2" : "") + ")/d_rho)",
          "compute p all reduce sum v_mvx v_mvy v_mvz v_e", "compute pe all pair hypdiff/hydro",
          "thermo_style custom step dt c_p[*] c_pe[*] pe", "run 0 post no"});
}

}    // namespace

struct MHDCase {
  const char *name, *pair_args;
  double energy_tol;
  bool exact;    // mhd_energy exact: the error is the time integration's
};
class MHDConservation : public ::testing::TestWithParam<MHDCase> {};

// Total energy sum m (v^2/2 + u + B^2/(2 rho)) with the kernel-sum rho. With mhd_energy exact (the
// default) the pair terms conserve it (the semi-discrete rate vanishes to round-off: the test
// SemiDiscreteEnergyRateVanishes below), so what is left is the time error, falling with the step
// (measured over t = 3 at courant 0.4 / 0.2: gdsph -3.15e-5 / -1.02e-5, lesph -2.99e-5 / -9.8e-6,
// lesph recon -2.28e-5 / -8.5e-6, sph fast resistivity -5.1e-5 / -1.5e-5, lesph clean no -2.98e-5 /
// -9.8e-6). With mhd_energy gdsph (before issue 21) the magnetic energy followed the kernel-sum
// density while the induction and the magnetic pressure work follow the GDSPH rate rho sum_j V_j
// v_ij.gbar_ij: a truncation error the same at every step (SPH -3.1e-4 / -2.9e-4, LESPH
// -1.46e-3 / -1.44e-3 in this strongly sheared, beta ~ 2.5 scene).
TEST_P(MHDConservation, MomentumToRoundOffEnergyToTimeError)
{
  // without the Borve correction (which is not momentum conserving, by design) and without the
  // cleaning damping (which removes energy, by design) every pair term is conservative
  const auto &c = GetParam();
  auto energy_error = [&](const std::string &courant, double p_err[3]) {
    Lmp l;
    mhd_scene(l, std::string(c.pair_args) + " tensile no clean_sigma 0 courant " + courant);
    const double p0[3] = {l.eval("c_p[1]"), l.eval("c_p[2]"), l.eval("c_p[3]")};
    const double e0 = l.eval("c_p[4]");
    l.cmds({"variable t equal time", "fix stop all halt 1 v_t >= 3.0 error continue", "run 1000 post no"});
    for (int d = 0; d < 3; ++d) p_err[d] = l.eval("c_p[" + std::to_string(d + 1) + "]") - p0[d];
    EXPECT_GT(l.eval("time"), 2.99) << c.name;
    return (l.eval("c_p[4]") - e0) / e0;
  };
  double p_err[3];
  const double e_coarse = energy_error("0.4", p_err);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(p_err[d], 0.0, 1e-12) << c.name << " dim " << d;
  const double e_fine = energy_error("0.2", p_err);
  std::printf("%s: energy error %.3e (courant 0.4), %.3e (courant 0.2) over t = 3\n", c.name, e_coarse, e_fine);
  EXPECT_LT(std::fabs(e_coarse), c.energy_tol) << c.name;
  if (c.exact)
    // the time error of the KDK: halving the step cuts it (measured by 0.29 to 0.37)
    EXPECT_LT(std::fabs(e_fine), 0.5 * std::fabs(e_coarse)) << c.name;
  else
    // a truncation error of the operators, not of the time integration
    EXPECT_NEAR(e_fine / e_coarse, 1.0, 0.25) << c.name;
}

INSTANTIATE_TEST_SUITE_P(MHD, MHDConservation,
                         ::testing::Values(MHDCase{"gdsph", "gradient sph", 1e-4, true},
                                           MHDCase{"lesph", "gradient lesph", 1e-4, true},
                                           MHDCase{"lesph_recon", "gradient lesph recon yes", 1e-4, true},
                                           MHDCase{"sph_fast_resistivity", "gradient sph resist_speed fast", 1e-4, true},
                                           MHDCase{"lesph_no_clean", "gradient lesph clean no", 1e-4, true},
                                           MHDCase{"lesph_energy_gdsph", "gradient lesph mhd_energy gdsph", 2.5e-3, false}),
                         [](const auto &info) { return std::string(info.param.name); });

TEST(MHD, BorveCorrectionBreaksMomentumOnlyWithFieldDivergence)
{
  // the correction is -f(beta) B_i (div B)_i (symmetric form): with tensile yes momentum is no
  // longer exact, and its change follows the field's divergence: with the scene's divergence-free
  // field (div B only the discretisation's) it stays small against a field with a divergence
  // (B_x = 0.7 + 0.2 sin(2 pi x/10)); with tensile no the same divergent field keeps momentum to
  // round-off. (Before issue 23 the test checked only the energy.) The run stays stable and
  // conserves energy to the time error.
  auto drift = [](const std::string &tensile, bool divergent, double *energy = nullptr) {
    Lmp l;
    mhd_scene(l, "gradient lesph recon yes tensile " + tensile);
    if (divergent) l.cmds({"variable bx2 atom 0.7+0.2*sin(2*PI*x/10)", "set group all d2_B[1] v_bx2", "run 0 post no"});
    const double p0[3] = {l.eval("c_p[1]"), l.eval("c_p[2]"), l.eval("c_p[3]")}, e0 = l.eval("c_p[4]");
    l.cmd("run 20 post no");
    double dp = 0.0;
    for (int d = 0; d < 3; ++d) dp = std::max(dp, std::fabs(l.eval("c_p[" + std::to_string(d + 1) + "]") - p0[d]));
    if (energy) *energy = std::fabs(l.eval("c_p[4]") - e0) / e0;
    return dp;
  };
  double e_free = 1.0;
  const double free = drift("yes", false, &e_free), div = drift("yes", true), off = drift("no", true);
  std::printf("Borve momentum drift over 20 steps: div-free field %.3e, divergent field %.3e, tensile no %.3e\n",
              free, div, off);
  EXPECT_LT(off, 1e-12);
  EXPECT_GT(div, 1e-3);
  EXPECT_LT(free, 0.1 * div);
  EXPECT_LT(e_free, 5e-3);
}

TEST(MHD, ThermoEnergyIncludesMagneticEnergy)
{
  Lmp l;
  mhd_scene(l, "gradient lesph");
  // at run 0 the force pass sees the current state: pe = sum m (u + B^2/(2 rho)) (per atom in lj)
  l.cmds({"variable eb atom mass*0.5*(d2_B[1]^2+d2_B[2]^2+d2_B[3]^2)/d_rho", "variable eu atom mass*d_u",
          "compute sums all reduce sum v_eu v_eb", "run 0 post no"});
  EXPECT_NEAR(l.eval("c_pe[1]"), l.eval("c_sums[1]"), 1e-12 * l.eval("c_sums[1]"));
  EXPECT_NEAR(l.eval("c_pe[2]"), l.eval("c_sums[2]"), 1e-12 * l.eval("c_sums[2]"));
  EXPECT_NEAR(l.eval("pe") * 1000.0, l.eval("c_sums[1]") + l.eval("c_sums[2]"), 1e-10);
}

TEST(MHD, UniformFieldInGasAtRestStaysPut)
{
  // uniform u and B, v = 0: div B = 0 and the stress is uniform up to glass noise; LESPH's
  // linear-exact pair gradient leaves B uniform to round-off (the induction is linear in v,
  // and v stays at glass-noise level)
  Lmp l;
  mhd_scene(l, "gradient lesph");
  l.cmds({"velocity all set 0 0 0", "set group all d_u 1.0", "set group all d2_B[1] 0.5",
          "set group all d2_B[2] 0.5", "set group all d2_B[3] 0.0", "run 20 post no"});
  double vmax = 0.0, dbmax = 0.0;
  auto *atom = l.lmp->atom;
  int flag, cols;
  const int ib = atom->find_custom("B", flag, cols);
  ASSERT_GE(ib, 0);
  for (int i = 0; i < atom->nlocal; ++i)
    for (int d = 0; d < 3; ++d) {
      vmax = std::max(vmax, std::fabs(atom->v[i][d]));
      dbmax = std::max(dbmax, std::fabs(atom->darray[ib][i][d] - (d < 2 ? 0.5 : 0.0)));
    }
  const double cf = std::sqrt(5.0 / 3.0 * 2.0 / 3.0 + 0.5);
  std::printf("uniform field at rest: max |v|/c_f %.3e, max |dB|/|B| %.3e after t = %.3f\n", vmax / cf,
              dbmax / std::sqrt(0.5), l.eval("time"));
  EXPECT_LT(vmax / cf, 0.05);
  EXPECT_LT(dbmax / std::sqrt(0.5), 0.02);
}

TEST(MHD, FieldsDeclaredOnlyWithMHD)
{
  // a hydro scene declares no B and no psi (and no KDK copies of them)
  Lmp l;
  read_glass(l);
  l.cmds({"fix fl all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass neighbors 64", "pair_coeff * *"});
  int flag, cols;
  EXPECT_LT(l.lmp->atom->find_custom("B", flag, cols), 0);
  EXPECT_LT(l.lmp->atom->find_custom("psi", flag, cols), 0);
  EXPECT_EQ(l.lmp->modify->get_fix_by_id("fl_KDK_B"), nullptr);
  // mhd yes: B, psi and their copies; clean no: no psi
  l.cmd("pair_style hypdiff/hydro recon no density mass neighbors 64 mhd yes clean no");
  EXPECT_GE(l.lmp->atom->find_custom("B", flag, cols), 0);
  EXPECT_EQ(cols, 3);
  EXPECT_LT(l.lmp->atom->find_custom("psi", flag, cols), 0);
  EXPECT_NE(l.lmp->modify->get_fix_by_id("fl_KDK_B"), nullptr);
}

TEST(MHD, UserDefinedFieldIsReused)
{
  // a d2_B defined before (e.g. before read_data, so that a data file carries it) is the evolved one
  Lmp l;
  read_glass(l, "fix mag all property/atom d2_B 3 ghost yes");
  l.cmds({"fix fl all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass neighbors 64 mhd yes",
          "pair_coeff * *"});
  EXPECT_EQ(l.lmp->modify->get_fix_by_id("fl_B"), nullptr);
  EXPECT_NE(l.lmp->modify->get_fix_by_id("fl_KDK_B"), nullptr);
}

TEST(MHD, FieldReadFromADataFile)
{
  // a data file that carries B in a section of the user's fix property/atom (as a set-up script
  // would write it): read_data ... fix mag NULL mag, then the evolved field is that one
  const std::string file = std::string(::testing::TempDir()) + "mhd_field.data";
  {
    std::ifstream in(GLASS);
    std::ofstream out(file);
    std::string line, section;
    std::vector<std::pair<long, double>> bx;
    while (std::getline(in, line)) {
      out << line << "\n";
      if (line.rfind("Atoms", 0) == 0) section = "atoms";
      else if (!line.empty() && std::isalpha(static_cast<unsigned char>(line[0]))) section.clear();
      else if (section == "atoms" && !line.empty()) {
        std::istringstream is(line);
        long id, type;
        double x;
        is >> id >> type >> x;
        bx.emplace_back(id, x);
      }
    }
    out << "\nmag\n\n" << std::setprecision(17);
    for (const auto &p : bx) out << p.first << " " << 0.5 << " " << 0.1 * p.second << " 0\n";
  }
  Lmp l;
  l.cmds({"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
          "fix mag all property/atom d2_B 3 ghost yes", "read_data " + file + " fix mag NULL mag",
          "fix fl all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro recon no density mass neighbors 64 mhd yes",
          "pair_coeff * *", "set group all d_u 1.0", "variable dby atom abs(d2_B[2]-0.1*x)",
          "compute err all reduce max v_dby", "variable dbx atom abs(d2_B[1]-0.5)",
          "compute errx all reduce max v_dbx", "thermo_style custom step c_err c_errx", "run 0 post no"});
  EXPECT_LT(l.eval("c_err"), 1e-12);
  EXPECT_LT(l.eval("c_errx"), 1e-15);
  // the fluid evolves the user's field: no internal B fix, a short run changes it
  EXPECT_EQ(l.lmp->modify->get_fix_by_id("fl_B"), nullptr);
  l.cmds({"velocity all set 0.1 0 0 sum yes", "variable vy atom 0.2*sin(2*PI*x/10)", "velocity all set NULL v_vy NULL",
          "run 5 post no"});
  EXPECT_GT(l.eval("c_err"), 1e-8);
  std::remove(file.c_str());
}

// fix hypdiff/diffusion align field B reads the d2_B that the MHD evolves, with no extra input.
// Three channels step by step (run 1 at a time): A aligned with d2_B itself, C with a copy d2_Bc
// refreshed from d2_B before every step, D with a copy frozen at the initial field. If the
// channel follows the evolved field, A is C up to the field's change within one step, and both
// differ from D by what the field's turning does to the conduction. (The test asserted only that
// time advanced before issue 23.)
TEST(MHD, DiffusionAlignsWithTheEvolvedField)
{
  const int steps = 20;
  struct Run {
    std::vector<double> u;
    double dB = 0.0;    // largest change of d2_B over the run
  };
  auto run = [&](const std::string &field, bool refresh) {
    Lmp l;
    mhd_scene(l, "gradient lesph recon yes");
    l.cmds({"fix Bcopy all property/atom d2_Bc 3 ghost yes", "variable b1 atom d2_B[1]", "variable b2 atom d2_B[2]",
            "variable b3 atom d2_B[3]", "set group all d2_Bc[1] v_b1", "set group all d2_Bc[2] v_b2",
            "set group all d2_Bc[3] v_b3", "fix keep all store/state 0 d2_B[1] d2_B[2] d2_B[3]",
            "fix cond all hypdiff/diffusion kappa_par 0.05 kappa_perp 0 tau 0.1 align field " + field});
    for (int n = 0; n < steps; ++n) {
      if (refresh) l.cmds({"set group all d2_Bc[1] v_b1", "set group all d2_Bc[2] v_b2", "set group all d2_Bc[3] v_b3"});
      l.cmd("run 1 post no");
    }
    Run r;
    auto *atom = l.lmp->atom;
    int flag, cols;
    const int iu = atom->find_custom("u", flag, cols), ib = atom->find_custom("B", flag, cols);
    auto *keep = l.lmp->modify->get_fix_by_id("keep");
    r.u.assign(atom->natoms, 0.0);
    for (int i = 0; i < atom->nlocal; ++i) {
      r.u[atom->tag[i] - 1] = atom->dvector[iu][i];
      for (int d = 0; d < 3; ++d) r.dB = std::max(r.dB, std::fabs(atom->darray[ib][i][d] - keep->array_atom[i][d]));
    }
    return r;
  };
  const Run a = run("B", false), c = run("Bc", true), d = run("Bc", false);
  double ac = 0.0, ad = 0.0;
  for (size_t k = 0; k < a.u.size(); ++k) {
    ac = std::max(ac, std::fabs(a.u[k] - c.u[k]));
    ad = std::max(ad, std::fabs(a.u[k] - d.u[k]));
  }
  std::printf("align field B: the field changed by %.3e; u against the refreshed copy %.3e, against the frozen "
              "copy %.3e\n", a.dB, ac, ad);
  EXPECT_GT(a.dB, 0.05);        // the field does evolve
  EXPECT_GT(ad, 1e-5);          // and its turning matters to the conduction
  EXPECT_LT(ac, 0.05 * ad);     // which follows the evolved field
}

TEST(MHD, DivergenceDiagnostic)
{
  // compute hypdiff/atom divb = h |div B| / |B| (difference form): per atom exactly that of
  // divb_raw; small for the scene's divergence-free field, and for a field with a divergence the
  // analytic h |div B|/|B| on average (before issue 23 the test asserted mean >= 0, always true)
  Lmp l;
  mhd_scene(l, "gradient lesph");
  l.cmds({"compute dv all hypdiff/atom divb", "compute raw all hypdiff/atom divb_raw",
          "variable bn atom sqrt(d2_B[1]^2+d2_B[2]^2+d2_B[3]^2)",
          "variable chk atom abs(c_dv-d_h*abs(c_raw)/v_bn)", "compute chk all reduce max v_chk",
          "compute dvmean all reduce ave c_dv", "thermo_style custom step c_dvmean c_chk", "run 0 post no"});
  const double m_free = l.eval("c_dvmean");
  EXPECT_LT(l.eval("c_chk"), 1e-14);
  EXPECT_LT(m_free, 0.05);
  // B_x = 0.7 + 0.2 sin(2 pi x/10): div B = 0.04 pi cos(2 pi x/10)
  l.cmds({"variable bx2 atom 0.7+0.2*sin(2*PI*x/10)", "set group all d2_B[1] v_bx2",
          "variable exact atom d_h*abs(0.04*PI*cos(2*PI*x/10))/v_bn", "compute exact all reduce ave v_exact",
          "thermo_style custom step c_dvmean c_chk c_exact", "run 0 post no"});
  const double m_div = l.eval("c_dvmean"), m_exact = l.eval("c_exact");
  std::printf("mean h|div B|/|B|: divergence-free field %.3e; with a divergence %.3e (analytic %.3e)\n", m_free,
              m_div, m_exact);
  EXPECT_LT(l.eval("c_chk"), 1e-14);
  EXPECT_NEAR(m_div, m_exact, 0.1 * m_exact);
  EXPECT_LT(m_free, 0.02 * m_div);
}

TEST(MHD, NonFiniteFieldIsReportedOnItsAtom)
{
  // |B|^2 = inf on one atom: the hydro stops naming that atom (not a neighbour it spoiled), and
  // so does a diffusion channel aligned with B
  for (const bool diffusion : {false, true}) {
    std::vector<std::string> setup = {"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
                                      "read_data " + GLASS, "fix fl all hypdiff/fluid integrate yes",
                                      "pair_style hypdiff/hydro recon no density mass neighbors 64 mhd yes", "pair_coeff * *",
                                      "set group all d_u 1.0", "set group all d2_B[1] 0.5"};
    if (diffusion)
      setup = {"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p", "read_data " + GLASS,
               "fix fl all hypdiff/fluid static yes", "fix Bf all property/atom d2_B 3 ghost yes",
               "pair_style hypdiff neighbors 64", "pair_coeff * *", "set group all d_u 1.0",
               "set group all d2_B[1] 0.5", "fix diff all hypdiff/diffusion kappa_par 1 tau 1 align field B"};
    const std::string msg = error_of(setup, {"set atom 17 d2_B[2] 1e300", "set atom 17 d2_B[3] 1e300", "run 1 post no"});
    EXPECT_NE(msg.find("atom 17 has a non-finite"), std::string::npos) << msg;
  }
}

TEST(MHD, BadInputs)
{
  const std::vector<std::string> base = {"units lj", "atom_style atomic", "atom_modify map array",
                                         "boundary p p p", "read_data " + GLASS};
  auto with_fluid = base;
  with_fluid.push_back("fix fl all hypdiff/fluid integrate yes");
  struct Bad {
    std::vector<std::string> setup, cmds;
    std::string expect;
  };
  const std::vector<Bad> cases = {
      {base, {"pair_style hypdiff/hydro recon no density mass mhd yes"}, "define fix hypdiff/fluid before"},
      {base, {"fix fl all hypdiff/fluid", "pair_style hypdiff/hydro recon no density mass mhd yes"}, "integrate yes"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd maybe"}, "mhd"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes clean 2"}, "clean"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes clean_sigma -1"}, "clean_sigma"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes clean_sigma nan"}, "clean_sigma"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes resist_alpha -0.5"}, "resist_alpha"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes resist_alpha inf"}, "resist_alpha"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes resist_speed sound"}, "allowed: cross, fast"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes tensile sometimes"}, "tensile"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes mhd_energy kernel"}, "mhd_energy: unknown value 'kernel' (allowed: exact, gdsph)"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes clean_sigma"}, "clean_sigma"},
      {with_fluid, {"pair_style hypdiff/hydro recon no density mass mhd yes bogus 1"}, "resist_speed"},
      // a d2_B of the wrong shape
      {{"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
        "fix mag all property/atom d_B", "read_data " + GLASS, "fix fl all hypdiff/fluid integrate yes"},
       {"pair_style hypdiff/hydro recon no density mass mhd yes"}, "d2_B"},
      // the divergence diagnostic without MHD
      {with_fluid,
       {"pair_style hypdiff/hydro recon no density mass neighbors 64", "pair_coeff * *", "set group all d_u 1",
        "compute dv all hypdiff/atom divb", "dump d all custom 1 /dev/null c_dv", "run 0 post no"},
       "mhd yes"},
  };
  for (const auto &c : cases) {
    const std::string msg = error_of(c.setup, c.cmds);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.cmds.back() << " -> " << msg;
  }
}

// ---------------------------------------------------------------------------------------------
// issue 23: the explicit decay rates of the MHD terms are in the step limit
// ---------------------------------------------------------------------------------------------

// The cleaning damping sigma c_h/h: with clean_sigma 10 the pair Courant step (0.15) made
// sigma c_h dt/h ~ 2 and the energy of the unittest/inputs/mhd.in scene grew to 1e29 in 60 steps
// while dt collapsed (this scene: dt 0.15 against the bound 0.08, checked below). The
// limit is dt <= min(2 courant, 0.8)/(sigma c_h/h + max(div v, 0)/2) (hypdiff_mhd.h).
TEST(MHDStepLimit, CleaningDampingIsInTheStepLimit)
{
  Lmp l;
  mhd_scene(l, "gradient lesph recon yes clean_sigma 10");
  // the bound without the div v part (>= the limit, and close to it: div v is small here)
  l.cmds({"variable ch atom sqrt(10.0/9.0*d_u+(d2_B[1]^2+d2_B[2]^2+d2_B[3]^2)/d_rho)",
          "variable dtc atom 0.8*d_h/(10.0*v_ch)", "compute dtc all reduce min v_dtc", "run 0 post no"});
  const double dt0 = l.eval("dt"), bound = l.eval("c_dtc");
  EXPECT_LE(dt0, bound * (1.0 + 1e-12));
  EXPECT_GT(dt0, 0.9 * bound);
  const double e0 = l.eval("c_p[4]");
  l.cmds({"variable t equal time", "fix stop all halt 1 v_t >= 3.0 error continue", "run 200 post no"});
  EXPECT_GT(l.eval("time"), 2.99);
  EXPECT_LT(std::fabs(l.eval("c_p[4]") - e0) / e0, 1e-2);
  EXPECT_GT(l.eval("dt"), 0.5 * dt0);
}

// The artificial resistivity: lambda_i = sum_j V_j alpha_B v_sig,B |rhat.k_ij| is the diagonal of
// the resistive operator on B; with resist_alpha 10 (fast speed) the Courant step made
// lambda dt ~ 6 and the energy of the unittest/inputs/mhd.in scene grew to 1e149 in 70 steps.
// The limit min(2 courant, 0.8)/lambda scales as 1/alpha_B where it binds, and the run conserves
// energy.
TEST(MHDStepLimit, ResistivityIsInTheStepLimit)
{
  auto dt_at_setup = [](const std::string &alpha) {
    Lmp l;
    mhd_scene(l, "gradient sph resist_speed fast resist_alpha " + alpha);
    return l.eval("dt");
  };
  const double dt10 = dt_at_setup("10"), dt20 = dt_at_setup("20");
  EXPECT_NEAR(dt20 / dt10, 0.5, 1e-12);
  // alpha_B 1 (the default) is below the Courant step's bound: the step is the Courant one
  EXPECT_GT(dt_at_setup("1"), 5.0 * dt10);
  Lmp l;
  mhd_scene(l, "gradient sph resist_speed fast resist_alpha 10");
  const double e0 = l.eval("c_p[4]"), dt0 = l.eval("dt");
  l.cmds({"variable t equal time", "fix stop all halt 1 v_t >= 1.5 error continue", "run 400 post no"});
  EXPECT_GT(l.eval("time"), 1.49);
  EXPECT_LT(std::fabs(l.eval("c_p[4]") - e0) / e0, 1e-2);
  EXPECT_GT(l.eval("dt"), 0.5 * dt0);
}

// ---------------------------------------------------------------------------------------------
// issue 23: a bad or absurd value on one atom is named on that atom, with the quantity and value
// ---------------------------------------------------------------------------------------------

namespace {
// the magnetised gas of unittest/inputs/mhd.in (optionally with per-atom masses)
std::vector<std::string> bad_value_scene(const std::string &pair_extra, bool rmass = false)
{
  std::vector<std::string> s = {"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p"};
  if (rmass) s.push_back("fix m all property/atom rmass ghost yes");
  for (const std::string &c :
       {"read_data " + GLASS, std::string(rmass ? "set group all mass 1.0" : "mass 1 1.0"), std::string("neighbor 0.5 bin"),
        std::string("neigh_modify every 1 delay 0 check yes"), std::string("fix fl all hypdiff/fluid integrate yes"),
        "pair_style hypdiff/hydro density mass kernel wendland/c4 neighbors 64 gradient lesph recon yes mhd yes cutoff auto 1.6 " +
            pair_extra,
        std::string("pair_coeff * *"), std::string("variable u0 atom 1.0+0.5*sin(2*PI*x/lx)*cos(2*PI*y/ly)"),
        std::string("set group all d_u v_u0"), std::string("variable vx0 atom 0.3*sin(2*PI*y/ly)"),
        std::string("velocity all set v_vx0 0 0"), std::string("variable bx atom 0.8+0.2*sin(2*PI*z/lz)"),
        std::string("variable by atom 0.3*cos(2*PI*x/lx)"), std::string("set group all d2_B[1] v_bx"),
        std::string("set group all d2_B[2] v_by")})
    s.push_back(c);
  return s;
}
}    // namespace

struct BadValue {
  const char *name;
  std::string pair_extra;
  bool rmass;
  std::vector<std::string> cmds;
  std::vector<std::string> expect;    // every one in the message
};
class MHDBadValue : public ::testing::TestWithParam<BadValue> {};

// Before issue 23 each of these named a neighbour of atom 17 (234, 29, 663, 995) and blamed
// "the artificial viscosity overflows" (v, one huge B, a uniform huge B, a tiny mass), quoted a
// finite force for a non-finite du/dt (u, a huge mass), or ran on silently (psi never checked)
TEST_P(MHDBadValue, IsNamedOnItsAtomWithTheQuantity)
{
  const auto &c = GetParam();
  const std::string msg = error_of(bad_value_scene(c.pair_extra, c.rmass), c.cmds);
  for (const auto &e : c.expect) EXPECT_NE(msg.find(e), std::string::npos) << c.name << ": '" << e << "' in " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    MHD, MHDBadValue,
    ::testing::Values(
        BadValue{"huge_velocity", "", false, {"set atom 17 vx 1e150", "run 5 post no"},
                 {"atom 17 has a velocity v = (1e+150, 0, 0) for which the artificial viscosity"}},
        BadValue{"overflowing_velocity", "", false, {"set atom 17 vx 1e200", "run 5 post no"},
                 {"atom 17 has a non-finite kinetic energy", "1e+200"}},
        BadValue{"huge_field_one_atom", "", false, {"set atom 17 d2_B[1] 1e100", "run 5 post no"},
                 {"atom 17 has a magnetic field d2_B = (1e+100"}},
        BadValue{"huge_uniform_field", "", false, {"set group all d2_B[1] 1e100", "run 5 post no"},
                 {"has a magnetic field d2_B = (1e+100", "is the largest term of the non-finite force"}},
        BadValue{"overflowing_uniform_field", "", false, {"set group all d2_B[1] 1e160", "run 5 post no"},
                 {"has a non-finite magnetic energy density B^2/2 = inf: d2_B = (1e+160"}},
        BadValue{"overflowing_psi", "", false, {"set atom 17 d_psi 1e300", "run 5 post no"},
                 {"atom 17 has a non-finite cleaning energy", "1e+300"}},
        BadValue{"huge_u", "", false, {"set atom 17 d_u 1e300", "run 5 post no"},
                 {"atom 17 has u = 1e+300", "pressure force"}},
        BadValue{"tiny_mass_number_density", "density number", true, {"set atom 17 mass 1e-300", "run 5 post no"},
                 // with mhd_energy exact (issue 21) the overflow shows first in du/dt: named on atom 17
                 // with its mass and density all the same
                 {"atom 17 has a mass m = 1e-300", "d_rho = 1.0"}},
        BadValue{"huge_mass", "", true, {"set atom 17 mass 1e300", "run 5 post no"}, {"atom 17 has a mass m = 1e+300"}},
        BadValue{"huge_mass_number_density", "density number", true, {"set atom 17 mass 1e300", "run 5 post no"},
                 {"atom 17 has a mass m = 1e+300"}},
        BadValue{"overflowing_clean_sigma", "clean_sigma 1.7e308", false, {"run 5 post no"},
                 {"has a non-finite cleaning damping rate", "clean_sigma = 1.7e+308 is too large"}},
        BadValue{"overflowing_resist_alpha", "resist_alpha 1e308 resist_speed fast", false, {"run 5 post no"},
                 {"has a non-finite artificial resistivity rate", "resist_alpha = 1e+308 is too large"}}),
    [](const auto &info) { return std::string(info.param.name); });

// a NaN that no input command accepts (a fix or a restart could bring it): set in memory
TEST(MHDBadValue, NonFiniteVelocityAndPsiAreNamedOnTheirAtom)
{
  for (const char *what : {"v", "psi"}) {
    Lmp l;
    l.cmds(bad_value_scene(""));
    l.cmd("run 0 post no");
    auto *atom = l.lmp->atom;
    const int i = atom->map(17);
    ASSERT_GE(i, 0);
    int flag, cols;
    if (std::string(what) == "v") atom->v[i][1] = std::nan("");
    else atom->dvector[atom->find_custom("psi", flag, cols)][i] = std::nan("");
    std::string msg = "(no error)";
    try {
      l.cmd("run 1 post no");
    } catch (LAMMPS_NS::LAMMPSException &e) {
      msg = e.what();
    }
    const std::string expect = std::string(what) == "v" ? "atom 17 has a non-finite velocity v = (" : "atom 17 has a non-finite cleaning field d_psi";
    EXPECT_NE(msg.find(expect), std::string::npos) << what << ": " << msg;
  }
}

namespace {
// The semi-discrete rate of the total energy sum m (v^2/2 + u + B^2/(2 rho)) at the current state,
// from the pair terms alone: sum v.f + m du/dt + (m/rho) B.dB/dt - m B^2/(2 rho^2) drho/dt, with
// drho/dt of the kernel-sum density from a central difference of the positions along v (h solved
// to htol 1e-14 so that rho(x) is smooth). Parts in out[0..3] (kinetic, thermal, magnetic-B, magnetic-rho).
double energy_rate(Lmp &l, double out[4])
{
  auto *atom = l.lmp->atom;
  auto *pair = dynamic_cast<LAMMPS_NS::PairHypDiffHydro *>(l.lmp->force->pair);
  const int n = atom->nlocal;
  int flag, cols;
  const int irho = atom->find_custom("rho", flag, cols), iB = atom->find_custom("B", flag, cols);
  l.cmd("run 0 post no");
  std::vector<double> f(3 * n), dudt(n), dB(3 * n), rho(n), B(3 * n);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) f[3 * i + d] = atom->f[i][d], dB[3 * i + d] = pair->dBdt[i][d];
    for (int d = 0; d < 3; ++d) B[3 * i + d] = atom->darray[iB][i][d];
    dudt[i] = pair->dudt_hydro[i], rho[i] = atom->dvector[irho][i];
  }
  const double eps = 1e-5;
  std::vector<double> x0(3 * n), rp(n), rm(n);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) x0[3 * i + d] = atom->x[i][d];
  for (int s : {1, -1}) {
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) atom->x[i][d] = x0[3 * i + d] + s * eps * atom->v[i][d];
    l.cmd("run 0 post no");
    for (int i = 0; i < n; ++i) (s > 0 ? rp : rm)[i] = atom->dvector[irho][i];
  }
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) atom->x[i][d] = x0[3 * i + d];
  out[0] = out[1] = out[2] = out[3] = 0.0;
  for (int i = 0; i < n; ++i) {
    const double m = atom->mass[atom->type[i]];
    double b2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      out[0] += atom->v[i][d] * f[3 * i + d];
      out[2] += m / rho[i] * B[3 * i + d] * dB[3 * i + d];
      b2 += B[3 * i + d] * B[3 * i + d];
    }
    out[1] += m * dudt[i];
    out[3] -= m * b2 / (2.0 * rho[i] * rho[i]) * (rp[i] - rm[i]) / (2.0 * eps);
  }
  return out[0] + out[1] + out[2] + out[3];
}
}    // namespace

TEST(MHD, SemiDiscreteEnergyRateVanishes)
{
  // the semi-discrete dE/dt of sum m (v^2/2 + u + B^2/(2 rho)) from the pair terms alone, at a
  // state with random velocities and a non-uniform field: zero to the finite-difference error of
  // d rho/dt (2e-11 of the magnetic energy's rate here) with mhd_energy exact, for SPH and LESPH, with viscosity and
  // resistivity (both conservative); the Borve correction's work is what remains with tensile yes
  // (not conservative, by design); mhd_energy gdsph leaves B^2/(2 rho^2) (drho^G/dt - drho/dt)
  for (const char *grad : {"sph", "lesph"})
    for (const char *mode : {"exact", "gdsph"})
      for (const char *tens : {"no", "yes"}) {
        Lmp l;
        mhd_scene(l, std::string("gradient ") + grad + " recon yes clean no htol 1e-14 mhd_energy " + mode +
                         " tensile " + tens);
        l.cmds({"velocity all create 0.01 4928459 dist gaussian mom yes"});
        double p[4];
        const double r = energy_rate(l, p);
        // against the magnetic energy's rate (the viscous heating is far larger and cancels exactly)
        const double scale = std::fabs(p[2]) + std::fabs(p[3]);
        std::printf("%s mhd_energy %s tensile %s: dE/dt = %.3e (kin %.4e th %.4e magB %.4e magrho %.4e), relative %.3e\n",
                    grad, mode, tens, r, p[0], p[1], p[2], p[3], r / scale);
        const bool exact = std::string(mode) == "exact" && std::string(tens) == "no";
        if (exact) EXPECT_LT(std::fabs(r / scale), 1e-8) << grad;    // measured 2e-11
        else EXPECT_GT(std::fabs(r / scale), 1e-3) << grad << " " << mode << " " << tens;    // measured >= 1.4e-3
      }
}

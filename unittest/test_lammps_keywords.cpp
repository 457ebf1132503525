// Issue 23 §4: one meaning per keyword, in every style, parsed by one helper (hypdiff_keywords.h).
// The old spellings stop with the error naming the new one; logical keywords take LAMMPS'
// logicals; bad values of an enumeration are refused naming keyword and value; a keyword that
// several styles share is parsed alike (same values, same default, same message) in each.
#include "lmp_fixture.h"

#include "fix_hypdiff_diffusion.h"
#include "force.h"
#include "hypdiff_keywords.h"
#include "pair_hypdiff.h"
#include "pair_hypdiff_hydro.h"

#include <gtest/gtest.h>

#include <mpi.h>

namespace {

const std::vector<std::string> STATIC = {"fix fl all hypdiff/fluid static yes", PAIR_OK, "pair_coeff * *"};
const std::vector<std::string> GAS = {"fix fl all hypdiff/fluid integrate yes",
                                      "pair_style hypdiff/hydro neighbors 64", "pair_coeff * *"};

std::string error_after(const std::vector<std::string> &setup, const std::vector<std::string> &bad)
{
  std::vector<std::string> pre = {"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
                                  "read_data " + GLASS};
  pre.insert(pre.end(), setup.begin(), setup.end());
  return error_of(pre, bad);
}

Lmp scene(const std::vector<std::string> &cmds)
{
  Lmp l;
  read_glass(l);
  l.cmds(cmds);
  return l;
}

struct Renamed {
  const char *name;
  std::vector<std::string> setup, bad;
  std::string message;
};
class RenamedKeywords : public ::testing::TestWithParam<Renamed> {};

TEST_P(RenamedKeywords, StopWithTheNewName)
{
  const auto &r = GetParam();
  const std::string msg = error_after(r.setup, r.bad);
  EXPECT_NE(msg.find(r.message), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Issue23, RenamedKeywords,
    ::testing::Values(
        Renamed{"hydro_balsara", {"fix fl all hypdiff/fluid integrate yes"}, {"pair_style hypdiff/hydro balsara no"},
                "Illegal pair_style hypdiff/hydro keyword 'balsara': renamed to 'av_switch'"},
        Renamed{"diffusion_alpha", STATIC, {"fix d all hypdiff/diffusion kappa_par 1 tau 1 alpha 1"},
                "Illegal fix hypdiff/diffusion keyword 'alpha': renamed to 'diss_alpha'"},
        Renamed{"diffusion_beta", STATIC, {"fix d all hypdiff/diffusion kappa_par 1 tau 1 beta 1"},
                "Illegal fix hypdiff/diffusion keyword 'beta': renamed to 'diss_beta'"},
        Renamed{"diffusion_dtensor_pair", STATIC, {"fix d all hypdiff/diffusion kappa_par 1 tau 1 dtensor pair"},
                "Illegal fix hypdiff/diffusion value 'dtensor pair': renamed to 'dtensor harmonic'"},
        Renamed{"diffusion_diss_gradient_kernel", STATIC,
                {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_gradient kernel"},
                "Illegal fix hypdiff/diffusion value 'diss_gradient kernel': renamed to 'diss_gradient sph'"},
        Renamed{"diffusion_diss_gradient_pair", STATIC,
                {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_gradient pair"},
                "Illegal fix hypdiff/diffusion value 'diss_gradient pair': renamed to 'diss_gradient lesph'"},
        Renamed{"error_model", STATIC, {"compute e all hypdiff/error u slab kappa_par 1 model parabolic"},
                "Illegal compute hypdiff/error slab keyword 'model': renamed to 'mode'"},
        Renamed{"error_kappa", STATIC, {"compute e all hypdiff/error u ring kappa 1 tau 1"},
                "Illegal compute hypdiff/error ring keyword 'kappa': renamed to 'kappa_par'"},
        Renamed{"gradient_operator", STATIC, {"compute g all hypdiff/gradient d_u operator sph"},
                "Illegal compute hypdiff/gradient keyword 'operator': renamed to 'gradient'"}),
    [](const auto &info) { return std::string(info.param.name); });

// every logical keyword takes yes/no, on/off, true/false (utils::logical), in every style
TEST(Keywords, LogicalKeywordsTakeLammpsLogicals)
{
  for (const char *v : {"on", "off", "true", "false", "yes", "no"}) {
    const bool on = std::string(v) == "on" || std::string(v) == "true" || std::string(v) == "yes";
    Lmp s = scene({"fix fl all hypdiff/fluid static " + std::string(on ? v : "yes"),
                   std::string(PAIR_OK) + " selfcorr " + v, "pair_coeff * *",
                   "fix Bf all property/atom d2_B 3 ghost yes",
                   std::string("fix d all hypdiff/diffusion kappa_par 1 tau 1 recon ") + v + " diss_aligned " + v +
                       " dtreset " + v});
    auto *d = dynamic_cast<LAMMPS_NS::FixHypDiffDiffusion *>(s.lmp->modify->get_fix_by_id("d"));
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->recon_on(), on) << v;
    EXPECT_EQ(d->diss_aligned_on(), on) << v;
    EXPECT_EQ(d->dtreset, on) << v;
    Lmp g = scene({std::string("fix fl all hypdiff/fluid integrate ") + (on ? v : "true"),
                   std::string("pair_style hypdiff/hydro neighbors 64 recon ") + v + " mhd " + (on ? v : "no") +
                       " clean " + v + " tensile " + v});
    auto *h = dynamic_cast<LAMMPS_NS::PairHypDiffHydro *>(g.lmp->force->pair);
    ASSERT_NE(h, nullptr);
    EXPECT_EQ(h->recon, on) << v;
  }
  EXPECT_NE(error_after(STATIC, {"fix d all hypdiff/diffusion kappa_par 1 tau 1 diss_aligned maybe"})
                .find("Expected boolean parameter instead of 'maybe'"),
            std::string::npos);
}

struct BadValue {
  const char *name;
  std::vector<std::string> setup, bad;
  std::string message;
};
class BadEnumValues : public ::testing::TestWithParam<BadValue> {};

TEST_P(BadEnumValues, NameKeywordAndValue)
{
  const auto &b = GetParam();
  const std::string msg = error_after(b.setup, b.bad);
  EXPECT_NE(msg.find(b.message), std::string::npos) << msg;
}

const std::string DIFF = "fix d all hypdiff/diffusion kappa_par 1 tau 1 ";
INSTANTIATE_TEST_SUITE_P(
    Issue23, BadEnumValues,
    ::testing::Values(
        BadValue{"pair_hdef", {"fix fl all hypdiff/fluid"}, {"pair_style hypdiff hdef exact"},
                 "pair_style hypdiff hdef: unknown value 'exact' (allowed: smooth, count)"},
        BadValue{"pair_density", {"fix fl all hypdiff/fluid"}, {"pair_style hypdiff density volume"},
                 "pair_style hypdiff density: unknown value 'volume' (allowed: number, mass)"},
        BadValue{"hydro_resist_speed", {"fix fl all hypdiff/fluid integrate yes"},
                 {"pair_style hypdiff/hydro resist_speed slow"},
                 "pair_style hypdiff/hydro resist_speed: unknown value 'slow' (allowed: cross, fast)"},
        BadValue{"fluid_dt", {}, {"fix fl all hypdiff/fluid dt sometimes"},
                 "fix hypdiff/fluid dt: unknown value 'sometimes' (allowed: auto, fixed)"},
        BadValue{"diffusion_vdiss", STATIC, {DIFF + "vdiss fast"},
                 "fix hypdiff/diffusion vdiss: unknown value 'fast' (allowed: min, sound, signal, kappa)"},
        BadValue{"diffusion_align", STATIC, {DIFF + "align random"},
                 "fix hypdiff/diffusion align: unknown value 'random' (allowed: field, fixed, isotropic)"},
        BadValue{"diffusion_recon_gradient", STATIC, {DIFF + "recon_gradient pair"},
                 "fix hypdiff/diffusion recon_gradient: unknown value 'pair' (allowed: sph, lesph)"},
        BadValue{"error_axis", STATIC, {"compute e all hypdiff/error u slab kappa_par 1 tau 1 axis w"},
                 "compute hypdiff/error slab axis: unknown value 'w' (allowed: x, y, z)"},
        BadValue{"number_range", STATIC, {DIFF + "epsilon -1"},
                 "fix hypdiff/diffusion epsilon must be > 0, got -1"}),
    [](const auto &info) { return std::string(info.param.name); });

// one test per shared keyword: the same values, default and message in each style that has it

TEST(SharedKeyword, Gradient)
{
  const std::string want = "gradient: unknown value 'isph' (allowed: sph, lesph)";
  for (const std::string style : {"hypdiff", "hypdiff/glass"})
    EXPECT_NE(error_after({"fix fl all hypdiff/fluid"}, {"pair_style " + style + " gradient isph"}).find(want),
              std::string::npos) << style;
  EXPECT_NE(error_after({"fix fl all hypdiff/fluid integrate yes"}, {"pair_style hypdiff/hydro gradient isph"})
                .find(want), std::string::npos);
  EXPECT_NE(error_after(STATIC, {"compute g all hypdiff/gradient d_u gradient isph"}).find(want), std::string::npos);
  // the fix's two operator keywords take the same two values
  EXPECT_NE(error_after(STATIC, {DIFF + "recon_gradient isph"}).find("recon_" + want), std::string::npos);
  EXPECT_NE(error_after(STATIC, {DIFF + "diss_gradient isph"}).find("diss_" + want), std::string::npos);
  EXPECT_EQ(LAMMPS_NS::HypDiffKeywords::enum_values("gradient"), LAMMPS_NS::HypDiffKeywords::enum_values("recon_gradient"));
  EXPECT_EQ(LAMMPS_NS::HypDiffKeywords::enum_values("gradient"), LAMMPS_NS::HypDiffKeywords::enum_values("diss_gradient"));
  // lesph where the pair style computes no correction matrices: the same refusal in both
  EXPECT_NE(error_after({"fix fl all hypdiff/fluid static yes", "pair_style hypdiff gradient sph", "pair_coeff * *"},
                        {"compute g all hypdiff/gradient d_u gradient lesph", "run 0"})
                .find("gradient lesph needs pair_style hypdiff gradient lesph"), std::string::npos);
  EXPECT_NE(error_after({"fix fl all hypdiff/fluid static yes", "pair_style hypdiff gradient sph", "pair_coeff * *"},
                        {DIFF + "align fixed 1 0 0 diss_gradient lesph", "run 0"})
                .find("diss_gradient lesph needs pair_style hypdiff gradient lesph"), std::string::npos);
}

TEST(SharedKeyword, DensityDefaultIsNumberInEveryStyle)
{
  Lmp a = scene({"fix fl all hypdiff/fluid static yes", PAIR_OK, "pair_coeff * *"});
  Lmp b = scene({"fix fl all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro neighbors 64", "pair_coeff * *"});
  Lmp c = scene({"fix fl all hypdiff/fluid", "pair_style hypdiff/glass neighbors 64", "pair_coeff * *"});
  for (Lmp *l : {&a, &b, &c}) {
    auto *p = dynamic_cast<LAMMPS_NS::PairHypDiff *>(l->lmp->force->pair);
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(p->density_number) << l->lmp->force->pair_style;
  }
  Lmp m = scene({"fix fl all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro neighbors 64 density mass",
                 "pair_coeff * *"});
  EXPECT_FALSE(dynamic_cast<LAMMPS_NS::PairHypDiff *>(m.lmp->force->pair)->density_number);
}

TEST(SharedKeyword, ReconDefaultIsYesInEveryStyle)
{
  Lmp g = scene({"fix fl all hypdiff/fluid integrate yes", "pair_style hypdiff/hydro neighbors 64", "pair_coeff * *",
                 "fix d all hypdiff/diffusion kappa_par 1 tau 1 align isotropic"});
  EXPECT_TRUE(dynamic_cast<LAMMPS_NS::PairHypDiffHydro *>(g.lmp->force->pair)->recon);
  EXPECT_TRUE(dynamic_cast<LAMMPS_NS::FixHypDiffDiffusion *>(g.lmp->modify->get_fix_by_id("d"))->recon_on());
}

TEST(SharedKeyword, ModeOfTheFixAndTheExactSolution)
{
  const std::string want = "mode: unknown value 'elliptic' (allowed: hyperbolic, parabolic)";
  EXPECT_NE(error_after(STATIC, {"fix d all hypdiff/diffusion kappa_par 1 mode elliptic"}).find(want), std::string::npos);
  EXPECT_NE(error_after(STATIC, {"compute e all hypdiff/error u slab kappa_par 1 mode elliptic"}).find(want),
            std::string::npos);
  // both accept the same values
  EXPECT_EQ(error_after(STATIC, {"fix d all hypdiff/diffusion kappa_par 1 mode parabolic align isotropic",
                                 "compute e all hypdiff/error u slab kappa_par 1 mode parabolic"}),
            "(no error)");
}

TEST(SharedKeyword, CourantRangeInEveryStyle)
{
  EXPECT_NE(error_after({"fix fl all hypdiff/fluid integrate yes"}, {"pair_style hypdiff/hydro courant 0"})
                .find("pair_style hypdiff/hydro courant must be > 0, got 0"), std::string::npos);
  EXPECT_NE(error_after(STATIC, {DIFF + "courant 0"}).find("fix hypdiff/diffusion courant must be > 0, got 0"),
            std::string::npos);
}

TEST(SharedKeyword, GammaIsSetOncePerGas)
{
  // with a gas, its pair style owns gamma; the fix takes it and refuses its own
  const std::string msg = error_after(GAS, {"set group all d_u 1", DIFF + "align isotropic gamma 1.4", "run 0"});
  EXPECT_NE(msg.find("fix hypdiff/diffusion gamma: the gas's gamma is set by pair_style hypdiff/hydro gamma"),
            std::string::npos) << msg;
  // the same range in both places
  EXPECT_NE(error_after({"fix fl all hypdiff/fluid integrate yes"}, {"pair_style hypdiff/hydro gamma 1"})
                .find("gamma must be > 1, got 1"), std::string::npos);
  EXPECT_NE(error_after(STATIC, {DIFF + "gamma 1"}).find("gamma must be > 1, got 1"), std::string::npos);
}

TEST(SharedKeyword, FieldNamesTakeTheOptionalPrefix)
{
  // NAME and d_NAME are the same field in every style that names one
  EXPECT_EQ(error_after(STATIC, {"set group all d_u 1", "compute g1 all hypdiff/gradient u", "compute g2 all hypdiff/gradient d_u",
                                 "compute e1 all hypdiff/error u slab kappa_par 1 tau 1",
                                 "compute e2 all hypdiff/error d_u slab kappa_par 1 tau 1",
                                 "fix d1 all hypdiff/diffusion field u kappa_par 1 tau 1 align isotropic",
                                 "run 0"}),
            "(no error)");
  EXPECT_EQ(error_after({}, {"group res id 1", "fix fl all hypdiff/fluid integrate yes hold d_u res"}), "(no error)");
}

TEST(Keywords, UnknownKeywordListsTheValidOnes)
{
  const std::string msg = error_after(STATIC, {DIFF + "bogus 1"});
  EXPECT_NE(msg.find("Unknown fix hypdiff/diffusion keyword 'bogus' (allowed: field, kappa_par, kappa_perp, tau, "
                     "speed, mode, align"), std::string::npos) << msg;
  EXPECT_NE(msg.find("diss_alpha, diss_beta"), std::string::npos) << msg;
  const std::string hydro = error_after({"fix fl all hypdiff/fluid integrate yes"}, {"pair_style hypdiff/hydro bogus 1"});
  // the hydro's own keywords, then the engine's
  EXPECT_NE(hydro.find("(allowed: gamma, av_alpha"), std::string::npos) << hydro;
  EXPECT_NE(hydro.find("tensile, nu, kernel, neighbors"), std::string::npos) << hydro;
}

}    // namespace

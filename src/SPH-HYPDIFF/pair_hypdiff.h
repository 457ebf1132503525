/* -*- c++ -*- ----------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff, the neighbour-loop engine.

   Each force evaluation runs the passes a scene needs, with a ghost update between them:
     1. density: per-particle h from the neighbour number (hypdiff_density.h) and rho;
        forward comm of rho and h;
     2. geometry (LESPH): the correction matrix C_i (hypdiff_geometry.h);
     3. forces (derived styles; pair hypdiff/glass adds the glass-relaxation pressure).
   With fix hypdiff/fluid static yes, passes 1-2 run only when the neighbour list was rebuilt.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(hypdiff,PairHypDiff);
// clang-format on
#else

#ifndef LMP_PAIR_HYPDIFF_H
#define LMP_PAIR_HYPDIFF_H

#include "atom.h"
#include "hypdiff_geometry.h"
#include "hypdiff_kernel.h"
#include "hypdiff_physics.h"
#include "my_page.h"
#include "pair.h"

#include <string>
#include <vector>

namespace HypDiff {
class FusedChannel;
}

namespace LAMMPS_NS {
namespace HypDiffKeywords {
  class Parser;
}

class PairHypDiff : public Pair, public HypDiff::NeighbourEngine {
 public:
  // ---- HypDiff::NeighbourEngine: what fix hypdiff/fluid asks ----
  double neighbour_cutoff() const override { return cut_global; }
  int neighbour_cutoff_growths() const override { return cutoff_growths; }
  double largest_support() const override { return support_max; }
  bool cutoff_growth_pending() const override { return grow_pending; }
  bool grow_neighbour_cutoff() override { return grow_cutoff(); }
  void clear_cutoff_growth() override { grow_pending = false; }
  void check_type_pairs() const override { check_type_coverage(); }

  PairHypDiff(class LAMMPS *);
  ~PairHypDiff() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  enum class HDef { SMOOTH, COUNT };
  enum class Gradient { SPH, LESPH };

  // ---- model settings (read by computes and, later, physics modules) ----
  HypDiff::Kernel kernel;
  double nngb_target = 64.0;
  HDef hdef = HDef::SMOOTH;
  double htol = 1e-6;
  Gradient gradient = Gradient::LESPH;
  bool self_correction = true;
  double cond_max = 1e3;
  // density mass: rho_i = sum_j m_j W_ij (the standard sum); density number: rho_i = m_i n_i,
  // n_i = sum_j W_ij, so V_i = m_i/rho_i = 1/n_i depends on the positions only (the volume
  // elements of Saitoh & Makino 2013 / Hopkins 2013 with X = 1). Identical where the masses are
  // equal; across a density jump set by masses on one glass it keeps every particle's volume
  // (the mass sum gives the dilute particles next to the jump up to 1/300 of their volume).
  bool density_number = true;
  double f_self = 1.0;    // self-contribution factor in use

  // ---- per-atom results of the last geometry evaluation (local atoms) ----
  double **cmat = nullptr;    // C_i packed symmetric (xx yy zz xy xz yz); identity for SPH
  double *cond = nullptr;     // condition number of C_i^-1 (0 when gradient sph)
  double *nngb = nullptr;     // achieved neighbour number (smooth N_eff or count)
  int *ncount = nullptr;      // particles j != i with r_ij < H_i
  int *hiter = nullptr;       // N_eff evaluations in the h solve (negative: bisection used)
  int *fallback = nullptr;    // 1 where C_i = I was used because C_i^-1 was ill-conditioned
  bigint last_compute_step = -1;    // timestep of the last compute() (valid results)
  bigint geometry_evaluations = 0;  // how many times passes 1-2 ran (static mode: once per run)
  double support_max = 0.0;          // largest support 2h_i (all ranks): at init, and after every
                                     // density pass with cutoff auto
  // cutoff auto: set by the density pass when the largest support has used half of the cutoff's
  // margin; fix hypdiff/fluid then forces a reneighbouring and calls grow_cutoff()
  bool grow_pending = false;
  // Grows the cutoff to factor x support_max in the middle of a run (at a reneighbouring, before
  // the atoms migrate): new cutoffs in the neighbour bins, stencils and lists and in the ghost
  // cutoff. Returns false (and changes nothing) when neighbour lists of other styles exist.
  bool grow_cutoff();
  double cutoff() const { return cut_global; }
  // ---- the force pass's pairs, shared with physics modules ----
  // A module that sums over the same pairs (fix hypdiff/diffusion in a moving gas) sets
  // share_pairs_requested in its init() (reset by this style's init); a style whose force pass
  // visits the pairs r < max(H_i, H_j) once (provides_shared_pairs: hypdiff/hydro) then records
  // each pair as it goes: j and the kernel slopes W'(r, h_i)/r, W'(r, h_j)/r, 20 bytes a pair. The
  // list is the force pass's half list with newton on: a pair with a ghost j is on one rank only,
  // so a module adds the pair's side j to the ghost and reverse-communicates it.
  struct SharedPairs {
    std::vector<int> first, num, j;    // per local atom: [first, first + num) in j and w
    std::vector<double> w;              // 2 per pair: W'(r, h_i)/r, W'(r, h_j)/r
    bigint step = -1;                   // timestep of the force pass that wrote it
  };
  bool share_pairs_requested = false;
  SharedPairs shared_pairs;
  virtual bool provides_shared_pairs() const { return false; }
  // a style whose pair loop can run a diffusion channel as its module (fix hypdiff/diffusion
  // pairs fused) takes it (at every init, after its init_style) and returns true; false with
  // the reason otherwise
  virtual bool attach_channel(HypDiff::FusedChannel *, std::string &why)
  {
    why = "it has no pair loop with modules (pairs fused needs pair_style hypdiff/hydro)";
    return false;
  }
  // the channel's fix is deleted (unfix): the loop runs without it until the next init
  virtual void detach_channel(HypDiff::FusedChannel *) {}

  // Every pair of atom types must reach this style (the SPH sums need every neighbour): under
  // pair_style hybrid a type pair given to another sub-style, or to none, is skipped in this
  // style's neighbour lists. Errors naming the first such pair; called by fix hypdiff/fluid's
  // init (after the pair's init_one calls). hybrid/overlay with pair_coeff * * is fine.
  void check_type_coverage() const;
  int cutoff_growths = 0;    // grow_cutoff() calls since the pair style was defined

  class FixHypDiffFluid *fluid = nullptr;
  // set by physics modules in their init(): C_j of ghost atoms is needed (LESPH pair gradients),
  // and C_i is wanted even with gradient sph (linear-exact reconstruction gradients)
  bool ghost_cmat_requested = false;
  bool correction_requested = false;
  // set by a module that sums over own supports (field_gradients) in a static run: otherwise the
  // support list is released after the geometry pass (it is rebuilt at the next one), since
  // nothing reads it until then and it is a third of a static diffusion run's memory
  bool support_list_requested = false;
  // set by a style in its init_style (after the engine's): the density pass also keeps, per local
  // atom, the h-derivatives of the kernel sums at the converged h (the kernel-sum density's rate
  // needs them: mhd_energy exact), from the kernel values it has at hand: density_dh[3 i + 0..2] =
  // n_i = f_self W(0) + sum_j W_ij, dn_i/dh_i, drho_i/dh_i (the number or mass weights of rho)
  bool density_dh_requested = false;
  std::vector<double> density_dh;

  // The one gradient pass of the package, over any set of per-atom fields at once (v, B, u, ...):
  // for each field f (ncomp components, flat: ncomp values per atom, valid for ghosts) the tensor
  //   G_ab = sum_j V_j (f_j,a - f_i,a) d_b W_ij(h_i),  times C_i on the derivative index if corrected,
  // row-major (3 ncomp doubles) at grad + i grad_stride, for local atoms (only those in groupbit
  // when groupbit != 0). One neighbour traversal whatever the number of fields.
  struct GradientField {
    const double *value;
    int ncomp;
    double *grad;
    int grad_stride;
  };
  // any number of components: 1, 3, 4, 6, 7, 9, 10 (v, B, x, P) have unrolled instances, every
  // other count runs the same sums with a run-time record size
  void field_gradients(const GradientField *fields, int nfields, int groupbit, bool corrected) const;
  // sum_j V_j (f_j - f_i) grad_i W_ij(h_i), times C_i if corrected, for local atoms in groupbit,
  // at grad + i grad_stride. f must be valid for ghosts.
  void difference_gradient(const double *f, int groupbit, bool corrected, double *grad, int grad_stride) const;
  // Velocity gradient tensor; writes div v, curl v (4 columns). v must be valid for ghosts.
  void velocity_derivatives(double **v, int groupbit, bool corrected, double **out) const;
  const double *fluid_h() const;
  double mass_of(int i) const { return atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]]; }
  class NeighList *neighbor_list() const { return list; }

  // Calls f(j, r_ij, r) for every neighbour j of local atom i with 0 < r < H, r_ij = x_i - x_j.
  // Every neighbour pass of the package is built on this one traversal.
  template <class F> void for_each_in_support(int i, double H, F &&f) const;
  // The neighbours j of local atom i in list l that interact with it, 0 < r_ij < max(H_i, H_j)
  // (the symmetric pair passes: hydro forces, diffusion), optionally only those in groupbit;
  // written to out, their number returned. Branch-free compaction: whether a candidate of the
  // skin-inflated list is inside is unpredictable, a branch there mispredicts.
  int interacting_neighbours(int i, const class NeighList *l, std::vector<int> &out,
                             int groupbit = 0) const;
  // The same pairs, each once over the ranks, from the own-support lists of the density pass
  // (no walk of the skin-inflated list, no half list: one int per pair less): local i visits
  // j in its support when i is not in j's (r >= 2 h_j), or when it is and i has the pair's
  // side of a newton-on half list (halffull/newton: a local j > i, a ghost j "above" i; in a
  // triclinic box with its tolerance). The sides of the density pass's own test (r < 2h, the
  // same r), so the pair is counted once wherever both agree on r; a pair whose r the two ranks
  // of a periodic ghost round differently sits at the support's edge, where its terms vanish.
  int interacting_pairs(int i, std::vector<int> &out) const;
  // Calls f(j, r_ij, w_r) for the neighbours of local atom i with r_ij < 2 h_i, w_r =
  // W'(r_ij, h_i)/r_ij, from the support list the density pass keeps (no search of the
  // skin-inflated neighbour list, no square roots, no kernel evaluation).
  template <class F> void for_each_in_own_support(int i, F &&f) const;

 protected:
  double cut_global = 0.0;
  bool cut_auto = true;
  double cut_auto_factor = 1.3;
  int nmax = 0;
  enum CommStage { COMM_DENSITY, COMM_CMAT, COMM_RMASS };
  // per-atom masses of a fix property/atom without 'ghost yes' (no atom style carries them to
  // ghosts then): the engine sends them itself before each density pass
  bool comm_rmass = false;
  CommStage comm_stage = COMM_DENSITY;
  std::vector<double> rbuf, mbuf, sbuf, wbuf;
  mutable std::vector<double> grad_volume, grad_packed;    // scratch of field_gradients
  std::vector<int> jbuf, kbuf, lbuf, tbuf;    // density pass: candidates, their list positions, the list's
                                              // entries, the entries after the support
  std::vector<char> type_pair_used;    // (ntypes+1)^2: init_one(i, j) was called for i, j
  // own-support list of the last density pass: the first support_num[i] entries of i's full
  // neighbour list (the density pass moves them to the front, in the list's order: support_jp[i]
  // is firstneigh[i], entries masked with NEIGHMASK) and the kernel slope support_wp[i][k] =
  // W'(r_ij, h_i)/r_ij (every pass over the support needs it, not r: one kernel evaluation per
  // entry and step instead of one per pass). The slopes in LAMMPS pages (as its neighbour
  // lists): a growing vector would hold up to twice its data, and three times while it is
  // copied, at the peak of the memory a node can hold (issue 12)
  MyPage<double> *support_wpage = nullptr;
  int support_maxchunk = 0;
  bool support_valid = false;    // the pages hold the last density pass's supports
  void release_support_list();
  std::vector<const int *> support_jp;
  std::vector<double *> support_wp;
  int *support_num = nullptr;

  // the engine's passes need a full list (id 0); derived styles add theirs
  virtual void add_neighbor_requests();
  double grown_cutoff() const;
  void check_list_capacity();    // init_one: 'neigh_modify one' for the lists of cutoff + skin
  void reset_settings();
  void finish_settings();
  void grow_arrays();
  void density_pass();
  void geometry_pass();
  virtual void force_pass(int /*eflag*/, int /*vflag*/) {}
  virtual bool needs_ghost_cmat() const { return ghost_cmat_requested; }
  // A derived style whose own gradient pass evaluates C_i^-1 (the moment matrix is the gradient
  // of x, one more field of the same traversal) returns true for the runs where it does; the
  // geometry pass then leaves C_i to it (SPH operators with correction_requested only).
  virtual bool folds_correction() const { return false; }
  // C_i from its inverse (the moment sum), with the cond_max fallback: cmat, cond, fallback of i
  void store_correction(int i, const HypDiff::Mat3 &Cinv);
  // parses one keyword of the engine at the parser's position and advances it; derived styles
  // try their own keywords first (the parser lists every keyword tried when none matches)
  void parse_keyword(HypDiffKeywords::Parser &p);
};

}    // namespace LAMMPS_NS

#include "atom.h"
#include "hypdiff_geometry.h"
#include "neigh_list.h"

template <class F> void LAMMPS_NS::PairHypDiff::for_each_in_support(int i, double H, F &&f) const
{
  double **x = atom->x;
  const int *jlist = list->firstneigh[i];
  const int jnum = list->numneigh[i];
  const double Hsq = H * H;
  for (int jj = 0; jj < jnum; ++jj) {
    const int j = jlist[jj] & NEIGHMASK;
    const HypDiff::Vec3 rij(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
    const double rsq = rij.squaredNorm();
    if (rsq >= Hsq || rsq == 0.0) continue;
    f(j, rij, std::sqrt(rsq));
  }
}

template <class F> void LAMMPS_NS::PairHypDiff::for_each_in_own_support(int i, F &&f) const
{
  double **x = atom->x;
  const int *sj = support_jp[i];
  const double *sw = support_wp[i];
  const int num = support_num[i];
  for (int k = 0; k < num; ++k) {
    const int j = sj[k] & NEIGHMASK;
    const HypDiff::Vec3 rij(x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]);
    f(j, rij, sw[k]);
  }
}

#endif
#endif

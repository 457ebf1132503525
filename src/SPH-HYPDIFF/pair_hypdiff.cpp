/* ----------------------------------------------------------------------
   SPH-HYPDIFF: pair_style hypdiff (see doc/pair_hypdiff.rst).
------------------------------------------------------------------------- */

#include "pair_hypdiff.h"

#include "hypdiff_keywords.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_hypdiff_fluid.h"
#include "force.h"
#include "hypdiff_density.h"
#include "hypdiff_geometry.h"
#include "hypdiff_lmp_util.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace LAMMPS_NS;
using namespace HypDiff;

static constexpr double FOUR_PI_3 = 4.18879020478639098462;
// the h solve first looks for the support within this factor of the previous one
static constexpr double HSEARCH_WINDOW = 1.05;

/* ---------------------------------------------------------------------- */

PairHypDiff::PairHypDiff(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 0;
  restartinfo = 0;
  one_coeff = 1;
  manybody_flag = 1;
  no_virial_fdotr_compute = 1;    // the styles with forces tally their virial per pair
  comm_forward = 6;
  reset_settings();
}

PairHypDiff::~PairHypDiff()
{
  memory->destroy(cmat);
  memory->destroy(cond);
  memory->destroy(nngb);
  memory->destroy(ncount);
  memory->destroy(hiter);
  memory->destroy(fallback);
  memory->destroy(support_num);
  delete support_wpage;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

/* ----------------------------------------------------------------------
   pair_style hypdiff keyword value ...
------------------------------------------------------------------------- */

void PairHypDiff::settings(int narg, char **arg)
{
  reset_settings();
  HypDiffKeywords::Parser p(lmp, std::string("pair_style ") + force->pair_style, narg, arg, 0);
  while (p.more()) parse_keyword(p);
  finish_settings();
}

// a repeated pair_style command starts again from the defaults
void PairHypDiff::reset_settings()
{
  kernel = Kernel::from_name("wendland/c4");
  nngb_target = 64.0;
  hdef = HDef::SMOOTH;
  htol = 1e-6;
  gradient = Gradient::LESPH;
  self_correction = true;
  cond_max = 1e3;
  density_number = true;    // the default of every hypdiff style (issue 23 §4)
  cut_auto = true;
  cut_auto_factor = 1.3;
}

void PairHypDiff::finish_settings()
{
  f_self = self_correction ? kernel.self_factor(nngb_target) : 1.0;
  if (!(f_self > 0.0))
    error->all(FLERR, "pair_style {}: the {} self-contribution factor is {} at {} neighbours; use "
               "more neighbours or selfcorr no", force->pair_style, kernel.name(), f_self, nngb_target);
  // hdef smooth: N_eff(h) >= (4 pi/3) f_self W(0) (the particle itself) for every h, so a target
  // at or below it has no solution (the h solve would shrink h to 0 and not converge)
  const double n_self = FOUR_PI_3 * f_self * kernel.shape(0.0);
  if (hdef == HDef::SMOOTH && !(nngb_target > n_self * (1.0 + htol)))
    error->all(FLERR, "pair_style {} neighbors {}: below the minimum of the {} kernel, whose "
               "self-contribution alone gives a neighbour number of {:.4g} (selfcorr {}); use "
               "neighbors >= {} (or hdef count)", force->pair_style, nngb_target, kernel.name(), n_self,
               self_correction ? "yes" : "no", static_cast<int>(std::floor(n_self * (1.0 + htol))) + 1);
}

void PairHypDiff::parse_keyword(HypDiffKeywords::Parser &p)
{
  using namespace HypDiffKeywords;
  if (p.is("kernel")) {
    if (strcmp(p.value(1), "file") == 0) {
      const std::string path = utils::get_potential_file_path(p.value(2));
      if (path.empty())
        error->all(FLERR, "{} kernel file: cannot find '{}' (searched the current folder and "
                   "LAMMPS_POTENTIALS)", p.style, p.value(2));
      try {
        kernel = Kernel::from_file(path);
      } catch (const std::exception &e) {
        error->all(FLERR, "{} kernel file: {}", p.style, e.what());
      }
      p.skip(2);
    } else {
      try {
        kernel = Kernel::from_name(p.value(1));
      } catch (const std::exception &e) {
        error->all(FLERR, "{} kernel: {} or 'file <path>'", p.style, e.what());
      }
      p.skip(1);
    }
  } else if (p.is("neighbors")) {
    nngb_target = p.integer(8, 4096);
  } else if (p.is("hdef")) {
    hdef = p.choice() == 0 ? HDef::SMOOTH : HDef::COUNT;
  } else if (p.is("htol")) {
    htol = p.number(within(1e-14, 0.1));
  } else if (p.is("gradient")) {
    gradient = p.choice() == 0 ? Gradient::SPH : Gradient::LESPH;
  } else if (p.is("cutoff")) {
    if (strcmp(p.value(1), "auto") == 0) {
      cut_auto = true;
      p.skip(1);
      p.optional_number(cut_auto_factor, within(1.0, 10.0));
    } else {
      cut_auto = false;
      cut_global = p.number(above(0.0));
    }
  } else if (p.is("selfcorr")) {
    self_correction = p.logical();
  } else if (p.is("density")) {
    density_number = p.choice() == 0;
  } else if (p.is("cond_max")) {
    cond_max = p.number(at_least(1.0));
  } else {
    p.unknown();
  }
}

/* ---------------------------------------------------------------------- */

void PairHypDiff::coeff(int narg, char **arg)
{
  if (narg != 2)
    error->all(FLERR, "pair_coeff for pair_style hypdiff takes exactly '* *' (got {} args)", narg);
  if (strcmp(arg[0], "*") != 0 || strcmp(arg[1], "*") != 0)
    error->all(FLERR, "pair_coeff for pair_style hypdiff must be '* *': every type is fluid");
  if (!allocated) {
    allocated = 1;
    const int n = atom->ntypes;
    memory->create(setflag, n + 1, n + 1, "pair:setflag");
    memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  }
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = i; j <= atom->ntypes; ++j) setflag[i][j] = 1;
}

/* ---------------------------------------------------------------------- */

void PairHypDiff::init_style()
{
  auto fixes = modify->get_fix_by_style("^hypdiff/fluid$");
  if (fixes.empty())
    error->all(FLERR, "pair_style {} requires fix hypdiff/fluid to be defined first", force->pair_style);
  fluid = dynamic_cast<FixHypDiffFluid *>(fixes[0]);
  // the state may have lost an internal fix property/atom (unfix) since the last run: this runs
  // before the fluid's own init and reads h
  fluid->resolve_state();
  if (domain->dimension != 3) error->all(FLERR, "pair_style {} requires dimension 3", force->pair_style);
  if (force->newton_pair == 0)
    error->all(FLERR, "pair_style {} requires newton pair on", force->pair_style);
  // one engine per scene (a hybrid style could hold two): the fluid and the other styles find
  // it by HypDiffUtil::engine()
  if (HypDiffUtil::engine(lmp) != this)
    error->all(FLERR, "pair_style {}: at most one hypdiff style (hypdiff, hypdiff/glass, hypdiff/hydro) "
               "per scene", force->pair_style);
  if (update->whichflag == 2)
    error->all(FLERR, "pair_style {}: minimize is not supported (the SPH forces derive from no "
               "potential energy the minimizer could lower; relax a glass with pair_style "
               "hypdiff/glass and fix nve/limit or fix viscous in a run)", force->pair_style);
  type_pair_used.assign(static_cast<size_t>(atom->ntypes + 1) * (atom->ntypes + 1), 0);
  // per-atom masses reach ghosts with the atom style's border fields (sphere, ellipsoid, ...);
  // those of a fix property/atom only with its 'ghost yes': then the engine sends them itself
  const auto &border = atom->avec->fields_border;
  comm_rmass = atom->rmass_flag && std::find(border.begin(), border.end(), "rmass") == border.end();
  add_neighbor_requests();
  // cutoff auto also covers the supports of a continued run (h of every atom known)
  double local = 0.0;
  const double *h = fluid->h();
  for (int i = 0; i < atom->nlocal; ++i)
    if (std::isfinite(h[i])) local = std::max(local, 2.0 * h[i]);
  MPI_Allreduce(&local, &support_max, 1, MPI_DOUBLE, MPI_MAX, world);
  grow_pending = false;
  // physics modules set these again in their init(), which runs after this one
  ghost_cmat_requested = false;
  correction_requested = false;
  share_pairs_requested = false;
  support_list_requested = false;
  density_dh_requested = false;
}

void PairHypDiff::add_neighbor_requests()
{
  neighbor->add_request(this, NeighConst::REQ_FULL);
}

/* ----------------------------------------------------------------------
   cutoff auto: factor x the larger of the support radius of a particle at the mean number
   density, H = (3 N / (4 pi n))^(1/3), and the largest support 2h_i the atoms carry (a
   continued run). Re-evaluated at every init (each run); grown during a run (grow_cutoff()).
------------------------------------------------------------------------- */

double PairHypDiff::init_one(int i, int j)
{
  const size_t n = atom->ntypes + 1;
  if (type_pair_used.size() == n * n) type_pair_used[i * n + j] = type_pair_used[j * n + i] = 1;
  if (cut_auto) {
    const double volume = domain->xprd * domain->yprd * domain->zprd;
    if (atom->natoms <= 0 || volume <= 0.0)
      error->all(FLERR, "pair_style hypdiff cutoff auto needs atoms in a box");
    const double n = atom->natoms / volume;
    cut_global = cut_auto_factor * std::max(std::cbrt(nngb_target / (FOUR_PI_3 * n)), support_max);
  }
  check_list_capacity();
  return cut_global;
}

/* ----------------------------------------------------------------------
   LAMMPS' neighbour build writes all of an atom's candidates into its page before it compares
   their number with 'neigh_modify one' (npair_bin.cpp: "Neighbor list overflow" comes after the
   writes): a list that outgrows 'one' writes past its page, a heap overflow that segfaults or
   corrupts memory depending on the heap layout. Size 'one' from the mean number density here,
   before neighbor->init() creates the pages; refuse a skin larger than the cutoff whose lists
   would not fit (units lj's default skin 0.3 in a box of SPH scale) and absurd lists (> 1e6).
------------------------------------------------------------------------- */

void PairHypDiff::check_list_capacity()
{
  const double volume = domain->xprd * domain->yprd * domain->zprd;
  if (atom->natoms <= 0 || !(volume > 0.0)) return;
  const double reach = cut_global + neighbor->skin;
  const double need = 1.5 * (atom->natoms / volume) * FOUR_PI_3 * reach * reach * reach;
  if (need <= neighbor->oneatom) return;
  if (neighbor->skin > cut_global || need > 1e6)
    error->all(FLERR, "pair_style {}: cutoff {:.6g} + neighbor skin {:.6g} hold ~{:.3g} neighbour "
               "candidates per atom at the mean density (neigh_modify one {}; raised automatically "
               "up to 1e6 where the skin is below the cutoff): use a skin of a fraction of the "
               "cutoff, e.g. neighbor {:.3g} bin (units lj's default skin is 0.3), or a smaller "
               "cutoff", force->pair_style, cut_global, neighbor->skin, need / 1.5, neighbor->oneatom,
               0.1 * cut_global);
  neighbor->oneatom = static_cast<int>(need);
  neighbor->pgsize = std::max(neighbor->pgsize, 10 * neighbor->oneatom);
}

void PairHypDiff::check_type_coverage() const
{
  const int n = atom->ntypes;
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j)
      if (type_pair_used.size() == static_cast<size_t>(n + 1) * (n + 1) &&
          !type_pair_used[static_cast<size_t>(i) * (n + 1) + j])
        error->all(FLERR, "pair_style {}: the hypdiff sub-style must act on every pair of atom types "
                   "(the SPH sums need every neighbour), but types {} {} are assigned to another "
                   "sub-style or to none; add other pair styles on the same atoms with pair_style "
                   "hybrid/overlay and pair_coeff * * <hypdiff style>", force->pair_style, i, j);
}

/* ----------------------------------------------------------------------
   cutoff growth during a run (cutoff auto). The trigger leaves half of the margin factor - 1
   unused, so that the supports, which change by a small fraction per step, stay inside the
   old cutoff until the forced reneighbouring of the next step. LAMMPS re-initialises its
   neighbour machinery without re-creating the lists when the requests are the same: the pair
   re-issues its own requests, so this is only done when all lists are the pair's own (other
   styles' requests would be lost); otherwise the run goes on and stops with the "needs kernel
   support beyond the neighbour cutoff" error if a support outgrows the cutoff.
------------------------------------------------------------------------- */

static double growth_factor(double cut_auto_factor) { return std::max(cut_auto_factor, 1.1); }

double PairHypDiff::grown_cutoff() const { return growth_factor(cut_auto_factor) * support_max; }

bool PairHypDiff::grow_cutoff()
{
  // a sub-style of pair_style hybrid: the neighbour machinery takes its cutoffs from the hybrid
  if (force->pair != this) return false;
  for (int k = 0; k < neighbor->nlist; ++k)
    if (neighbor->lists[k]->requestor != this) return false;
  const double old_cut = cut_global;
  cut_global = std::max(cut_global, grown_cutoff());
  // the per-atom list capacity (neigh_modify one) must hold the candidates of the larger
  // cutoff: the largest count now, scaled with the volume, with 50 % to spare for compression
  // before the next growth
  int local_count = 0, max_count = 0;
  for (int ii = 0; ii < list->inum; ++ii) local_count = std::max(local_count, list->numneigh[list->ilist[ii]]);
  MPI_Allreduce(&local_count, &max_count, 1, MPI_INT, MPI_MAX, world);
  const double skin = neighbor->skin;
  const double need = 1.5 * max_count * std::pow((cut_global + skin) / (old_cut + skin), 3);
  if (need > neighbor->oneatom) {
    neighbor->oneatom = static_cast<int>(std::min(need, 1e8));
    neighbor->pgsize = std::max(neighbor->pgsize, 10 * neighbor->oneatom);
  }
  for (int i = 1; i <= atom->ntypes; ++i)
    for (int j = 1; j <= atom->ntypes; ++j) cutsq[i][j] = cut_global * cut_global;
  cutforce = cut_global;
  add_neighbor_requests();
  neighbor->init();          // the same requests: the lists are kept (or, after a change of
                             // 'one', re-created for this pair alone) with the new cutoffs
  neighbor->setup_bins();    // bins and stencils for the new cutoff
  comm->setup();             // ghost cutoff (this runs before the atoms migrate)
  grow_pending = false;
  ++cutoff_growths;
  if (comm->me == 0)
    utils::logmesg(lmp, "pair_style {}: cutoff grown from {:.6g} to {:.6g} at step {} (largest "
                   "support 2h = {:.6g}; neigh_modify one {})\n", force->pair_style, old_cut,
                   cut_global, update->ntimestep, support_max, neighbor->oneatom);
  return true;
}

/* ---------------------------------------------------------------------- */


void PairHypDiff::grow_arrays()
{
  if (atom->nmax <= nmax) return;
  nmax = atom->nmax;
  memory->destroy(cmat);
  memory->destroy(cond);
  memory->destroy(nngb);
  memory->destroy(ncount);
  memory->destroy(hiter);
  memory->destroy(fallback);
  memory->destroy(support_num);
  support_jp.assign(nmax, nullptr);
  support_wp.assign(nmax, nullptr);
  memory->create(support_num, nmax, "hypdiff:support_num");
  memory->create(cmat, nmax, 6, "hypdiff:cmat");
  memory->create(cond, nmax, "hypdiff:cond");
  memory->create(nngb, nmax, "hypdiff:nngb");
  memory->create(ncount, nmax, "hypdiff:ncount");
  memory->create(hiter, nmax, "hypdiff:hiter");
  memory->create(fallback, nmax, "hypdiff:fallback");
}

/* ---------------------------------------------------------------------- */

void PairHypDiff::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  // (a module that asks for the support list after it was released: the passes run again)
  const bool geometry_current = fluid->static_particles && neighbor->ago != 0 &&
      last_compute_step >= 0 && nmax >= atom->nmax && (support_valid || !support_list_requested);
  if (!geometry_current) {
    grow_arrays();
    if (comm_rmass) {
      comm_stage = COMM_RMASS;
      comm->forward_comm(this, 1);
    }
    density_pass();
    comm_stage = COMM_DENSITY;
    comm->forward_comm(this, 2);
    geometry_pass();
    if (needs_ghost_cmat()) {
      comm_stage = COMM_CMAT;
      comm->forward_comm(this, 6);
    }
    ++geometry_evaluations;
    if (fluid->static_particles && !support_list_requested) release_support_list();
  }
  force_pass(eflag, vflag);
  last_compute_step = update->ntimestep;
}

void PairHypDiff::release_support_list()
{
  delete support_wpage;
  support_wpage = nullptr;
  support_maxchunk = 0;
  support_valid = false;
}

/* ----------------------------------------------------------------------
   pass 1: h and rho for every local atom from its neighbours within the cutoff
------------------------------------------------------------------------- */

void PairHypDiff::density_pass()
{
  double **x = atom->x;
  double *h = fluid->h();
  double *rho = fluid->rho();
  const tagint *tag = atom->tag;
  const double cutsq_all = cut_global * cut_global;
  const double h_max = 0.5 * cut_global;

  tagint bad_cut = 0, bad_conv = 0, bad_rho = 0;
  tagint same_a = 0, same_b = 0;    // two atoms at one position (the kernel gradients are 0/0)
  // the pages hold chunks of up to 'neigh_modify one' (the bound of a list's jnum) each
  if (!support_wpage || support_maxchunk != neighbor->oneatom) {
    delete support_wpage;
    support_maxchunk = neighbor->oneatom;
    support_wpage = new MyPage<double>();
    const int pagesize = std::max(neighbor->pgsize, 10 * support_maxchunk);
    if (support_wpage->init(support_maxchunk, pagesize))
      error->one(FLERR, "pair_style hypdiff: cannot allocate the support list's pages (neigh_modify one {} "
                 "page {})", support_maxchunk, pagesize);
  }
  support_wpage->reset();
  support_valid = true;
  if (density_dh_requested) density_dh.resize(3 * static_cast<size_t>(atom->nlocal));
  double need_h = 0.0, bad_rho_val = 0.0, bad_conv_val = 0.0;

  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    rbuf.resize(jnum + 1);
    mbuf.resize(jnum + 1);
    jbuf.resize(jnum + 1);
    kbuf.resize(jnum + 1);
    int n = 0, nzero = 0;
    // branch-free compaction (whether a candidate is inside is unpredictable: a branch there
    // mispredicts for a good part of the list), then the square roots in one loop
    auto gather = [&](double rsq_max) {
      n = 0;
      const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
      for (int jj = 0; jj < jnum; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        const double dx = xi - x[j][0], dy = yi - x[j][1], dz = zi - x[j][2];
        const double rsq = dx * dx + dy * dy + dz * dz;
        rbuf[n] = rsq;
        jbuf[n] = j;
        kbuf[n] = jj;
        n += rsq < rsq_max;
        nzero += rsq == 0.0;
      }
      for (int k = 0; k < n; ++k) rbuf[k] = std::sqrt(rbuf[k]);
      if (density_number)
        std::fill(mbuf.begin(), mbuf.begin() + n, 1.0);
      else
        for (int k = 0; k < n; ++k) mbuf[k] = mass_of(jbuf[k]);
    };
    auto solve = [&](double h_limit) {
      if (hdef == HDef::SMOOTH)
        return solve_h_smooth(kernel, rbuf.data(), n, nngb_target, htol, h[i], h_limit, f_self);
      // the count solve reorders its input: give it a copy, rbuf stays paired with mbuf
      sbuf.assign(rbuf.begin(), rbuf.begin() + n);
      return solve_h_count(sbuf.data(), n, static_cast<int>(nngb_target), h_limit);
    };
    // Candidates first from a window around the previous support (h changes little per step):
    // N(H) grows monotonically with H, so a root found below the window edge, with every
    // particle inside the window present, is the root over the whole cutoff. Otherwise retry
    // with the whole cutoff. This skips most square roots and kernel evaluations of the
    // skin-inflated list.
    const double h_window = HSEARCH_WINDOW * h[i];
    HResult hr;
    bool found = false;
    if (h_window > 0.0 && h_window < h_max) {
      gather(4.0 * h_window * h_window);
      hr = solve(h_window);
      found = hr.status == HStatus::CONVERGED;
    }
    if (!found) {
      const int window_iterations = hr.iterations;    // 0 when no window was tried
      gather(cutsq_all);
      hr = solve(h_max);
      hr.iterations += window_iterations;    // compute hypdiff/atom hiter counts both
    }
    if (nzero && !same_a) {
      for (int jj = 0; jj < jnum; ++jj) {
        const int j = jlist[jj] & NEIGHMASK;
        if (x[i][0] == x[j][0] && x[i][1] == x[j][1] && x[i][2] == x[j][2]) {
          same_a = std::min(tag[i], tag[j]), same_b = std::max(tag[i], tag[j]);
          break;
        }
      }
    }
    if (hr.status == HStatus::NEED_LARGER_CUTOFF) {
      if (!bad_cut) bad_cut = tag[i], need_h = hr.h_needed;
    } else if (hr.status == HStatus::NOT_CONVERGED) {
      if (!bad_conv) bad_conv = tag[i], bad_conv_val = hr.nngb;
    }
    h[i] = hr.h;
    nngb[i] = hr.nngb;
    hiter[i] = hr.bisected ? -hr.iterations : hr.iterations;
    // keep the particles inside the support: every later pass over i's own support uses them.
    // They go to the front of i's own entries of the full list, in the list's order, the others
    // after them in theirs (a stable partition): the support is the list's first support_num[i]
    // entries, with no copy of its own (one int per kernel neighbour less)
    const double H = 2.0 * hr.h;
    double *sw = support_wpage->vget();    // room for maxchunk >= jnum >= n
    if (!sw) error->one(FLERR, "pair_style hypdiff: out of memory for the support list");
    int inside = 0;
    for (int k = 0; k < n; ++k) {    // branch-free compaction, as in gather()
      const double r = rbuf[k];
      const double m = mbuf[k];
      kbuf[inside] = kbuf[k];
      rbuf[inside] = r;
      mbuf[inside] = m;
      inside += r < H;
    }
    // (after the first step the supports are mostly in place already: nothing to move then)
    bool in_place = true;
    for (int k = 0; k < inside; ++k) in_place &= kbuf[k] == k;
    if (!in_place) {
      lbuf.assign(jlist, jlist + jnum);    // the entries as the list has them (special bits too)
      tbuf.resize(jnum + 1);
      // the members' positions kbuf[0..inside) ascend: a merge, branch-free
      int p = 0, t = 0;
      for (int jj = 0; jj < jnum; ++jj) {
        const bool member = p < inside && kbuf[p] == jj;
        tbuf[t] = lbuf[jj];
        t += !member;
        p += member;
      }
      for (int k = 0; k < inside; ++k) jlist[k] = lbuf[kbuf[k]];
      std::copy(tbuf.begin(), tbuf.begin() + t, jlist + inside);
    }
    const int *sj = jlist;
    // per member one kernel evaluation, W and W' together (basis_shape_and_derivative equals the
    // separate expressions to the bit): the slope W'/r of the later passes, the density sum and,
    // for mhd_energy exact, the sums of kernel_density_rate's geometry (the same expressions as
    // Kernel::w, Kernel::dw_dr_ih and density_sum, in the same order: the same numbers)
    // per member one kernel evaluation (density_sum with the slopes): W'/r for the later passes,
    // the density sum and, for mhd_energy exact, W for the sums of kernel_density_rate's geometry
    // (the same expressions as Kernel::w and Kernel::dw_dr_ih, in the same order)
    const double hi = h[i], mi = mass_of(i);
    const bool dh = density_dh_requested;
    if (dh) wbuf.resize(inside + 1);
    const double rho_sum = density_sum(kernel, rbuf.data(), mbuf.data(), inside, density_number ? 1.0 : mi, hi,
                                       f_self, sw, dh ? wbuf.data() : nullptr);
    if (dh) {
      const double w0 = kernel.w(0.0, hi);
      double n_sum = f_self * w0, n_dh = -3.0 * f_self * w0 / hi;
      double rho_dh = mi * n_dh;
      for (int k = 0; k < inside; ++k) {
        const double r = rbuf[k], w = wbuf[k];
        const double dwdh = -(3.0 * w + sw[k] * r * r) / hi;
        n_sum += w, n_dh += dwdh, rho_dh += (density_number ? mi : mbuf[k]) * dwdh;
      }
      double *d = density_dh.data() + 3 * static_cast<size_t>(i);
      d[0] = n_sum, d[1] = n_dh, d[2] = rho_dh;
    }
    support_wpage->vgot(inside);
    support_jp[i] = sj, support_wp[i] = sw;    // sj: the list's entries (mask with NEIGHMASK)
    support_num[i] = inside;
    ncount[i] = inside;
    rho[i] = density_number ? mi * rho_sum : rho_sum;
    if (!(rho[i] > 0.0) || !std::isfinite(rho[i]) || !std::isfinite(h[i]))
      if (!bad_rho) bad_rho = tag[i], bad_rho_val = rho[i];
  }

  if (cut_auto) {    // the largest support only matters for the growth of cutoff auto
    double local = 0.0;
    for (int ii = 0; ii < list->inum; ++ii) local = std::max(local, 2.0 * h[list->ilist[ii]]);
    MPI_Allreduce(&local, &support_max, 1, MPI_DOUBLE, MPI_MAX, world);
    const double trigger = 1.0 + 0.5 * (growth_factor(cut_auto_factor) - 1.0);
    grow_pending = support_max * trigger > cut_global;
  }
  {
    // coincident atoms: the pair with the smallest id, the same on every rank
    tagint mine = same_a ? same_a : MAXTAGINT, first;
    MPI_Allreduce(&mine, &first, 1, MPI_LMP_TAGINT, MPI_MIN, world);
    if (first != MAXTAGINT) {
      tagint other = (mine == first) ? same_b : 0, second;
      MPI_Allreduce(&other, &second, 1, MPI_LMP_TAGINT, MPI_MAX, world);
      error->all(FLERR, "pair {}: atoms {} and {} are at the same position (coincident particles: "
                 "their kernel gradients are 0/0); remove or displace one of them", force->pair_style,
                 first, second);
    }
  }
  HypDiffUtil::error_if_bad_atom(lmp, bad_rho, bad_rho_val, "pair hypdiff",
                                 "has a non-finite position, h or density: rho =");
  // needed support 2h vs the list: report the cutoff that would hold it (with 10% margin)
  HypDiffUtil::error_if_bad_atom(
      lmp, bad_cut, 2.2 * need_h, "pair hypdiff",
      fmt::format("needs kernel support 2h beyond the neighbour cutoff {} (neighbour number below "
                  "{} within it); set pair_style {} 'cutoff' (or 'cutoff auto <factor>') to at "
                  "least", cut_global, nngb_target, force->pair_style));
  HypDiffUtil::error_if_bad_atom(lmp, bad_conv, bad_conv_val, "pair hypdiff",
                                 "smoothing length did not converge; last neighbour number");
}

/* ----------------------------------------------------------------------
   pass 2: LESPH correction matrices (C_i = I for plain SPH gradients)
------------------------------------------------------------------------- */

void PairHypDiff::geometry_pass()
{
  const int nlocal = atom->nlocal;
  if (gradient == Gradient::SPH && !correction_requested) {
    const Mat3 I = Mat3::Identity();
    for (int i = 0; i < nlocal; ++i) {
      pack_symmetric(I, cmat[i]);
      cond[i] = 0.0;
      fallback[i] = 0;
    }
    return;
  }
  if (gradient == Gradient::SPH && folds_correction()) return;    // the derived style's gradient pass
  const double *h = fluid->h();
  const double *rho = fluid->rho();
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    Mat3 Cinv = Mat3::Zero();
    for_each_in_own_support(i, [&](int j, const Vec3 &rij, double w_r) {
      add_correction_inverse(Cinv, mass_of(j) / rho[j], w_r, rij);
    });
    store_correction(i, Cinv);
  }
}

void PairHypDiff::store_correction(int i, const Mat3 &Cinv)
{
  const Correction c = invert_correction(Cinv, cond_max);
  pack_symmetric(c.C, cmat[i]);
  cond[i] = c.cond;
  fallback[i] = c.fallback ? 1 : 0;
}

/* ---------------------------------------------------------------------- */

int PairHypDiff::interacting_neighbours(int i, const NeighList *l, std::vector<int> &out,
                                        int groupbit) const
{
  double **x = atom->x;
  const double *h = fluid->h();
  const int *mask = atom->mask;
  const int *jlist = l->firstneigh[i];
  const int jnum = l->numneigh[i];
  out.resize(jnum + 1);
  int n = 0;
  for (int jj = 0; jj < jnum; ++jj) {
    const int j = jlist[jj] & NEIGHMASK;
    const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double Hpair = 2.0 * std::max(h[i], h[j]);
    out[n] = j;
    n += (rsq < Hpair * Hpair) & (rsq > 0.0) & (groupbit == 0 || (mask[j] & groupbit) != 0);
  }
  return n;
}

int PairHypDiff::interacting_pairs(int i, std::vector<int> &out) const
{
  double **x = atom->x;
  const double *h = fluid->h();
  const int nlocal = atom->nlocal;
  const int *sj = support_jp[i];
  const int num = support_num[i];
  const bool tri = domain->triclinic != 0;
  const double delta = 0.01 * force->angstrom;    // NPairHalffull's tolerance (triclinic)
  const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
  out.resize(num + 1);
  int n = 0;
  for (int k = 0; k < num; ++k) {
    const int j = sj[k] & NEIGHMASK;
    const double dx = xi - x[j][0], dy = yi - x[j][1], dz = zi - x[j][2];
    // i in j's support too: the density pass's test of j (r < 2 h_j, the same r to the bit)
    const bool both = std::sqrt(dx * dx + dy * dy + dz * dz) < 2.0 * h[j];
    bool mine;    // the half list's side of a pair in both supports
    if (j < nlocal) mine = j > i;
    else if (!tri)
      mine = x[j][2] > zi || (x[j][2] == zi && (x[j][1] > yi || (x[j][1] == yi && x[j][0] >= xi)));
    else if (std::fabs(x[j][2] - zi) > delta) mine = x[j][2] >= zi;
    else if (std::fabs(x[j][1] - yi) > delta) mine = x[j][1] >= yi;
    else mine = x[j][0] >= xi;
    out[n] = j;
    n += !both || mine;
  }
  return n;
}

// The gradient pass for NC components packed per atom (compile-time NC: the inner loops unroll;
// NC = 0: any count nc, known at run time); V = m/rho per atom (local + ghost). Writes each
// atom's nc x 3 tensors, row-major, straight to the fields' own arrays (no staging copy of them
// all: 3 nc doubles per atom less memory).
template <int NC>
static void gradients_packed(const PairHypDiff &p, const double *values, const double *V,
                             const int *mask, int groupbit, bool corrected,
                             const PairHypDiff::GradientField *fields, int nfields, int nc_runtime = NC)
{
  const int nc = NC > 0 ? NC : nc_runtime;
  const NeighList *list = p.neighbor_list();
  // the sums: a local array of the compile-time size (kept in registers), else a buffer
  std::vector<double> acc_dyn(NC > 0 ? 0 : 3 * static_cast<size_t>(nc));
  std::vector<double> out_dyn(NC > 0 ? 0 : 3 * static_cast<size_t>(nc));
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    if (groupbit && !(mask[i] & groupbit)) continue;
    double acc_fixed[3 * (NC > 0 ? NC : 1)] = {};
    double *acc;
    if constexpr (NC > 0) acc = acc_fixed;
    else {
      acc = acc_dyn.data();
      for (int a = 0; a < 3 * nc; ++a) acc[a] = 0.0;
    }
    const double *fi = values + static_cast<bigint>(i) * nc;
    p.for_each_in_own_support(i, [&](int j, const Vec3 &rij, double w_r) {
      const double w = V[j] * w_r;
      const double *fj = values + static_cast<bigint>(j) * nc;
      for (int a = 0; a < nc; ++a) {
        const double wd = w * (fj[a] - fi[a]);
        acc[3 * a] += wd * rij(0), acc[3 * a + 1] += wd * rij(1), acc[3 * a + 2] += wd * rij(2);
      }
    });
    // each row is the gradient of one component: the correction acts on the derivative index
    double out_fixed[3 * (NC > 0 ? NC : 1)];
    double *out = NC > 0 ? out_fixed : out_dyn.data();
    const double *C = p.cmat[i];
    for (int a = 0; a < nc; ++a) {
      const double gx = acc[3 * a], gy = acc[3 * a + 1], gz = acc[3 * a + 2];
      if (corrected) {
        out[3 * a] = C[0] * gx + C[3] * gy + C[4] * gz;
        out[3 * a + 1] = C[3] * gx + C[1] * gy + C[5] * gz;
        out[3 * a + 2] = C[4] * gx + C[5] * gy + C[2] * gz;
      } else {
        out[3 * a] = gx, out[3 * a + 1] = gy, out[3 * a + 2] = gz;
      }
    }
    // unpacked to each field's own layout
    const double *src = out;
    for (int c = 0; c < nfields; ++c) {
      double *dst = fields[c].grad + static_cast<bigint>(i) * fields[c].grad_stride;
      for (int a = 0; a < 3 * fields[c].ncomp; ++a) dst[a] = *src++;
    }
  }
}

void PairHypDiff::field_gradients(const GradientField *fields, int nfields, int groupbit,
                                  bool corrected) const
{
  if (!support_valid)
    error->all(FLERR, "pair_style {}: the gradient pass needs the support list, released after the static "
               "geometry pass (internal error: the module asking for gradients must set "
               "support_list_requested in its init)", force->pair_style);
  int ntot = 0;
  for (int k = 0; k < nfields; ++k) ntot += fields[k].ncomp;
  if (ntot <= 0) return;
  // the fields packed per atom (local + ghost) and the volumes, so that the neighbour loop runs
  // over one contiguous record of a compile-time size
  const int nall = atom->nlocal + atom->nghost;
  const double *rho = fluid->rho();
  grad_volume.resize(nall);
  for (int i = 0; i < nall; ++i) grad_volume[i] = mass_of(i) / rho[i];
  const double *packed = fields[0].value;
  if (nfields > 1 || fields[0].ncomp != ntot) {
    grad_packed.resize(static_cast<size_t>(nall) * ntot);
    for (int i = 0; i < nall; ++i)
      for (int c = 0, o = 0; c < nfields; ++c)
        for (int a = 0; a < fields[c].ncomp; ++a, ++o)
          grad_packed[static_cast<size_t>(i) * ntot + o] = fields[c].value[static_cast<size_t>(i) * fields[c].ncomp + a];
    packed = grad_packed.data();
  }
  const double *V = grad_volume.data();
  const int *mask = atom->mask;
  switch (ntot) {
    case 1: gradients_packed<1>(*this, packed, V, mask, groupbit, corrected, fields, nfields); break;
    case 3: gradients_packed<3>(*this, packed, V, mask, groupbit, corrected, fields, nfields); break;
    case 4: gradients_packed<4>(*this, packed, V, mask, groupbit, corrected, fields, nfields); break;
    case 6: gradients_packed<6>(*this, packed, V, mask, groupbit, corrected, fields, nfields); break;
    case 7: gradients_packed<7>(*this, packed, V, mask, groupbit, corrected, fields, nfields); break;
    case 9: gradients_packed<9>(*this, packed, V, mask, groupbit, corrected, fields, nfields); break;
    case 10: gradients_packed<10>(*this, packed, V, mask, groupbit, corrected, fields, nfields); break;
    default:
      // any other count: the run-time record size (the same sums, loops not unrolled)
      gradients_packed<0>(*this, packed, V, mask, groupbit, corrected, fields, nfields, ntot);
  }
}

void PairHypDiff::difference_gradient(const double *f, int groupbit, bool corrected, double *grad,
                                      int grad_stride) const
{
  const GradientField field{f, 1, grad, grad_stride};
  field_gradients(&field, 1, groupbit, corrected);
}

void PairHypDiff::velocity_derivatives(double **v, int groupbit, bool corrected, double **out) const
{
  std::vector<double> M(9 * static_cast<size_t>(atom->nlocal));
  const GradientField field{v ? v[0] : nullptr, 3, M.data(), 9};
  field_gradients(&field, 1, groupbit, corrected);
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const Mat3 Mi = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(&M[9 * i]);
    const Vec3 c = curl(Mi);
    out[i][0] = divergence(Mi), out[i][1] = c(0), out[i][2] = c(1), out[i][3] = c(2);
  }
}

/* ---------------------------------------------------------------------- */

int PairHypDiff::pack_forward_comm(int n, int *list_, double *buf, int, int *)
{
  int m = 0;
  if (comm_stage == COMM_RMASS) {
    for (int k = 0; k < n; ++k) buf[m++] = atom->rmass[list_[k]];
  } else if (comm_stage == COMM_DENSITY) {
    const double *h = fluid->h();
    const double *rho = fluid->rho();
    for (int k = 0; k < n; ++k) {
      buf[m++] = rho[list_[k]];
      buf[m++] = h[list_[k]];
    }
  } else {
    for (int k = 0; k < n; ++k)
      for (int c = 0; c < 6; ++c) buf[m++] = cmat[list_[k]][c];
  }
  return m;
}

void PairHypDiff::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  if (comm_stage == COMM_RMASS) {
    for (int i = first; i < first + n; ++i) atom->rmass[i] = buf[m++];
  } else if (comm_stage == COMM_DENSITY) {
    double *h = fluid->h();
    double *rho = fluid->rho();
    for (int i = first; i < first + n; ++i) {
      rho[i] = buf[m++];
      h[i] = buf[m++];
    }
  } else {
    for (int i = first; i < first + n; ++i)
      for (int c = 0; c < 6; ++c) cmat[i][c] = buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

double PairHypDiff::memory_usage()
{
  return static_cast<double>(nmax) * (6 * sizeof(double) + 2 * sizeof(double) + 4 * sizeof(int) + 2 * sizeof(void *)) +
      (support_wpage ? support_wpage->size() : 0.0) +
      static_cast<double>(shared_pairs.first.capacity() + shared_pairs.num.capacity() +
                          shared_pairs.j.capacity()) * sizeof(int) +
      static_cast<double>(shared_pairs.w.capacity()) * sizeof(double);
}

const double *PairHypDiff::fluid_h() const
{
  return fluid->h();
}

/* ----------------------------------------------------------------------
   SPH-HYPDIFF: fix hypdiff/fluid (see doc/fix_hypdiff_fluid.rst).
------------------------------------------------------------------------- */

#include "fix_hypdiff_fluid.h"

#include "hypdiff_keywords.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "hypdiff_lmp_util.h"
#include "hypdiff_physics.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "output.h"
#include "update.h"

#include <limits>

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixHypDiffFluid::FixHypDiffFluid(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (modify->get_fix_by_style("^hypdiff/fluid$").size() > 0)
    error->all(FLERR, "Only one fix hypdiff/fluid may be defined");
  // a reneighbouring is forced when pair_style hypdiff's cutoff auto must grow
  force_reneighbor = 1;
  next_reneighbor = -1;
  // global vector: step limit, the pair's neighbour cutoff, its growths (cutoff auto)
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;

  using namespace HypDiffKeywords;
  Parser p(lmp, "fix hypdiff/fluid", narg, arg, 3);
  while (p.more()) {
    if (p.is("static")) static_particles = p.logical();
    else if (p.is("integrate")) integrate = p.logical();
    else if (p.is("dt")) dt_auto = p.choice() == 0;
    else if (p.is("courant_force")) courant_force = p.number(above(0.0));
    else if (p.is("hold")) {
      // hold FIELD GROUP: the field written NAME or d_NAME (d2_NAME for a vector field)
      const char *fld = p.value(1), *grp = p.value(2);
      if (group->find(grp) < 0)
        error->all(FLERR, "fix hypdiff/fluid hold {}: group '{}' does not exist", fld, grp);
      holds.emplace_back(field_name(field_name(fld, "d2_").c_str(), "d_"), grp);
      p.skip(2);
    } else
      p.unknown();
  }
  if (!holds.empty() && !integrate)
    error->all(FLERR, "fix hypdiff/fluid hold needs integrate yes (it holds a field the fix integrates)");
  if (integrate && static_particles)
    error->all(FLERR, "fix hypdiff/fluid: integrate yes moves particles and needs static no");
  if (integrate) {
    time_integrate = 1;
    scalar_flag = 1;
    global_freq = 1;
    extscalar = 0;
  }
}

/* ---------------------------------------------------------------------- */

FixHypDiffFluid::~FixHypDiffFluid()
{
  if (owns_state && id_state && modify->get_fix_by_id(id_state)) modify->delete_fix(id_state);
  if (id_kdk && modify->get_fix_by_id(id_kdk)) modify->delete_fix(id_kdk);
  for (const auto &fld : fields) {
    if (!fld.fix_value.empty() && modify->get_fix_by_id(fld.fix_value)) modify->delete_fix(fld.fix_value);
    if (!fld.fix_kdk.empty() && modify->get_fix_by_id(fld.fix_kdk)) modify->delete_fix(fld.fix_kdk);
  }
  delete[] id_state;
  delete[] id_kdk;
}

/* ---------------------------------------------------------------------- */

int FixHypDiffFluid::setmask()
{
  // pre_exchange and end_of_step: the growth of pair_style hypdiff's cutoff auto
  return (integrate ? (INITIAL_INTEGRATE | FINAL_INTEGRATE) : 0) | END_OF_STEP | PRE_EXCHANGE;
}

/* ----------------------------------------------------------------------
   the state fix has a fixed ID (<fix-ID>_STATE): after read_restart, re-issuing this fix
   re-creates it and LAMMPS restores its per-atom values from the restart file; a user may also
   define it before read_data (see below) so that a data file carries the fields
------------------------------------------------------------------------- */

void FixHypDiffFluid::post_constructor()
{
  int flag, cols;
  id_state = utils::strdup(std::string(id) + "_STATE");
  const int nfound = (atom->find_custom("u", flag, cols) >= 0) +
      (atom->find_custom("rho", flag, cols) >= 0) + (atom->find_custom("h", flag, cols) >= 0);
  auto *existing = modify->get_fix_by_id(id_state);
  if (existing && nfound == 3 && utils::strmatch(existing->style, "^property/atom$")) {
    // defined by the user before read_data, so that a data file can carry u, rho, h:
    //   fix <ID>_STATE all property/atom d_u d_rho d_h ghost yes
    //   read_data file fix <ID>_STATE NULL <ID>_STATE   (write_data names the section so)
    owns_state = false;
  } else if (nfound > 0) {
    error->all(FLERR, "fix hypdiff/fluid: custom per-atom property d_u, d_rho or d_h already exists "
               "(define them only as 'fix {} all property/atom d_u d_rho d_h ghost yes')", id_state);
  } else {
    modify->add_fix(fmt::format("{} all property/atom d_u d_rho d_h ghost yes", id_state));
    owns_state = true;
  }
  if (integrate) {
    // the predicted values are made in initial_integrate and used after the atoms migrate:
    // they travel with the atoms in a property/atom (re-created with the same ID on restart)
    id_kdk = utils::strdup(std::string(id) + "_KDK");
    if (!modify->get_fix_by_id(id_kdk))
      modify->add_fix(fmt::format("{} all property/atom d_upred d2_vpred 3 d_ulast d2_vlast 3 ghost yes",
                                  id_kdk));
    index_upred = atom->find_custom("upred", flag, cols);
    index_vpred = atom->find_custom("vpred", flag, cols);
    index_ulast = atom->find_custom("ulast", flag, cols);
    index_vlast = atom->find_custom("vlast", flag, cols);
    if (index_upred < 0 || index_vpred < 0 || index_ulast < 0 || index_vlast < 0)
      error->all(FLERR, "fix hypdiff/fluid integrate: could not create d_upred, d2_vpred, d_ulast, d2_vlast");
  }
  // u is the first evolved field; its predicted and last values live in <ID>_KDK
  EvolvedField fu;
  fu.name = "u";
  fields.push_back(fu);
  int *index[3] = {&index_u, &index_rho, &index_h};
  const char *names[3] = {"u", "rho", "h"};
  for (int k = 0; k < 3; ++k) {
    *index[k] = atom->find_custom(names[k], flag, cols);
    if (*index[k] < 0 || flag != 1 || cols != 0)
      error->all(FLERR, "fix hypdiff/fluid: d_{} must be a per-atom double vector (fix {})", names[k],
                 id_state);
  }
}

/* ----------------------------------------------------------------------
   the registry of evolved fields (see the header)
------------------------------------------------------------------------- */

int FixHypDiffFluid::declare_field(const std::string &name, int ncomp)
{
  if (ncomp < 1) error->all(FLERR, "fix hypdiff/fluid: field {} needs at least one component", name);
  const int known = field_index(name);
  if (known >= 0) {
    if (fields[known].ncomp != ncomp)
      error->all(FLERR, "fix hypdiff/fluid: field {} declared with {} and {} components", name,
                 fields[known].ncomp, ncomp);
    return known;
  }
  EvolvedField fld;
  fld.name = name;
  fld.ncomp = ncomp;
  const std::string prop = ncomp == 1 ? "d_" + name : fmt::format("d2_{} {}", name, ncomp);
  const std::string shown = ncomp == 1 ? "d_" + name : "d2_" + name;
  int flag, cols;
  if (atom->find_custom(name.c_str(), flag, cols) >= 0) {
    // defined by the user (before read_data, so that a data file carries it): reuse it
    if (flag != 1 || cols != (ncomp == 1 ? 0 : ncomp))
      error->all(FLERR, "fix hypdiff/fluid: custom per-atom property {} exists but is not a per-atom "
                 "double {} (define it as 'fix ID all property/atom {} ghost yes')", shown,
                 ncomp == 1 ? "vector" : fmt::format("array with {} columns", ncomp), prop);
  } else {
    fld.fix_value = fmt::format("{}_{}", id, name);
    modify->add_fix(fmt::format("{} all property/atom {} ghost yes", fld.fix_value, prop));
  }
  if (integrate) {
    // the predicted and last values travel with the atoms (re-created with the same ID on restart)
    fld.fix_kdk = fmt::format("{}_KDK_{}", id, name);
    if (!modify->get_fix_by_id(fld.fix_kdk)) {
      const std::string copies = ncomp == 1 ? fmt::format("d_{0}pred d_{0}last", name)
                                            : fmt::format("d2_{0}pred {1} d2_{0}last {1}", name, ncomp);
      modify->add_fix(fmt::format("{} all property/atom {}", fld.fix_kdk, copies));
    } else {
      fld.fix_kdk.clear();    // the user's (or a restart's re-issued) fix: not ours to delete
    }
  }
  fields.push_back(fld);
  resolve_state();
  return static_cast<int>(fields.size()) - 1;
}

int FixHypDiffFluid::field_index(const std::string &name) const
{
  for (size_t k = 0; k < fields.size(); ++k)
    if (fields[k].name == name) return static_cast<int>(k);
  return -1;
}

// by the group's name, every time: a group deleted since (group delete) is an error, and one
// defined again under the name is the one held (a stored group index would silently hold
// whichever group took the deleted one's slot)
int FixHypDiffFluid::held_groupbits(const std::string &name) const
{
  int bits = 0;
  for (const auto &hg : holds) {
    if (hg.first != name) continue;
    const int g = group->find(hg.second);
    if (g < 0)
      error->all(FLERR, "fix hypdiff/fluid {} hold {}: group '{}' does not exist (deleted since the fix was "
                 "defined? define it again or re-issue the fix)", id, hg.first, hg.second);
    bits |= group->bitmask[g];
  }
  return bits;
}

// the custom indices of the state, the KDK copies and every declared field; an internal fix
// deleted by the user (unfix) is an error naming it at the next init, not a stale index
void FixHypDiffFluid::resolve_state()
{
  // owner: the ID of the fix property/atom that should hold the property ("" if unknown)
  auto find = [&](const std::string &nm, int ncomp, const std::string &owner) {
    int flag, cols;
    const int k = atom->find_custom(nm.c_str(), flag, cols);
    if (k >= 0 && flag == 1 && cols == (ncomp == 1 ? 0 : ncomp)) return k;
    const std::string prop = (ncomp == 1 ? "d_" : "d2_") + nm;
    if (!owner.empty() && !modify->get_fix_by_id(owner))
      error->all(FLERR, "fix hypdiff/fluid {}: its internal fix property/atom {} (holding {}) was "
                 "deleted (unfix); the fluid's per-atom state is lost: unfix {} and define the fluid "
                 "again", id, owner, prop, id);
    error->all(FLERR, "fix hypdiff/fluid {}: per-atom property {} is missing or is not a per-atom double "
               "{} (was the fix property/atom that held it deleted?)", id, prop,
               ncomp == 1 ? "vector" : fmt::format("array with {} columns", ncomp));
    return -1;
  };
  const std::string kdk = id_kdk ? id_kdk : "";
  index_u = find("u", 1, id_state);
  index_rho = find("rho", 1, id_state);
  index_h = find("h", 1, id_state);
  if (integrate) {
    index_upred = find("upred", 1, kdk);
    index_vpred = find("vpred", 3, kdk);
    index_ulast = find("ulast", 1, kdk);
    index_vlast = find("vlast", 3, kdk);
  }
  // fields[0] is u: d_u in <ID>_STATE, its copies d_upred, d_ulast in <ID>_KDK
  fields[0].index = index_u, fields[0].index_pred = index_upred, fields[0].index_last = index_ulast;
  for (size_t k = 1; k < fields.size(); ++k) {
    auto &fld = fields[k];
    fld.index = find(fld.name, fld.ncomp, fld.fix_value);
    if (integrate) {
      // the copies' fix has this ID whether it is ours or a restart's re-issued one
      const std::string owner = fmt::format("{}_KDK_{}", id, fld.name);
      fld.index_pred = find(fld.name + "pred", fld.ncomp, owner);
      fld.index_last = find(fld.name + "last", fld.ncomp, owner);
    }
  }
}

double *FixHypDiffFluid::flat(int index, int ncomp) const
{
  if (index < 0) return nullptr;
  if (ncomp == 1) return atom->dvector[index];
  double **a = atom->darray[index];
  return a ? a[0] : nullptr;
}
double *FixHypDiffFluid::field_values(int k) const { return flat(fields[k].index, fields[k].ncomp); }
double *FixHypDiffFluid::field_predicted(int k) const { return flat(fields[k].index_pred, fields[k].ncomp); }
double *FixHypDiffFluid::field_last(int k) const { return flat(fields[k].index_last, fields[k].ncomp); }

// every style of the scene that implements the physics interface: the pair and the fixes
void FixHypDiffFluid::collect_physics()
{
  physics.clear();
  // the engine is the pair style or one sub-style of pair_style hybrid/overlay
  if (auto *p = HypDiffUtil::engine_physics(lmp)) physics.push_back(p);
  for (auto *fx : modify->get_fix_list())
    if (auto *p = dynamic_cast<HypDiff::FluidPhysics *>(fx)) physics.push_back(p);
}

void FixHypDiffFluid::gather_rates()
{
  rates.assign(fields.size(), nullptr);
  for (size_t k = 0; k < fields.size(); ++k)
    for (auto *p : physics)
      if (const double *r = p->field_rate(fields[k].name)) {
        rates[k] = r;
        break;
      }
}

double FixHypDiffFluid::gas_gamma() const
{
  if (auto *p = HypDiffUtil::engine_physics(lmp)) return p->gas_gamma();
  return 0.0;
}

double *FixHypDiffFluid::u() const { return atom->dvector[index_u]; }
double **FixHypDiffFluid::vpred() const { return atom->darray[index_vpred]; }
double *FixHypDiffFluid::upred() const { return atom->dvector[index_upred]; }
double *FixHypDiffFluid::rho() const { return atom->dvector[index_rho]; }
double *FixHypDiffFluid::h() const { return atom->dvector[index_h]; }

/* ---------------------------------------------------------------------- */

void FixHypDiffFluid::init()
{
  if (domain->dimension != 3)
    error->all(FLERR, "fix hypdiff/fluid requires dimension 3 (2d kernels are not implemented)");
  // an empty group has no fluid (its statistics would be inf/-inf)
  if (group->count(igroup) == 0)
    error->all(FLERR, "fix hypdiff/fluid {}: group {} has no atoms", id, group->names[igroup]);
  check_masses();
  if (integrate && utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix hypdiff/fluid integrate yes does not support run_style respa");
  resolve_state();
  // the engine's init_one calls (after its init_style) tell which type pairs reach it
  if (auto *engine = HypDiffUtil::engine_control(lmp)) engine->check_type_pairs();
  collect_physics();
  // hold NAME group: check the names now that every style has declared its fields; the bits
  // per field are the ones fix hypdiff/diffusion also asks for (held_groupbits)
  for (const auto &hg : holds) {
    if (field_index(hg.first) < 0) {
      std::string names;
      for (const auto &fd : fields) names += (names.empty() ? "" : ", ") + fd.name;
      error->all(FLERR, "fix hypdiff/fluid {} hold {}: not a field this fluid evolves (declared: {})", id,
                 hg.first, names);
    }
  }
  hold_bits.resize(fields.size());
  for (size_t k = 0; k < fields.size(); ++k) hold_bits[k] = held_groupbits(fields[k].name);
  if (integrate) {
    // The force pass uses the predicted v and fields of the step. At the start of a run they are
    // kept where v and every field are still exactly what the last step left (a continued run,
    // or a restart: the property/atom restores them), so that runs continue exactly; anywhere
    // else (new atoms, velocity or set commands since) they start from the current values.
    double **v = atom->v, **vp = vpred(), **vl = atom->darray[index_vlast];
    for (int i = 0; i < atom->nlocal; ++i) {
      bool same = v[i][0] == vl[i][0] && v[i][1] == vl[i][1] && v[i][2] == vl[i][2];
      for (size_t k = 0; k < fields.size() && same; ++k) {
        const int nc = fields[k].ncomp;
        const double *val = field_values(k), *last = field_last(k);
        for (int c = 0; c < nc; ++c) same = same && val[i * nc + c] == last[i * nc + c];
      }
      if (same) continue;
      for (int d = 0; d < 3; ++d) vp[i][d] = v[i][d];
      for (size_t k = 0; k < fields.size(); ++k) {
        const int nc = fields[k].ncomp;
        const double *val = field_values(k);
        double *pred = field_predicted(k);
        for (int c = 0; c < nc; ++c) pred[i * nc + c] = val[i * nc + c];
      }
    }
  }
}

void FixHypDiffFluid::setup(int)
{
  check_masses();
  if (integrate && dt_auto) reset_timestep(step_limit());
  // a negative step runs the scheme backwards (unstable with viscosity), a zero one stands still;
  // dt auto replaces the timestep unless no limit exists (no forces, no physics)
  if (integrate && (!(update->dt > 0.0) || !std::isfinite(update->dt)))
    error->all(FLERR, "fix hypdiff/fluid {}: the timestep must be finite and > 0, is {}{}", id, update->dt,
               dt_auto ? " (dt auto found no step limit to replace it)" : " (dt fixed: set it with the timestep command)");
}

/* ----------------------------------------------------------------------
   KDK leapfrog (physics.md §3/§4.2) of x, v and every declared field q with the rate the
   physics styles give (none: q is only carried). The force pass of this step sees x^{n+1} and
   the predicted v^{n+1} = v^{n+1/2} + dt/2 a^n, q^{n+1} = q^{n+1/2} + dt/2 (dq/dt)^n.
------------------------------------------------------------------------- */

void FixHypDiffFluid::initial_integrate(int)
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **vp = vpred();
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt, dth = 0.5 * dt;
  // a = ftm2v f / m (force, mass, velocity units of the unit style)
  const double dthf = dth * force->ftm2v;
  for (int i = 0; i < nlocal; ++i) {
    if (mask[i] & groupbit) {
      const double dtfm = dthf / (atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]]);
      for (int d = 0; d < 3; ++d) {
        v[i][d] += dtfm * f[i][d];
        x[i][d] += dt * v[i][d];
        vp[i][d] = v[i][d] + dtfm * f[i][d];
      }
    } else {
      for (int d = 0; d < 3; ++d) vp[i][d] = v[i][d];
    }
  }
  gather_rates();
  for (size_t k = 0; k < fields.size(); ++k) {
    const int nc = fields[k].ncomp;
    double *val = field_values(k), *pred = field_predicted(k);
    const double *rate = rates[k];
    const int held = hold_bits.empty() ? 0 : hold_bits[k];
    for (int i = 0; i < nlocal; ++i)
      for (int c = i * nc; c < (i + 1) * nc; ++c) {
        const double dq = (rate && (mask[i] & groupbit) && !(mask[i] & held)) ? dth * rate[c] : 0.0;
        val[c] += dq;
        pred[c] = val[c] + dq;
      }
  }
}

void FixHypDiffFluid::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dth = 0.5 * update->dt;
  const double dthf = dth * force->ftm2v;
  double **vl = atom->darray[index_vlast];
  for (int i = 0; i < nlocal; ++i) {
    if (mask[i] & groupbit) {
      const double dtfm = dthf / (atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]]);
      for (int d = 0; d < 3; ++d) v[i][d] += dtfm * f[i][d];
    }
    for (int d = 0; d < 3; ++d) vl[i][d] = v[i][d];
  }
  gather_rates();
  for (size_t k = 0; k < fields.size(); ++k) {
    const int nc = fields[k].ncomp;
    double *val = field_values(k), *last = field_last(k);
    const double *rate = rates[k];
    const int held = hold_bits.empty() ? 0 : hold_bits[k];
    for (int i = 0; i < nlocal; ++i)
      for (int c = i * nc; c < (i + 1) * nc; ++c) {
        if (rate && (mask[i] & groupbit) && !(mask[i] & held)) val[c] += dth * rate[c];
        last[c] = val[c];
      }
  }
}

void FixHypDiffFluid::end_of_step()
{
  // a cutoff near its limit: reneighbour at the next step and grow it first (pre_exchange)
  auto *engine = HypDiffUtil::engine_control(lmp);
  if (engine && engine->cutoff_growth_pending()) next_reneighbor = update->ntimestep + 1;
  if (!integrate) return;
  if (dt_auto) {
    reset_timestep(step_limit());
  } else if (step_limit() < update->dt && !warned_dt) {
    // dt fixed: the limit is still computed (global scalar) and a too large step is reported
    if (comm->me == 0)
      error->warning(FLERR, "fix hypdiff/fluid {}: timestep {} exceeds the step limit {} at step {} "
                     "(use dt auto)", id, update->dt, dt_last, update->ntimestep);
    warned_dt = true;
  }
}

void FixHypDiffFluid::pre_exchange()
{
  if (next_reneighbor != update->ntimestep) return;
  auto *engine = HypDiffUtil::engine_control(lmp);
  if (!engine || !engine->cutoff_growth_pending()) return;
  if (!engine->grow_neighbour_cutoff() && !warned_grow) {
    if (comm->me == 0)
      error->warning(FLERR, "pair_style {} cutoff auto: cannot grow the cutoff during the run while "
                     "other styles hold neighbour lists (largest support 2h = {}, cutoff {}); it grows "
                     "at the next run, or set a larger cutoff", force->pair_style, engine->largest_support(),
                     engine->neighbour_cutoff());
    warned_grow = true;
  }
  engine->clear_cutoff_growth();
}

/* ----------------------------------------------------------------------
   global step limit: courant_force sqrt(h m/|f|) over the moving atoms and the limit of every
   physics style of the scene (the pair's Courant step, each diffusion channel's)
------------------------------------------------------------------------- */

double FixHypDiffFluid::step_limit()
{
  double dt = std::numeric_limits<double>::infinity();
  for (auto *p : physics) dt = std::min(dt, p->step_limit_local());
  double **f = atom->f;
  const double *hh = h();
  const int *mask = atom->mask;
  tagint bad = 0;
  double badf = 0.0;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double fn = std::sqrt(f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]);
    if (!std::isfinite(fn) && !bad) bad = atom->tag[i], badf = fn;
    const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
    if (fn > 0.0) dt = std::min(dt, courant_force * std::sqrt(hh[i] * m / (force->ftm2v * fn)));
  }
  // a non-finite force gives a zero limit, which reset_timestep ignores: the run would go on with
  // the old step into lost atoms. One reduction for both: the limit and the first bad atom id.
  double loc[2] = {dt, bad ? static_cast<double>(bad) : std::numeric_limits<double>::infinity()}, all[2];
  MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_MIN, world);
  if (std::isfinite(all[1]))
    HypDiffUtil::error_if_bad_atom(lmp, bad, badf, fmt::format("fix hypdiff/fluid {}", id),
                                   "has a non-finite force (from a pair style or fix with an overflowing "
                                   "parameter): |f| =");
  dt_last = all[0];
  return all[0];
}

void FixHypDiffFluid::reset_timestep(double dt)
{
  HypDiffUtil::reset_timestep(lmp, dt);
}

double FixHypDiffFluid::compute_scalar()
{
  return dt_last;
}

double FixHypDiffFluid::compute_vector(int k)
{
  auto *engine = HypDiffUtil::engine_control(lmp);
  if (k == 0) return dt_last;
  if (k == 1) return engine ? engine->neighbour_cutoff() : 0.0;
  return engine ? engine->neighbour_cutoff_growths() : 0;
}

/* ----------------------------------------------------------------------
   every particle needs a positive, finite mass (per-atom rmass if defined, else per type)
------------------------------------------------------------------------- */

void FixHypDiffFluid::check_masses()
{
  const int nlocal = atom->nlocal;
  tagint bad = 0;
  double badm = 0.0;
  for (int i = 0; i < nlocal && !bad; ++i) {
    const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[atom->type[i]];
    if (!(m > 0.0) || !std::isfinite(m)) bad = atom->tag[i], badm = m;
  }
  HypDiffUtil::error_if_bad_atom(lmp, bad, badm, "fix hypdiff/fluid",
                                 "needs a positive finite mass, has");
}

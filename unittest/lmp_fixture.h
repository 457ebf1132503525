// Shared helpers of the in-process LAMMPS tests: a LAMMPS instance driven line by line, the
// test glass, and capturing the error message of a command sequence.
#ifndef SPH_HYPDIFF_LMP_FIXTURE_H
#define SPH_HYPDIFF_LMP_FIXTURE_H

#include "compute.h"
#include "exceptions.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "group.h"
#include "variable.h"

#include <memory>
#include <string>
#include <vector>

namespace {

using LAMMPS_NS::LAMMPS;

const std::string GLASS = SPH_HYPDIFF_TEST_DATA "/glass_10.data";    // 10^3 particles, spacing 1

class Lmp {
 public:
  Lmp()
  {
    const char *args[] = {"test", "-log", "none", "-echo", "none", "-screen", "none", "-nocite"};
    lmp = std::make_unique<LAMMPS>(8, const_cast<char **>(args), MPI_COMM_WORLD);
  }
  void cmd(const std::string &line) { lmp->input->one(line); }
  void cmds(const std::vector<std::string> &lines)
  {
    for (const auto &l : lines) cmd(l);
  }
  double eval(const std::string &expr) { return lmp->input->variable->compute_equal(expr); }
  double stat(int k)    // compute hypdiff/stats element k (1-based), compute ID "st"
  {
    return eval("c_st[" + std::to_string(k) + "]");
  }
  LAMMPS_NS::Compute *compute(const std::string &id) { return lmp->modify->get_compute_by_id(id); }
  std::unique_ptr<LAMMPS> lmp;
};

// A periodic simple cubic lattice of spacing 1 (rho = 1).
void make_lattice(Lmp &l, int n)
{
  l.cmds({"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p",
          "lattice sc 1.0", "region box block 0 " + std::to_string(n) + " 0 " + std::to_string(n) +
              " 0 " + std::to_string(n),
          "create_box 1 box", "create_atoms 1 box", "mass 1 1.0"});
}

void read_glass(Lmp &l, const std::string &pre = "")
{
  l.cmds({"units lj", "atom_style atomic", "atom_modify map array", "boundary p p p"});
  if (!pre.empty()) l.cmd(pre);
  l.cmd("read_data " + GLASS);
}

const std::string PAIR_OK = "pair_style hypdiff kernel wendland/c4 neighbors 64";

std::string error_of(const std::vector<std::string> &setup, const std::vector<std::string> &bad)
{
  Lmp l;
  l.cmds(setup);
  try {
    l.cmds(bad);
  } catch (LAMMPS_NS::LAMMPSException &e) {
    return e.what();
  }
  return "(no error)";
}

}    // namespace

#endif

// bond_style lmpdem/cohfrict: the cohesive contact of Nitka & Tejchman (YADE CohFrictMat law
// without moments).  See docs/plugin.md for syntax, conventions and tallies.
#ifndef LMPDEM_BOND_COHFRICT_H
#define LMPDEM_BOND_COHFRICT_H

#include "bond.h"

#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class BondLmpdemCohFrict : public Bond {
 public:
  // layout of one bond's history (a row of the working store, a slot of the per-atom array)
  enum { H_R0 = 0, H_FS = 1, H_NPREV = 4, H_STATE = 7, NH = 8 };
  enum { UNSET = 0, INTACT = 1, SLIDING = 2 };
  // per-atom cumulative tallies, kept on the lower-tag atom of the bond
  enum { A_ETENSION = 0, A_ESHEAR, A_FRICTION, A_NTENSION, A_NSHEAR, NACC };
  // current-state tallies of the last force evaluation (this rank's share)
  enum { C_EN = 0, C_ES, C_NINTACT, C_NSLIDING, NCUR };

  BondLmpdemCohFrict(class LAMMPS *);
  ~BondLmpdemCohFrict() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  bool two_way(int narg, char **arg, int iarg, const char *yes, const char *no);
  void read_restart_settings(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  double memory_usage() override;

  // global tallies (collective: call on all ranks); see docs/plugin.md for the order
  static constexpr int NTALLY = 10;
  void tallies(double *out);

  // Write the working store back into the per-atom history (fix lmpdem/bond/sync: before atoms
  // migrate, at the end of each run; here: at init and for single()).  A no-op when clean.
  void sync_history();

 protected:
  double *Ec, *nuc, *tanmu, *Tstr, *Cstr;
  int idx_hist, idx_acc;
  double cur[NCUR];
  bigint energy_step;    // step of the last evaluation that tallied cur[C_EN], cur[C_ES]
  double r0_max_estimate;
  FILE *logfp;
  // per bondlist entry: local indices of A (lower tag) and B, and the bond's slot in A's and
  // in B's bond arrays (-1 for a ghost atom)
  struct BondSlots {
    int iA, iB, sA, sB;
  };
  std::vector<BondSlots> slot_cache;
  bigint slot_cache_stamp;    // neighbor->ncalls of the bond list that slot_cache and store index
  bool slot_cache_valid;      // false: rebuild at the next compute (new bond list, init)
  bool slots_moved;           // a bond was removed since: sA/sB may be stale, search by tag
  // Working store: the history of bondlist entry n in store[NH n ..], read and written by the
  // force loop in bond-list order.  Loaded from the per-atom array after each neighbour build,
  // written back by sync_history(); the per-atom rows (bond_per_atom slots each, set by the
  // most-bonded grain) are not touched between the two.
  double *store;
  int store_cap;       // rows allocated
  bool store_dirty;    // store holds values the per-atom array lacks
  // kernel of regular steps (bond_style keyword kernel): the scalar reference only, or the
  // vector kernel with 2 (SSE2) or 4 (AVX2) bonds per register
  enum { K_SCALAR, K_SSE2, K_AVX2 };
  int kernel;
  bool tension_contact;    // keyword tension contact|end: what a tension break leaves behind

  // per-bond kernels of compute() (bond_lmpdem_cohfrict.cpp); hidden: called directly, not
  // through the PLT
  struct Ctx;
  __attribute__((visibility("hidden"))) void bond_scalar(Ctx &, int n);
  template <class T> __attribute__((visibility("hidden"))) void bond_lanes(Ctx &, int n);
  template <class T> __attribute__((visibility("hidden"))) int run_lanes(Ctx &, int n, int nbondlist);
  // run_lanes of 4 lanes, compiled for AVX2 (bond_lanes_avx2.cpp); called only when the CPU
  // has AVX2
  __attribute__((visibility("hidden"))) int run_lanes_avx2(Ctx &, int n, int nbondlist);
  int choose_kernel(const char *name);

  void allocate();
  void load_history(int nbondlist);
  int slot_of(int i, tagint partner) const;
  void remove_bond(int i, tagint partner);
  void log_break(bigint id_a, bigint id_b, const char *mode, const double *xc, double fn,
                 double fs, double energy);
};

}    // namespace LAMMPS_NS

#endif

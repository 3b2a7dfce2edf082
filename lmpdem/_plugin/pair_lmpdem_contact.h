// pair_style lmpdem/contact: unbonded linear contact with the same incremental rotated
// tangential spring and lever arms as bond_style lmpdem/cohfrict (one law, cohfrict_law.h).
#ifndef LMPDEM_PAIR_CONTACT_H
#define LMPDEM_PAIR_CONTACT_H

#include "pair.h"
#include "lmptype.h"

#include <vector>

namespace LAMMPS_NS {

class PairLmpdemContact : public Pair {
 public:
  // per-atom contact slots: column 0 = number of slots in use, then NS values per slot
  enum { S_TAG = 0, S_FS = 1, S_NPREV = 4, NS = 7 };
  static constexpr int NTALLY = 4;

  PairLmpdemContact(class LAMMPS *);
  ~PairLmpdemContact() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double memory_usage() override;

  // global tallies (collective): E_normal, E_shear, cumulative friction, number of contacts
  void tallies(double *out);
  // current contacts (id_A, id_B, F_n, |F_s|) into rows[n][4]; the count (rows may be null)
  int contact_rows(double **rows);

 protected:
  double **Ec, **nuc, **tanmu;
  double *maxrad;
  int maxslots;
  int idx_hist, idx_acc;
  double cur[3];
  bigint energy_step;    // step of the last evaluation that tallied cur[0], cur[1]
  std::vector<int> ncount;    // slots in use per local atom (mirror of history column 0)
  std::vector<int> nseen;     // slots seen touching in this call, per local atom
  std::vector<char> seen;     // per local atom and slot: seen touching in this call
  bigint ncount_stamp;        // neighbor->ncalls when ncount was filled
  // The neighbour list without its bonded entries (most of it in a bonded packing), in list
  // order: cand[cand_off[ii] ..] for ilist[ii].  Rebuilt after a list build or a bond removal:
  // lmpdem's bond style bumps special_epoch(); BPM's fix update/special/bonds clears the special
  // bits of a broken bond's pair in the lists in place (at the pre_force after the break), seen
  // here as a change of the local atoms' bond count (bpm_bonds).
  std::vector<int> cand, cand_off;
  bigint cand_stamp;
  long cand_epoch;
  int bpm_special;       // fix update/special/bonds present: -1 not yet looked up (per init)
  bigint cand_bonds;     // local atoms' bond count when cand was built (0 without that fix)
  bigint bpm_bonds() const;
  void build_candidates();
  double *contact_slot(int i, tagint partner, double *h, bool &fresh);

  void allocate();
};

}    // namespace LAMMPS_NS

#endif

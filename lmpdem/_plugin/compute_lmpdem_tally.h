// compute lmpdem/bond and compute lmpdem/contact: global vectors of the energy tallies kept
// by bond_style lmpdem/cohfrict and pair_style lmpdem/contact (order in docs/plugin.md);
// compute lmpdem/contact/local: the contact list with forces.
#ifndef LMPDEM_COMPUTE_TALLY_H
#define LMPDEM_COMPUTE_TALLY_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeLmpdemBond : public Compute {
 public:
  ComputeLmpdemBond(class LAMMPS *, int, char **);
  ~ComputeLmpdemBond() override;
  void init() override;
  void compute_vector() override;
};

class ComputeLmpdemContact : public Compute {
 public:
  ComputeLmpdemContact(class LAMMPS *, int, char **);
  ~ComputeLmpdemContact() override;
  void init() override;
  void compute_vector() override;
};

// compute ID group lmpdem/contact/local: local array, one row per current contact:
// id_A, id_B (id_A < id_B), F_n (compression positive) and |F_s| [N].
class ComputeLmpdemContactLocal : public Compute {
 public:
  ComputeLmpdemContactLocal(class LAMMPS *, int, char **);
  ~ComputeLmpdemContactLocal() override;
  void init() override;
  void compute_local() override;
  double memory_usage() override;

 private:
  int nmax;
  double **rows;
};

}    // namespace LAMMPS_NS

#endif

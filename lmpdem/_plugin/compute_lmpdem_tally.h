// compute lmpdem/bond and compute lmpdem/contact: global vectors of the energy tallies kept
// by bond_style lmpdem/cohfrict and pair_style lmpdem/contact (order in docs/plugin.md).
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

}    // namespace LAMMPS_NS

#endif

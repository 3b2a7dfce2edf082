// fix LMPDEM_BOND_SYNC all lmpdem/bond/sync: created by bond_style lmpdem/cohfrict (not by
// users).  Writes the style's bond-ordered working history back into the per-atom array before
// atoms migrate (pre_exchange of a reneighbouring step) and at the end of every run, so that
// exchange, sorting, restart files and readers of the array see the current state.
#ifndef LMPDEM_FIX_BONDSYNC_H
#define LMPDEM_FIX_BONDSYNC_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLmpdemBondSync : public Fix {
 public:
  FixLmpdemBondSync(class LAMMPS *, int, char **);
  int setmask() override;
  void pre_exchange() override;
  void min_pre_exchange() override;
  void post_run() override;

 protected:
  void sync();
};

}    // namespace LAMMPS_NS

#endif

// fix ID group lmpdem/move AXIS FIX-ID: the group's axial velocity is the global scalar of fix
// FIX-ID (lmpdem/adaptive's plate speed), read every step; the other directions are free
// (velocity Verlet of the translation), the rotation held (omega is not integrated).  It is
// `fix move variable NULL ... v_speed ...` without the variable: fix move re-arms every compute
// for the next step around its variable evaluation (clearstep/addstep_compute), which makes
// LAMMPS tally energy and virial on every step (30-40 % of a step on a bonded packing).
#ifndef LMPDEM_FIX_MOVE_H
#define LMPDEM_FIX_MOVE_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixLmpdemMove : public Fix {
 public:
  FixLmpdemMove(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;

 protected:
  int axis;
  std::string source_id;
  Fix *source;
  double dtv, dtf;
};

}    // namespace LAMMPS_NS

#endif

// Adaptive quasi-static loading: the speed of a driven plate follows the state.
//   fix ID group lmpdem/adaptive N v_indicator target v_fast v_slow
// Every N steps it evaluates the equal-style indicator (lmpdem: kinetic energy of the specimen
// over its stored elastic energy) and sets the plate speed: halved (not below |v_slow|) when the
// indicator is above target, raised by 10 % (not above |v_fast|) when it is below target/4,
// kept otherwise.  It starts at v_fast; the sign is v_fast's.  The global scalar is the speed
// (m/s) that fix lmpdem/move reads (and `variable ... equal f_ID` for other readers).
#ifndef LMPDEM_FIX_ADAPTIVE_H
#define LMPDEM_FIX_ADAPTIVE_H

#include "fix_lmpdem_watch.h"

namespace LAMMPS_NS {

class FixLmpdemAdaptive : public FixLmpdemWatch {
 public:
  FixLmpdemAdaptive(class LAMMPS *, int, char **);
  void end_of_step() override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double target, vfast, vslow, v;
};

}    // namespace LAMMPS_NS

#endif

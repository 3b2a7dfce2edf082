// The stop rule of a uniaxial test, carried by LAMMPS itself:
//   fix ID group lmpdem/peakstop N v_name fraction
// Every N steps it evaluates the equal-style variable, keeps the largest magnitude so far and
// sets its global scalar to 1 when the magnitude has fallen below fraction x that peak (else 0).
// `fix halt N v_x > 0.5 error continue` on `variable x equal f_ID` then ends a deck run by lmp at
// the same step at which lmpdem's API run stops.
#ifndef LMPDEM_FIX_PEAKSTOP_H
#define LMPDEM_FIX_PEAKSTOP_H

#include "fix_lmpdem_watch.h"

namespace LAMMPS_NS {

class FixLmpdemPeakStop : public FixLmpdemWatch {
 public:
  FixLmpdemPeakStop(class LAMMPS *, int, char **);
  void end_of_step() override;
  double compute_scalar() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double fraction, peak, stop;
};

}    // namespace LAMMPS_NS

#endif

// The peaks of a loading curve at every step, whatever the output interval:
//   fix ID group lmpdem/peaks N v_name drop floor
// Every N steps (N = 1: every step) it evaluates the equal-style variable and keeps the largest
// magnitude so far (M, and its step) and the first peak in the sense of lmpdem's summary: M at
// the first step where the magnitude has fallen `drop` below it, counted once M has reached
// `floor` of the final maximum.  The final maximum is not known while running, so each such M
// (one per fall: they rise) is kept until floor x M has passed it; the first one left is the
// first peak (M itself while none is left).  Global vector: M, its step, the first peak, its step.
#ifndef LMPDEM_FIX_PEAKS_H
#define LMPDEM_FIX_PEAKS_H

#include "fix_lmpdem_watch.h"

#include <vector>

namespace LAMMPS_NS {

class FixLmpdemPeaks : public FixLmpdemWatch {
 public:
  FixLmpdemPeaks(class LAMMPS *, int, char **);
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double drop, floor_;
  double peak = 0.0, peak_step = 0.0;
  bool armed = false;                              // M rose since the last fall
  std::vector<double> falls, fall_steps;           // M at each fall still above floor x M
};

}    // namespace LAMMPS_NS

#endif

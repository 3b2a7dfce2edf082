#include "fix_lmpdem_peakstop.h"

#include "lmpdem_util.h"

#include "error.h"

#include <cmath>

using namespace LAMMPS_NS;

FixLmpdemPeakStop::FixLmpdemPeakStop(LAMMPS *_lmp, int narg, char **arg) :
    FixLmpdemWatch(_lmp, narg, arg, 6, "v_name fraction"), peak(0.0), stop(0.0)
{
  fraction = utils::numeric(FLERR, arg[5], false, lmp);
  if (fraction <= 0.0 || fraction >= 1.0) error->all(FLERR, "fix lmpdem/peakstop: fraction must be in (0, 1)");
  global_freq = nevery;
}

void FixLmpdemPeakStop::end_of_step()
{
  const double v = std::fabs(watched());
  if (v > peak) peak = v;
  stop = (v < fraction * peak) ? 1.0 : 0.0;
}

double FixLmpdemPeakStop::compute_scalar()
{
  return stop;
}

void FixLmpdemPeakStop::write_restart(FILE *fp)
{
  const double list[2] = {peak, stop};
  LMPDEM::write_restart_values(lmp, fp, list, 2);
}

void FixLmpdemPeakStop::restart(char *buf)
{
  auto *list = reinterpret_cast<double *>(buf);
  peak = list[0];
  stop = list[1];
}

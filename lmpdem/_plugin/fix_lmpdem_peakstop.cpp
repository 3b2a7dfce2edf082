#include "fix_lmpdem_peakstop.h"

#include "lmpdem_util.h"

#include "error.h"
#include "input.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixLmpdemPeakStop::FixLmpdemPeakStop(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), ivar(-1), peak(0.0), stop(0.0)
{
  if (narg != 6 || strncmp(arg[4], "v_", 2) != 0)
    error->all(FLERR, "Illegal fix lmpdem/peakstop command: fix ID group lmpdem/peakstop N v_name fraction");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1) error->all(FLERR, "fix lmpdem/peakstop: N must be >= 1");
  varname = arg[4] + 2;
  fraction = utils::numeric(FLERR, arg[5], false, lmp);
  if (fraction <= 0.0 || fraction >= 1.0) error->all(FLERR, "fix lmpdem/peakstop: fraction must be in (0, 1)");
  scalar_flag = 1;
  extscalar = 0;
  global_freq = nevery;
  restart_global = 1;
}

int FixLmpdemPeakStop::setmask()
{
  return END_OF_STEP;
}

void FixLmpdemPeakStop::init()
{
  ivar = input->variable->find(varname.c_str());
  if (ivar < 0) error->all(FLERR, "fix lmpdem/peakstop: variable {} does not exist", varname);
  if (!input->variable->equalstyle(ivar))
    error->all(FLERR, "fix lmpdem/peakstop: variable {} is not equal-style", varname);
  LMPDEM::arm_variable_every(lmp, nevery);    // the stress may read the bond tallies (breaks)
}

void FixLmpdemPeakStop::end_of_step()
{
  const double v = std::fabs(LMPDEM::variable_every(lmp, ivar, nevery));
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

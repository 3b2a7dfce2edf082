#include "fix_lmpdem_watch.h"

#include "lmpdem_util.h"

#include "error.h"
#include "input.h"
#include "variable.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixLmpdemWatch::FixLmpdemWatch(LAMMPS *_lmp, int narg, char **arg, int narg_expected, const char *usage) :
    Fix(_lmp, narg, arg), ivar(-1)
{
  const bool keyword = narg == narg_expected + 2 && strcmp(arg[narg - 2], "tallies") == 0;
  if ((narg != narg_expected && !keyword) || strncmp(arg[4], "v_", 2) != 0)
    error->all(FLERR, "Illegal fix {} command: fix ID group {} N {} [tallies yes|no]", style, style, usage);
  if (keyword) tallies = utils::logical(FLERR, arg[narg - 1], false, lmp) == 1;
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1) error->all(FLERR, "fix {}: N must be >= 1", style);
  varname = arg[4] + 2;
  scalar_flag = 1;
  extscalar = 0;
  restart_global = 1;
}

int FixLmpdemWatch::setmask()
{
  return END_OF_STEP;
}

void FixLmpdemWatch::init()
{
  ivar = input->variable->find(varname.c_str());
  if (ivar < 0) error->all(FLERR, "fix {}: variable {} does not exist", style, varname);
  if (!input->variable->equalstyle(ivar))
    error->all(FLERR, "fix {}: variable {} is not equal-style", style, varname);
  if (tallies) LMPDEM::arm_variable_every(lmp, nevery);    // the variable may read energy tallies
}

double FixLmpdemWatch::watched()
{
  if (!tallies) return input->variable->compute_equal(ivar);
  return LMPDEM::variable_every(lmp, ivar, nevery);
}

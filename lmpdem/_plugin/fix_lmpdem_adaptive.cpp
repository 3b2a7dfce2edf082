#include "fix_lmpdem_adaptive.h"

#include "lmpdem_util.h"

#include "error.h"
#include "input.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixLmpdemAdaptive::FixLmpdemAdaptive(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), ivar(-1)
{
  if (narg != 8 || strncmp(arg[4], "v_", 2) != 0)
    error->all(FLERR, "Illegal fix lmpdem/adaptive command: fix ID group lmpdem/adaptive N "
                      "v_indicator target v_fast v_slow");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery < 1) error->all(FLERR, "fix lmpdem/adaptive: N must be >= 1");
  varname = arg[4] + 2;
  target = utils::numeric(FLERR, arg[5], false, lmp);
  vfast = utils::numeric(FLERR, arg[6], false, lmp);
  vslow = std::fabs(utils::numeric(FLERR, arg[7], false, lmp));
  if (target <= 0.0) error->all(FLERR, "fix lmpdem/adaptive: target must be > 0");
  if (vslow <= 0.0 || vslow > std::fabs(vfast))
    error->all(FLERR, "fix lmpdem/adaptive: need 0 < |v_slow| <= |v_fast|");
  v = vfast;
  scalar_flag = 1;
  extscalar = 0;
  global_freq = 1;
  restart_global = 1;
}

int FixLmpdemAdaptive::setmask()
{
  return END_OF_STEP;
}

void FixLmpdemAdaptive::init()
{
  ivar = input->variable->find(varname.c_str());
  if (ivar < 0) error->all(FLERR, "fix lmpdem/adaptive: variable {} does not exist", varname);
  if (!input->variable->equalstyle(ivar))
    error->all(FLERR, "fix lmpdem/adaptive: variable {} is not equal-style", varname);
  LMPDEM::arm_variable_every(lmp, nevery);    // the indicator reads energy computes
}

void FixLmpdemAdaptive::end_of_step()
{
  const double indicator = LMPDEM::variable_every(lmp, ivar, nevery);
  double speed = std::fabs(v);
  if (indicator > target)
    speed = std::max(0.5 * speed, vslow);
  else if (indicator < 0.25 * target)
    speed = std::min(1.1 * speed, std::fabs(vfast));
  v = std::copysign(speed, vfast);
}

double FixLmpdemAdaptive::compute_scalar()
{
  return v;
}

void FixLmpdemAdaptive::write_restart(FILE *fp)
{
  LMPDEM::write_restart_values(lmp, fp, &v, 1);
}

void FixLmpdemAdaptive::restart(char *buf)
{
  v = reinterpret_cast<double *>(buf)[0];
}

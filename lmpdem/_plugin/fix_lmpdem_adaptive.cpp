#include "fix_lmpdem_adaptive.h"

#include "lmpdem_util.h"

#include "error.h"

#include <algorithm>
#include <cmath>

using namespace LAMMPS_NS;

FixLmpdemAdaptive::FixLmpdemAdaptive(LAMMPS *_lmp, int narg, char **arg) :
    FixLmpdemWatch(_lmp, narg, arg, 8, "v_indicator target v_fast v_slow")
{
  target = utils::numeric(FLERR, arg[5], false, lmp);
  vfast = utils::numeric(FLERR, arg[6], false, lmp);
  vslow = std::fabs(utils::numeric(FLERR, arg[7], false, lmp));
  if (target <= 0.0) error->all(FLERR, "fix lmpdem/adaptive: target must be > 0");
  if (vslow <= 0.0 || vslow > std::fabs(vfast))
    error->all(FLERR, "fix lmpdem/adaptive: need 0 < |v_slow| <= |v_fast|");
  v = vfast;
  global_freq = 1;
}

void FixLmpdemAdaptive::end_of_step()
{
  const double indicator = watched();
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

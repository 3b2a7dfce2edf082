#include "fix_lmpdem_move.h"

#include "atom.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixLmpdemMove::FixLmpdemMove(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), axis(-1), source(nullptr), dtv(0.0), dtf(0.0)
{
  if (narg != 5) error->all(FLERR, "fix lmpdem/move: expected AXIS FIX-ID");
  if (strlen(arg[3]) == 1 && arg[3][0] >= 'x' && arg[3][0] <= 'z') axis = arg[3][0] - 'x';
  if (axis < 0) error->all(FLERR, "fix lmpdem/move: AXIS must be x, y or z, got {}", arg[3]);
  source_id = arg[4];
  if (!atom->rmass_flag) error->all(FLERR, "fix lmpdem/move requires per-atom masses (rmass)");
  time_integrate = 1;
}

int FixLmpdemMove::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

void FixLmpdemMove::init()
{
  source = modify->get_fix_by_id(source_id);
  if (!source) error->all(FLERR, "fix lmpdem/move: fix {} does not exist", source_id);
  if (!source->scalar_flag) error->all(FLERR, "fix lmpdem/move: fix {} has no global scalar", source_id);
  reset_dt();
}

void FixLmpdemMove::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixLmpdemMove::initial_integrate(int)
{
  const double speed = source->compute_scalar();
  double **x = atom->x, **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / rmass[i];
    for (int d = 0; d < 3; d++) {
      if (d == axis)
        v[i][d] = speed;
      else
        v[i][d] += dtfm * f[i][d];
      x[i][d] += dtv * v[i][d];
    }
  }
}

void FixLmpdemMove::final_integrate()
{
  double **v = atom->v, **f = atom->f;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / rmass[i];
    for (int d = 0; d < 3; d++)
      if (d != axis) v[i][d] += dtfm * f[i][d];
  }
}

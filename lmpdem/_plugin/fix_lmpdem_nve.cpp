#include "fix_lmpdem_nve.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ----------------------------------------------------------------------
   The operations, and their order, are those of nve/bpm/sphere in LAMMPS 22 Jul 2025
   (dtfm = dtf / m, v += dtfm f, x += dtv v, dtirotate = dtf / (inertia (r r m)),
   omega += dtirotate torque), so positions, velocities and spins are identical bit for bit
   (tests/plugin/test_nve.py); only the quaternion (MathExtra::richardson_sphere, 16 % of a
   step on a bonded packing) is left out.
------------------------------------------------------------------------- */

FixLmpdemNVESphere::FixLmpdemNVESphere(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), dtv(0.0), dtf(0.0), inertia(0.4)
{
  for (int a = 3; a < narg; a++) {
    if (strcmp(arg[a], "disc") == 0) {
      if (domain->dimension != 2) error->all(FLERR, "fix lmpdem/nve/sphere disc requires 2d");
      inertia = 0.5;
    } else
      error->all(FLERR, "fix lmpdem/nve/sphere: unknown keyword {}", arg[a]);
  }
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix lmpdem/nve/sphere requires finite-size particles (sphere, bpm/sphere)");
  time_integrate = 1;
}

int FixLmpdemNVESphere::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

void FixLmpdemNVESphere::init()
{
  reset_dt();
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] == 0.0)
      error->one(FLERR, "fix lmpdem/nve/sphere requires extended particles");
}

void FixLmpdemNVESphere::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

void FixLmpdemNVESphere::initial_integrate(int)
{
  update_atoms<true>();
}

void FixLmpdemNVESphere::final_integrate()
{
  update_atoms<false>();
}

// half kick of velocities and spins; with DRIFT (first half of a step) the drift of positions
template <bool DRIFT> void FixLmpdemNVESphere::update_atoms()
{
  double **x = atom->x, **v = atom->v, **f = atom->f;
  double **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = (igroup == atom->firstgroup) ? atom->nfirst : atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / rmass[i];
    v[i][0] += dtfm * f[i][0];
    v[i][1] += dtfm * f[i][1];
    v[i][2] += dtfm * f[i][2];
    if (DRIFT) {
      x[i][0] += dtv * v[i][0];
      x[i][1] += dtv * v[i][1];
      x[i][2] += dtv * v[i][2];
    }
    const double dtirotate = dtf / (inertia * (radius[i] * radius[i] * rmass[i]));
    omega[i][0] += dtirotate * torque[i][0];
    omega[i][1] += dtirotate * torque[i][1];
    omega[i][2] += dtirotate * torque[i][2];
  }
}

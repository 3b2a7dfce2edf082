#include "fix_lmpdem_energy.h"

#include "lmpdem_util.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ----------------------------------------------------------------------
   fix lmpdem/damping: the damping of fix damping/cundall (f' = f (1 - gamma sgn(f v)), the same
   operations, so the same bits) and the tally below in one pass over the atoms; as
   damping/cundall it also damps the setup force evaluation of a run, which is not tallied.
   fix lmpdem/damping/tally: work of the force removed by fix damping/cundall.
   damping/cundall (same group and coefficients, defined just BEFORE this fix, so that post_force
   sees the damped values) replaced each component f by f' = f (1 - gamma sgn(f v)), v the
   half-step velocity, sgn(0) = +1.  Since 1 - gamma sgn > 0 the sign of f' v is that of f v, so
   the undamped component is f = f' / (1 - gamma sgn(f' v)).  The damped force f' acts from the
   half-kick of this step to the one of the next, centred on v + (dt/2) f'/m, which makes
   kinetic + elastic + this tally consistent with the leapfrog update of the velocities.
   Vector element 3: the same dissipation as YADE's NewtonIntegrator books it (nonviscDamp:
   gamma |f_k| |v_k| dt per component, f undamped, v the velocity it sees; the torques alike),
   driven components included: YADE books the damping of a body's blocked degrees of freedom
   too, where the force removed does no work, so its book exceeds the work of the damping.
------------------------------------------------------------------------- */

FixLmpdemDampingTally::FixLmpdemDampingTally(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), apply(strcmp(style, "lmpdem/damping") == 0), dlin(0.0), dang(0.0), dyade(0.0)
{
  if (narg < 5)
    error->all(FLERR, "Illegal fix {} command: gamma_lin gamma_ang [disc] [driven x|y|z]", style);
  gamma_lin = utils::numeric(FLERR, arg[3], false, lmp);
  gamma_ang = utils::numeric(FLERR, arg[4], false, lmp);
  if (gamma_lin < 0.0 || gamma_lin >= 1.0 || gamma_ang < 0.0 || gamma_ang >= 1.0)
    error->all(FLERR, "fix {}: damping coefficients must be in [0, 1)", style);
  inertia = 0.4;
  driven = -1;
  for (int a = 5; a < narg; a++) {
    if (strcmp(arg[a], "disc") == 0) {
      if (domain->dimension != 2) error->all(FLERR, "fix {} disc requires 2d", style);
      inertia = 0.5;
    } else if (strcmp(arg[a], "driven") == 0 && a + 1 < narg) {
      // a component whose motion is prescribed (fix move): the force removed there does no work
      const char *d = arg[++a];
      driven = (strcmp(d, "x") == 0) ? 0 : (strcmp(d, "y") == 0) ? 1 : (strcmp(d, "z") == 0) ? 2 : -2;
      if (driven < 0) error->all(FLERR, "fix {}: driven needs x, y or z", style);
    } else
      error->all(FLERR, "fix {}: unknown keyword {}", style, arg[a]);
  }
  if (!atom->omega_flag || !atom->torque_flag || !atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "fix {} requires finite-size particles (sphere, bpm/sphere)", style);
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  extscalar = 1;
  extvector = 1;
  global_freq = 1;
  restart_global = 1;
}

int FixLmpdemDampingTally::setmask()
{
  return POST_FORCE;
}

void FixLmpdemDampingTally::init()
{
  if (apply) return;
  // post_force runs in definition order: the matching damping/cundall must come before us
  bool found = false;
  for (auto &ifix : modify->get_fix_list()) {
    if (ifix == this) break;
    if (strcmp(ifix->style, "damping/cundall") == 0 && ifix->igroup == igroup) found = true;
  }
  if (!found && comm->me == 0)
    error->warning(FLERR,
                   "fix lmpdem/damping/tally {}: no fix damping/cundall on the same group defined "
                   "before it; the tally assumes one with the same coefficients",
                   id);
}

void FixLmpdemDampingTally::setup(int)
{
  if (apply) pass<true, false>();
}

void FixLmpdemDampingTally::post_force(int)
{
  if (apply)
    pass<true, true>();
  else
    pass<false, true>();
}

template <bool DAMP, bool TALLY> void FixLmpdemDampingTally::pass()
{
  double **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  double *rmass = atom->rmass, *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const double dth = 0.5 * dt * force->ftm2v;
  // in 2d only x, y forces and the z torque do work (enforce2d may come later in the list)
  const bool two_d = domain->dimension == 2;
  const int kf_end = two_d ? 2 : 3, kt_begin = two_d ? 2 : 0;
  // force removed from a component: f - f' = f' (1/(1 - gamma sgn) - 1), indexed by sgn >= 0
  const double cl[2] = {1.0 / (1.0 + gamma_lin) - 1.0, 1.0 / (1.0 - gamma_lin) - 1.0};
  const double ca[2] = {1.0 / (1.0 + gamma_ang) - 1.0, 1.0 / (1.0 - gamma_ang) - 1.0};

  // damping factors 1 - gamma sgn, indexed by sgn >= 0 (damping/cundall's 1.0 - gamma * sign)
  const double dl[2] = {1.0 - gamma_lin * -1.0, 1.0 - gamma_lin * 1.0};
  const double da[2] = {1.0 - gamma_ang * -1.0, 1.0 - gamma_ang * 1.0};

  double sl = 0.0, sa = 0.0, syl = 0.0, sya = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double *fi = f[i], *ti = torque[i];
    const double *vi = v[i], *wi = omega[i];
    if (DAMP) {
      for (int k = 0; k < 3; k++) fi[k] *= dl[fi[k] * vi[k] >= 0.0];
      for (int k = 0; k < 3; k++) ti[k] *= da[ti[k] * wi[k] >= 0.0];
    }
    if (!TALLY) continue;
    const double m = rmass[i];
    const double hm = dth / m;
    const double hI = dth / (inertia * m * radius[i] * radius[i]);
    for (int k = 0; k < kf_end; k++) {
      const double fp = fi[k];
      const double removed = fp * cl[fp * vi[k] >= 0.0];
      syl += fabs((fp + removed) * vi[k]);    // YADE: |f| |v|, f = f' + removed
      if (k == driven) continue;
      // (f - f') (v + dt f'/(2m)), 0 for f' = 0; times dt below
      sl += removed * (vi[k] + hm * fp);
    }
    for (int k = kt_begin; k < 3; k++) {
      const double tp = ti[k];
      const double removed = tp * ca[tp * wi[k] >= 0.0];
      sya += fabs((tp + removed) * wi[k]);
      sa += removed * (wi[k] + hI * tp);
    }
  }
  if (TALLY) {
    dlin += sl * dt;
    dang += sa * dt;
    dyade += (syl * gamma_lin + sya * gamma_ang) * dt;
  }
}

double FixLmpdemDampingTally::compute_scalar()
{
  double local[2] = {dlin, dang}, all[2];
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_SUM, world);
  return all[0] + all[1];
}

double FixLmpdemDampingTally::compute_vector(int n)
{
  double local = (n == 0) ? dlin : (n == 1) ? dang : dyade, all;
  MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  return all;
}

void FixLmpdemDampingTally::write_restart(FILE *fp)
{
  // called on all ranks (Modify::write_restart), so the collective sum is safe here
  double local[3] = {dlin, dang, dyade}, all[3];
  MPI_Allreduce(local, all, 3, MPI_DOUBLE, MPI_SUM, world);
  LMPDEM::write_restart_values(lmp, fp, all, 3);
}

void FixLmpdemDampingTally::restart(char *buf)
{
  auto *list = reinterpret_cast<double *>(buf);
  // keep the global sum: rank 0 carries the restored total
  dlin = (comm->me == 0) ? list[0] : 0.0;
  dang = (comm->me == 0) ? list[1] : 0.0;
  dyade = (comm->me == 0) ? list[2] : 0.0;
}

/* ----------------------------------------------------------------------
   fix lmpdem/work: external work of a kinematically driven group (a plate) along one axis,
   W += -v dt (F(n) + F(n+1)) / 2, with F the summed force on the group along the axis as left
   by the pair and bond styles (post_force of the first fix that runs; fix move and fix rigid
   do not change atom forces) and v its mass-averaged velocity over the step.
------------------------------------------------------------------------- */

FixLmpdemWork::FixLmpdemWork(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), work(0.0), disp(0.0), fprev(0.0), fnow(0.0), vnow(0.0)
{
  if (narg != 4) error->all(FLERR, "Illegal fix lmpdem/work command: fix ID group lmpdem/work x|y|z");
  if (strcmp(arg[3], "x") == 0)
    dim = 0;
  else if (strcmp(arg[3], "y") == 0)
    dim = 1;
  else if (strcmp(arg[3], "z") == 0)
    dim = 2;
  else
    error->all(FLERR, "fix lmpdem/work: dimension must be x, y or z");
  if (!atom->rmass_flag) error->all(FLERR, "fix lmpdem/work requires per-atom masses");
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 4;
  extscalar = 1;
  extvector = -1;
  extlist = new int[4]{1, 1, 0, 0};
  global_freq = 1;
  restart_global = 1;
}

FixLmpdemWork::~FixLmpdemWork()
{
  delete[] extlist;
}

int FixLmpdemWork::setmask()
{
  return POST_FORCE;
}

void FixLmpdemWork::init()
{
  // the force must be the interaction force: warn if a fix that may change forces on atoms of
  // this group runs its post_force before us (fix damping/cundall should exclude the plates)
  int *mask = atom->mask;
  for (auto &ifix : modify->get_fix_list()) {
    if (ifix == this) break;
    if (!(ifix->setmask() & POST_FORCE)) continue;
    if (strcmp(ifix->style, "lmpdem/work") == 0 || strcmp(ifix->style, "lmpdem/damping/tally") == 0)
      continue;
    int shared = 0, any;
    for (int i = 0; i < atom->nlocal; i++)
      if ((mask[i] & groupbit) && (mask[i] & ifix->groupbit)) shared = 1;
    MPI_Allreduce(&shared, &any, 1, MPI_INT, MPI_MAX, world);
    if (any && comm->me == 0)
      error->warning(FLERR,
                     "fix lmpdem/work {}: fix {} changes forces on its group before it; the work "
                     "then uses the changed forces",
                     id, ifix->id);
  }
}

void FixLmpdemWork::measure(double &force, double &vel)
{
  double **f = atom->f, **v = atom->v;
  double *rmass = atom->rmass;
  int *mask = atom->mask;
  double local[3] = {0.0, 0.0, 0.0}, all[3];
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      local[0] += f[i][dim];
      local[1] += rmass[i] * v[i][dim];
      local[2] += rmass[i];
    }
  MPI_Allreduce(local, all, 3, MPI_DOUBLE, MPI_SUM, world);
  force = all[0];
  vel = (all[2] > 0.0) ? all[1] / all[2] : 0.0;
}

void FixLmpdemWork::setup(int)
{
  // force at the start of the run; no displacement happens in setup
  measure(fnow, vnow);
  fprev = fnow;
}

void FixLmpdemWork::post_force(int)
{
  measure(fnow, vnow);
  const double du = vnow * update->dt;
  work -= du * 0.5 * (fprev + fnow);
  disp += du;
  fprev = fnow;
}

double FixLmpdemWork::compute_scalar()
{
  return work;
}

double FixLmpdemWork::compute_vector(int n)
{
  switch (n) {
    case 0:
      return work;
    case 1:
      return fnow;
    case 2:
      return vnow;
    default:
      return disp;
  }
}

void FixLmpdemWork::write_restart(FILE *fp)
{
  const double list[2] = {work, disp};
  LMPDEM::write_restart_values(lmp, fp, list, 2);
}

void FixLmpdemWork::restart(char *buf)
{
  auto *list = reinterpret_cast<double *>(buf);
  work = list[0];
  disp = list[1];
}

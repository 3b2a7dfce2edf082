#include "fix_lmpdem_platen.h"

#include "cohfrict_law.h"
#include "lmpdem_util.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixLmpdemPlaten::FixLmpdemPlaten(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), mu(0.0), idx_ref(-1), idx_shear(-1), refset(false), work(0.0), disp(0.0),
    fprev(0.0), fnow(0.0), slip(0.0), lateral{0.0, 0.0, 0.0}, energy_local(0.0),
    shear_energy_local(0.0), touching_local(0.0), servo(false), sigma(0.0), gain(0.0), vmax(0.0),
    ivar(-1), ktouch(0.0), vtouch(0.0), target(0.0), impulse(0.0)
{
  const int ntypes = atom->ntypes;
  const int base = 7 + ntypes;
  const bool friction = narg >= base + 2 + ntypes && strcmp(arg[base], "friction") == 0;
  const int after = friction ? base + 2 + ntypes : base;
  const bool servoed = narg == after + 5 && strcmp(arg[after], "servo") == 0;
  if (narg != after && !servoed)
    error->all(FLERR,
               "Illegal fix lmpdem/platen command: fix ID group lmpdem/platen x|y|z lower|upper "
               "position velocity Ec_1 ... Ec_{} [friction mu nu_1 ... nu_{}] [servo sigma "
               "v_area gain vmax] (one modulus and one K_s/K_n per atom type)",
               ntypes, ntypes);
  if (strcmp(arg[3], "x") == 0)
    dim = 0;
  else if (strcmp(arg[3], "y") == 0)
    dim = 1;
  else if (strcmp(arg[3], "z") == 0)
    dim = 2;
  else
    error->all(FLERR, "fix lmpdem/platen: axis must be x, y or z");
  if (domain->dimension == 2 && dim == 2) error->all(FLERR, "fix lmpdem/platen: axis z in 2d");
  if (strcmp(arg[4], "lower") == 0)
    side = 1.0;
  else if (strcmp(arg[4], "upper") == 0)
    side = -1.0;
  else
    error->all(FLERR, "fix lmpdem/platen: side must be lower or upper");
  pos0 = utils::numeric(FLERR, arg[5], false, lmp);
  vel = utils::numeric(FLERR, arg[6], false, lmp);
  ec.assign(ntypes + 1, 0.0);
  for (int t = 1; t <= ntypes; t++) {
    ec[t] = utils::numeric(FLERR, arg[6 + t], false, lmp);
    if (ec[t] < 0.0) error->all(FLERR, "fix lmpdem/platen: E_c of type {} must be >= 0", t);
  }
  if (friction) {
    mu = utils::numeric(FLERR, arg[8 + ntypes], false, lmp);
    if (!(mu >= 0.0)) error->all(FLERR, "fix lmpdem/platen: friction mu must be >= 0");
    nu.assign(ntypes + 1, 0.0);
    for (int t = 1; t <= ntypes; t++) {
      nu[t] = utils::numeric(FLERR, arg[8 + ntypes + t], false, lmp);
      if (nu[t] < 0.0) error->all(FLERR, "fix lmpdem/platen: nu of type {} must be >= 0", t);
    }
  }
  if (servoed) servo_args(5, arg + after);
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "fix lmpdem/platen requires finite-size particles (sphere, bpm/sphere)");
  if (mu > 0.0 && (!atom->omega_flag || !atom->torque_flag))
    error->all(FLERR, "fix lmpdem/platen friction requires spins and torques (sphere, bpm/sphere)");
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 13;
  extscalar = 1;
  extvector = -1;
  extlist = new int[13]{1, 1, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1};
  global_freq = 1;
  restart_global = 1;
  ref_name = std::string("lmpdem_platen_") + id;
  shear_name = ref_name + "_shear";
}

FixLmpdemPlaten::~FixLmpdemPlaten()
{
  delete[] extlist;
}

void FixLmpdemPlaten::post_constructor()
{
  // not in the constructor: Modify is still adding this fix there
  // the reference overlaps migrate with the atoms and go into restart files
  // with friction, the tangential forces too (mu = 0 keeps the frictionless fix's one array)
  const std::string names[2] = {ref_name, shear_name};
  const int ncols[2] = {1, 3};
  int indices[2];
  bool fresh;
  LMPDEM::ensure_property_fix(lmp, ref_name + "_fix", names, ncols, mu > 0.0 ? 2 : 1, indices,
                              fresh);
  idx_ref = indices[0];
  if (!fresh) refset = true;
}

int FixLmpdemPlaten::setmask()
{
  return POST_FORCE;
}

void FixLmpdemPlaten::init()
{
  int flag, cols;
  idx_ref = atom->find_custom(ref_name.c_str(), flag, cols);
  if (idx_ref < 0) error->all(FLERR, "fix lmpdem/platen {}: reference overlaps are missing", id);
  if (mu > 0.0) {
    idx_shear = atom->find_custom(shear_name.c_str(), flag, cols);
    if (idx_shear < 0) error->all(FLERR, "fix lmpdem/platen {}: tangential forces are missing", id);
  }
  if (servo) {
    ivar = input->variable->find(area_name.c_str());
    if (ivar < 0) error->all(FLERR, "fix lmpdem/platen {}: variable {} does not exist", id, area_name);
    if (!input->variable->equalstyle(ivar))
      error->all(FLERR, "fix lmpdem/platen {}: variable {} is not equal-style", id, area_name);
  }
}

// `servo SIGMA v_AREA GAIN VMAX` (constructor and fix_modify) or `velocity V` (fix_modify):
// returns the arguments used
int FixLmpdemPlaten::servo_args(int narg, char **arg)
{
  if (narg >= 2 && strcmp(arg[0], "velocity") == 0) {
    vel = utils::numeric(FLERR, arg[1], false, lmp);
    servo = false;
    target = 0.0;
    return 2;
  }
  if (narg < 5 || strcmp(arg[0], "servo") != 0) return 0;
  sigma = utils::numeric(FLERR, arg[1], false, lmp);
  if (strncmp(arg[2], "v_", 2) != 0)
    error->all(FLERR, "fix lmpdem/platen servo: the area must be an equal-style variable v_name");
  area_name = arg[2] + 2;
  gain = utils::numeric(FLERR, arg[3], false, lmp);
  vmax = utils::numeric(FLERR, arg[4], false, lmp);
  if (!(sigma >= 0.0)) error->all(FLERR, "fix lmpdem/platen servo: sigma must be >= 0");
  if (!(gain > 0.0 && gain <= 1.0)) error->all(FLERR, "fix lmpdem/platen servo: gain must be in (0, 1]");
  if (!(vmax > 0.0)) error->all(FLERR, "fix lmpdem/platen servo: vmax must be > 0");
  servo = true;
  ivar = -1;    // looked up at init: the variable may be defined after the fix
  return 5;
}

int FixLmpdemPlaten::modify_param(int narg, char **arg)
{
  const int used = servo_args(narg, arg);
  if (used && servo && update->whichflag) init();
  return used;
}

// The platen's velocity this step: that of the grains touching it at the last step (their
// K_n-weighted mean: a face moving as one keeps its push) plus the correction of the last
// step's force error, gain x error / K (the move that the touching grains' springs alone would
// need to cancel it; the grains behind are softer, so it undershoots), capped at vmax
double FixLmpdemPlaten::servo_velocity()
{
  target = sigma * input->variable->compute_equal(ivar);
  const double error = -side * fprev - target;    // the grains' push minus the target
  if (ktouch <= 0.0) return error < 0.0 ? side * vmax : 0.0;    // nothing touches: approach
  double v = gain * error / (ktouch * update->dt);
  v = v > vmax ? vmax : (v < -vmax ? -vmax : v);
  return vtouch - side * v;
}

void FixLmpdemPlaten::apply(bool advance)
{
  double **x = atom->x, **f = atom->f;
  double *radius = atom->radius;
  double **ref = atom->darray[idx_ref];
  int *mask = atom->mask, *type = atom->type;
  const int nlocal = atom->nlocal;
  const double plane = pos0 + disp;
  // summed over ranks: axial force, then with friction dissipation and lateral force
  // and the summed stiffness of the touching grains and their stiffness-weighted axial velocity
  // (the servo's)
  double sums[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double e = 0.0, n = 0.0;
  shear_energy_local = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    // overlap of the grain with the half-space behind the plane
    const double geometric = radius[i] - side * (x[i][dim] - plane);
    const double delta = geometric - ref[i][0];
    if (delta <= 0.0) {
      if (mu > 0.0) sums[1] += shear(i, 2.0 * ec[type[i]] * radius[i], 0.0, 0.0, false, nullptr);
      continue;
    }
    const double k = 2.0 * ec[type[i]] * radius[i];
    const double fn = k * delta;
    f[i][dim] += side * fn;
    sums[0] += side * fn;
    e += 0.5 * fn * delta;
    n += 1.0;
    sums[5] += k;
    sums[6] += k * atom->v[i][dim];
    if (mu > 0.0) sums[1] += shear(i, k, fn, geometric, advance, sums + 2);
  }
  double all[7];
  if (servo) {
    MPI_Allreduce(sums, all, 7, MPI_DOUBLE, MPI_SUM, world);
    ktouch = all[5];
    vtouch = ktouch > 0.0 ? all[6] / ktouch : 0.0;
  } else
    MPI_Allreduce(sums, all, mu > 0.0 ? 5 : 1, MPI_DOUBLE, MPI_SUM, world);
  fnow = -all[0];    // force of the grains on the platen
  if (mu > 0.0) {
    slip += all[1];
    for (int c = 0; c < 3; c++) lateral[c] = all[2 + c];
  }
  energy_local = e;
  touching_local = n;
}

// The tangential spring of grain i (normal stiffness kn, normal force fn, geometric overlap
// delta) against the platen, body A of the contact law: at rest across the axis (its axial
// motion is projected out of the increment) and without spin.  In regular steps the stored
// force is advanced and capped at mu fn; it is applied with its torque at the contact point
// (lever arm R - delta/2), its reaction added to lat.  A grain off the platen (lat null) loses
// its force.  Returns the energy dissipated this step (a lost force: its stored energy).
double FixLmpdemPlaten::shear(int i, double kn, double fn, double delta, bool advance, double *lat)
{
  using namespace LMPDEM;
  double *h = atom->darray[idx_shear][i];
  V3 fs = load3(h);
  const double ks = nu[atom->type[i]] * kn;
  if (!lat) {
    const double f2 = dot(fs, fs);
    if (f2 == 0.0) return 0.0;
    store3(h, {0.0, 0.0, 0.0});
    return spring_energy(f2, ks);
  }
  double axis[3] = {0.0, 0.0, 0.0};
  axis[dim] = side;
  Geometry g;    // what the shear kernel reads: the normal and the lever arms
  g.n = load3(axis);    // from the platen to the grain
  g.aA = 0.0;
  g.aB = atom->radius[i] - 0.5 * delta;
  double dissipated = 0.0;
  if (advance) {
    const V3 still = {0.0, 0.0, 0.0};
    V3 nprev = g.n, fprev;
    advance_shear<double>(g, still, load3(atom->v[i]), still, load3(atom->omega[i]), ks,
                          update->dt, fs, nprev, &fprev);
    dissipated = cap_shear(fs, mu * fn, ks, fprev);
  }
  store3(h, fs);
  V3 fB, tA, tB;
  contact_forces(g, 0.0, fs, fB, tA, tB);
  const double force[3] = {fB.x, fB.y, fB.z}, torque[3] = {tB.x, tB.y, tB.z};
  for (int c = 0; c < 3; c++) {
    atom->f[i][c] += force[c];
    atom->torque[i][c] += torque[c];
    lat[c] -= force[c];
  }
  shear_energy_local += spring_energy(dot(fs, fs), ks);
  return dissipated;
}

void FixLmpdemPlaten::setup(int)
{
  if (!refset) {
    double **x = atom->x;
    double *radius = atom->radius;
    double **ref = atom->darray[idx_ref];
    int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      const double delta = radius[i] - side * (x[i][dim] - pos0);
      ref[i][0] = delta > 0.0 ? delta : 0.0;
    }
    refset = true;
  }
  apply(false);    // the setup call reproduces the last step's forces: no shear increment
  fprev = fnow;
  if (servo) target = sigma * input->variable->compute_equal(ivar);
}

void FixLmpdemPlaten::post_force(int)
{
  // the plane moves first: the positions of this step are those after the drift
  if (servo) vel = servo_velocity();
  const double du = vel * update->dt;
  disp += du;
  apply(true);
  work -= du * 0.5 * (fprev + fnow);
  impulse += update->dt * 0.5 * (fprev + fnow);
  fprev = fnow;
}

double FixLmpdemPlaten::compute_scalar()
{
  return work;
}

double FixLmpdemPlaten::compute_vector(int n)
{
  if (n == 4 || n == 5 || n == 6) {
    double local = (n == 4) ? energy_local : (n == 5) ? touching_local : shear_energy_local, all;
    MPI_Allreduce(&local, &all, 1, MPI_DOUBLE, MPI_SUM, world);
    return all;
  }
  switch (n) {
    case 0:
      return work;
    case 1:
      return fnow;
    case 2:
      return vel;
    case 3:
      return disp;
    case 7:
      return slip;
    case 11:
      return -side * target;
    case 12:
      return impulse;
    default:
      return lateral[n - 8];
  }
}

void FixLmpdemPlaten::write_restart(FILE *fp)
{
  // every value whatever the mode: a platen servoed in one stage only (the top one of a confined
  // test) keeps its impulse through a restart
  const double list[5] = {work, disp, fprev, slip, impulse};
  LMPDEM::write_restart_values(lmp, fp, list, 5);
}

void FixLmpdemPlaten::restart(char *buf)
{
  auto *list = reinterpret_cast<double *>(buf);
  work = list[0];
  disp = list[1];
  fprev = list[2];
  slip = list[3];
  impulse = list[4];
  refset = true;
}

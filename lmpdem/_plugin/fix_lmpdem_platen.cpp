#include "fix_lmpdem_platen.h"

#include "lmpdem_util.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixLmpdemPlaten::FixLmpdemPlaten(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), idx_ref(-1), refset(false), work(0.0), disp(0.0), fprev(0.0), fnow(0.0),
    energy_local(0.0), touching_local(0.0)
{
  const int ntypes = atom->ntypes;
  if (narg != 7 + ntypes)
    error->all(FLERR,
               "Illegal fix lmpdem/platen command: fix ID group lmpdem/platen x|y|z lower|upper "
               "position velocity Ec_1 ... Ec_{} (one modulus per atom type)",
               ntypes);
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
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "fix lmpdem/platen requires finite-size particles (sphere, bpm/sphere)");
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 6;
  extscalar = 1;
  extvector = -1;
  extlist = new int[6]{1, 1, 0, 0, 1, 1};
  global_freq = 1;
  restart_global = 1;
  ref_name = std::string("lmpdem_platen_") + id;
}

FixLmpdemPlaten::~FixLmpdemPlaten()
{
  delete[] extlist;
}

void FixLmpdemPlaten::post_constructor()
{
  // not in the constructor: Modify is still adding this fix there
  // the reference overlaps migrate with the atoms and go into restart files
  const int ncol = 1;
  bool fresh;
  LMPDEM::ensure_property_fix(lmp, ref_name + "_fix", &ref_name, &ncol, 1, &idx_ref, fresh);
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
}

void FixLmpdemPlaten::apply()
{
  double **x = atom->x, **f = atom->f;
  double *radius = atom->radius;
  double **ref = atom->darray[idx_ref];
  int *mask = atom->mask, *type = atom->type;
  const int nlocal = atom->nlocal;
  const double plane = pos0 + disp;
  double fsum = 0.0, e = 0.0, n = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    // overlap of the grain with the half-space behind the plane
    const double delta = radius[i] - side * (x[i][dim] - plane) - ref[i][0];
    if (delta <= 0.0) continue;
    const double k = 2.0 * ec[type[i]] * radius[i];
    const double fn = k * delta;
    f[i][dim] += side * fn;
    fsum += side * fn;
    e += 0.5 * fn * delta;
    n += 1.0;
  }
  double all;
  MPI_Allreduce(&fsum, &all, 1, MPI_DOUBLE, MPI_SUM, world);
  fnow = -all;    // force of the grains on the platen
  energy_local = e;
  touching_local = n;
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
  apply();
  fprev = fnow;
}

void FixLmpdemPlaten::post_force(int)
{
  // the plane moves first: the positions of this step are those after the drift
  const double du = vel * update->dt;
  disp += du;
  apply();
  work -= du * 0.5 * (fprev + fnow);
  fprev = fnow;
}

double FixLmpdemPlaten::compute_scalar()
{
  return work;
}

double FixLmpdemPlaten::compute_vector(int n)
{
  if (n == 4 || n == 5) {
    double local = (n == 4) ? energy_local : touching_local, all;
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
    default:
      return disp;
  }
}

void FixLmpdemPlaten::write_restart(FILE *fp)
{
  const double list[3] = {work, disp, fprev};
  LMPDEM::write_restart_values(lmp, fp, list, 3);
}

void FixLmpdemPlaten::restart(char *buf)
{
  auto *list = reinterpret_cast<double *>(buf);
  work = list[0];
  disp = list[1];
  fprev = list[2];
  refset = true;
}

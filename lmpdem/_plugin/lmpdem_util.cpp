#include "lmpdem_util.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "variable.h"

#include <cstring>

using namespace LAMMPS_NS;

namespace LMPDEM {

Fix *ensure_property_fix(LAMMPS *lmp, const std::string &fix_id, const std::string *names,
                         const int *ncols, int narrays, int *indices, bool &fresh)
{
  Fix *fix = lmp->modify->get_fix_by_id(fix_id);
  fresh = false;
  if (!fix) {
    std::string cmd = fix_id + " all property/atom";
    for (int k = 0; k < narrays; k++)
      cmd += " d2_" + names[k] + " " + std::to_string(ncols[k]);
    cmd += " writedata no";
    fix = lmp->modify->add_fix(cmd);
    // Modify::add_fix unpacks per-atom restart data of a fix with this ID and sets restart_reset
    fresh = !fix->restart_reset;
    fix->restart_reset = 0;
  }
  // fix property/atom does not declare its exchange size (its Kokkos variant does); the
  // buffers of Comm::exchange and Irregular::migrate_atoms are sized by it.  One undeclared row
  // of bond history (8 x bond_per_atom doubles) overran a fresh Irregular buffer (`balance`).
  fix->maxexchange = 0;
  for (int k = 0; k < narrays; k++) fix->maxexchange += ncols[k];
  for (int k = 0; k < narrays; k++) {
    int flag, cols;
    indices[k] = lmp->atom->find_custom(names[k].c_str(), flag, cols);
    if (indices[k] < 0 || flag != 1 || cols != ncols[k])
      lmp->error->all(FLERR,
                      "lmpdem: per-atom array {} of fix {} is missing or has {} columns "
                      "instead of {} (bond_per_atom or slots changed?)",
                      names[k], fix_id, cols, ncols[k]);
  }
  if (fresh) {
    const int nall = lmp->atom->nlocal + lmp->atom->nghost;
    for (int k = 0; k < narrays; k++) {
      double **a = lmp->atom->darray[indices[k]];
      for (int i = 0; i < nall; i++) memset(a[i], 0, sizeof(double) * ncols[k]);
    }
  }
  return fix;
}

bool energy_wanted(LAMMPS *lmp, int eflag_global)
{
  const Update *u = lmp->update;
  return eflag_global || u->setupflag || u->ntimestep == u->laststep;
}

void check_energy_step(LAMMPS *lmp, bigint step, const char *what)
{
  if (step >= 0 && step != lmp->update->ntimestep)
    lmp->error->all(FLERR,
                    "compute lmpdem/{}: elastic energies were last tallied on step {}, not on "
                    "this step {}; read them at an output step (thermo, fix ave/time, fix print, "
                    "dump) or between runs",
                    what, step, lmp->update->ntimestep);
}

void arm_variable_every(LAMMPS *lmp, int nevery)
{
  lmp->modify->addstep_compute_all((lmp->update->ntimestep / nevery) * nevery + nevery);
}

double variable_every(LAMMPS *lmp, int ivar, int nevery)
{
  lmp->modify->clearstep_compute();
  const double value = lmp->input->variable->compute_equal(ivar);
  lmp->modify->addstep_compute(lmp->update->ntimestep + nevery);
  return value;
}

void write_restart_values(LAMMPS *lmp, FILE *fp, const double *values, int n)
{
  if (lmp->comm->me != 0) return;
  int size = n * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(values, sizeof(double), n, fp);
}

void remove_special(LAMMPS *lmp, int i, tagint partner)
{
  int *ns = lmp->atom->nspecial[i];
  tagint *sp = lmp->atom->special[i];
  const int ntot = ns[2];
  int p = 0;
  while (p < ntot && sp[p] != partner) p++;
  if (p == ntot) return;
  for (int m = p; m < ntot - 1; m++) sp[m] = sp[m + 1];
  for (int k = 0; k < 3; k++)
    if (p < ns[k]) ns[k]--;
}

static long epoch = 0;

long special_epoch()
{
  return epoch;
}

void clear_neighbor_special(LAMMPS *lmp, int i, tagint partner)
{
  epoch++;
  Neighbor *neighbor = lmp->neighbor;
  const tagint *tag = lmp->atom->tag;
  for (int l = 0; l < neighbor->nlist; l++) {
    NeighList *list = neighbor->lists[l];
    // occasional lists are rebuilt from the (updated) special lists when next used;
    // copies share the pages of the list they copy
    if (!list || list->occasional || list->copy || list->kokkos) continue;
    if (!list->firstneigh || !list->numneigh || !list->ilist) continue;
    // pairwise builds store ilist[i] = i for local atoms; otherwise search
    int found = (i < list->inum && list->ilist[i] == i);
    if (!found)
      for (int ii = 0; ii < list->inum; ii++)
        if (list->ilist[ii] == i) {
          found = 1;
          break;
        }
    if (!found) continue;
    int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj];
      if ((j >> SBBITS) & 3) {
        if (tag[j & NEIGHMASK] == partner) jlist[jj] = j & SPECIALMASK;
      }
    }
  }
}

}    // namespace LMPDEM

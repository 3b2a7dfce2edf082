#include "bond_lmpdem_cohfrict.h"

#include "cohfrict_law.h"
#include "lmpdem_util.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace LMPDEM;

static const char *FIX_ID = "LMPDEM_BOND_HISTORY";
static const char *HIST_NAME = "lmpdem_bond_hist";
static const char *ACC_NAME = "lmpdem_bond_acc";

// slot of the bond to `partner` in atom i's bond arrays (internal linkage: inlined, no PLT call)
static inline int find_slot(const tagint *bond_atom, int nbond, tagint partner)
{
  for (int m = 0; m < nbond; m++)
    if (bond_atom[m] == partner) return m;
  return -1;
}

int BondLmpdemCohFrict::slot_of(int i, tagint partner) const
{
  return find_slot(atom->bond_atom[i], atom->num_bond[i], partner);
}

BondLmpdemCohFrict::BondLmpdemCohFrict(LAMMPS *_lmp) :
    Bond(_lmp), Ec(nullptr), nuc(nullptr), tanmu(nullptr), Tstr(nullptr), Cstr(nullptr),
    idx_hist(-1), idx_acc(-1), r0_max_estimate(0.0), logfp(nullptr), slot_cache_stamp(-1),
    slot_cache_valid(false)
{
  partial_flag = 1;
  writedata = 1;
  single_extra = 4;
  svector = new double[4];
  for (double &c : cur) c = 0.0;
}

BondLmpdemCohFrict::~BondLmpdemCohFrict()
{
  delete[] svector;
  if (logfp) fclose(logfp);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(Ec);
    memory->destroy(nuc);
    memory->destroy(tanmu);
    memory->destroy(Tstr);
    memory->destroy(Cstr);
  }
  // the fix property/atom holding the bond history is kept on purpose (see lmpdem_util.h)
}

void BondLmpdemCohFrict::allocate()
{
  allocated = 1;
  const int np1 = atom->nbondtypes + 1;
  memory->create(Ec, np1, "bond:Ec");
  memory->create(nuc, np1, "bond:nuc");
  memory->create(tanmu, np1, "bond:tanmu");
  memory->create(Tstr, np1, "bond:T");
  memory->create(Cstr, np1, "bond:C");
  memory->create(setflag, np1, "bond:setflag");
  for (int i = 1; i < np1; i++) setflag[i] = 0;
}

/* ---------------------------------------------------------------------- */

void BondLmpdemCohFrict::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    const bool append = strcmp(arg[iarg], "log/append") == 0;
    if (append || strcmp(arg[iarg], "log") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "bond_style lmpdem/cohfrict: {} needs a file name", arg[iarg]);
      std::string name = arg[iarg + 1];
      // one file per rank: a bond across ranks is logged only by the owner of its lower-tag atom
      if (comm->nprocs > 1) name += "." + std::to_string(comm->me);
      if (logfp) fclose(logfp);
      logfp = fopen(name.c_str(), append ? "a" : "w");
      if (!logfp) error->one(FLERR, "bond_style lmpdem/cohfrict: cannot open log file {}", name);
      if (ftell(logfp) == 0) {
        fputs("# step time id_A id_B mode x y z F_n F_s energy_released\n", logfp);
        fflush(logfp);
      }
      iarg += 2;
    } else
      error->all(FLERR, "Unknown bond_style lmpdem/cohfrict keyword {}", arg[iarg]);
  }
}

void BondLmpdemCohFrict::coeff(int narg, char **arg)
{
  if (narg != 6) error->all(FLERR, "bond_coeff for lmpdem/cohfrict needs: N E_c nu_c tan_mu T C");
  if (!allocated) allocate();
  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  const double e = utils::numeric(FLERR, arg[1], false, lmp);
  const double nu = utils::numeric(FLERR, arg[2], false, lmp);
  const double tm = utils::numeric(FLERR, arg[3], false, lmp);
  const double t = utils::numeric(FLERR, arg[4], false, lmp);
  const double c = utils::numeric(FLERR, arg[5], false, lmp);
  if (e <= 0.0 || nu < 0.0 || tm < 0.0 || t < 0.0 || c < 0.0)
    error->all(FLERR, "bond_coeff lmpdem/cohfrict: need E_c > 0 and nu_c, tan_mu, T, C >= 0");
  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    Ec[i] = e;
    nuc[i] = nu;
    tanmu[i] = tm;
    Tstr[i] = t;
    Cstr[i] = c;
    setflag[i] = 1;
    count++;
  }
  if (count == 0) error->all(FLERR, "Incorrect args for bond coefficients");
}

void BondLmpdemCohFrict::init_style()
{
  if (force->newton_bond)
    error->all(FLERR, "bond_style lmpdem/cohfrict requires newton_bond off (newton on off)");
  if (force->special_lj[1] != 0.0 || force->special_lj[2] != 1.0 || force->special_lj[3] != 1.0 ||
      force->special_coul[1] != 1.0 || force->special_coul[2] != 1.0 ||
      force->special_coul[3] != 1.0)
    error->all(FLERR,
               "bond_style lmpdem/cohfrict requires special_bonds lj 0 1 1 coul 1 1 1 "
               "(bonded pairs excluded from the pair style but kept in its neighbour list)");
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "bond_style lmpdem/cohfrict requires atom attributes radius, omega, torque");
  if (atom->molecular != Atom::MOLECULAR)
    error->all(FLERR, "bond_style lmpdem/cohfrict cannot be used with atom style template");
  if (!comm->ghost_velocity)
    error->all(FLERR, "bond_style lmpdem/cohfrict requires comm_modify vel yes");
  if (force->angle || force->dihedral || force->improper)
    error->all(FLERR, "bond_style lmpdem/cohfrict cannot be used with angles/dihedrals/impropers");

  const std::string names[2] = {HIST_NAME, ACC_NAME};
  const int ncols[2] = {NH * atom->bond_per_atom, NACC};
  int idx[2];
  bool fresh;
  ensure_property_fix(lmp, FIX_ID, names, ncols, 2, idx, fresh);
  idx_hist = idx[0];
  idx_acc = idx[1];
  r0_max_estimate = 0.0;
  slot_cache_valid = false;
}

/* ---------------------------------------------------------------------- */

// Remove the bond to `partner` from local atom i: bond arrays (last slot moves into the hole,
// its history with it), 1-2 special list, and the special bits in the neighbour lists.
void BondLmpdemCohFrict::remove_bond(int i, tagint partner)
{
  const int m = slot_of(i, partner);
  if (m >= 0) {
    const int last = atom->num_bond[i] - 1;
    double *h = atom->darray[idx_hist][i];
    if (m != last) {
      atom->bond_type[i][m] = atom->bond_type[i][last];
      atom->bond_atom[i][m] = atom->bond_atom[i][last];
      memcpy(h + NH * m, h + NH * last, sizeof(double) * NH);
    }
    memset(h + NH * last, 0, sizeof(double) * NH);
    atom->num_bond[i]--;
  }
  remove_special(lmp, i, partner);
  clear_neighbor_special(lmp, i, partner);
}

void BondLmpdemCohFrict::log_break(bigint id_a, bigint id_b, const char *mode, const double *xc,
                                   double fn, double fs, double energy)
{
  if (!logfp) return;
  const double time = update->atime + (update->ntimestep - update->atimestep) * update->dt;
  fprintf(logfp, "%lld %.15g %lld %lld %s %.15g %.15g %.15g %.15g %.15g %.15g\n",
          (long long) update->ntimestep, time, (long long) id_a, (long long) id_b, mode, xc[0],
          xc[1], xc[2], fn, fs, energy);
  fflush(logfp);    // a killed run keeps every break written so far
}

/* ---------------------------------------------------------------------- */

void BondLmpdemCohFrict::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  double **f = atom->f;
  double **torque = atom->torque;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  tagint **bond_atom = atom->bond_atom;
  int *num_bond = atom->num_bond;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  double **hist = atom->darray[idx_hist];
  double **acc = atom->darray[idx_acc];

  // the setup force call of every run must not advance the incremental history
  const bool advance = !update->setupflag;
  const double dt = update->dt;

  for (double &c : cur) c = 0.0;
  int nremoved = 0;

  // slots of each bond in its atoms' arrays: found by tag search after each neighbour build
  // (atom indices change) or bond removal (slots move), reused otherwise
  if (!slot_cache_valid || slot_cache_stamp != neighbor->ncalls ||
      (int) slot_cache.size() != 2 * nbondlist) {
    slot_cache.resize(2 * nbondlist);
    for (int n = 0; n < nbondlist; n++) {
      int iA = bondlist[n][0], iB = bondlist[n][1];
      if (tag[iB] < tag[iA]) std::swap(iA, iB);
      slot_cache[2 * n] = (iA < nlocal) ? find_slot(bond_atom[iA], num_bond[iA], tag[iB]) : -1;
      slot_cache[2 * n + 1] = (iB < nlocal) ? find_slot(bond_atom[iB], num_bond[iB], tag[iA]) : -1;
    }
    slot_cache_stamp = neighbor->ncalls;
    slot_cache_valid = true;
  }

  for (int n = 0; n < nbondlist; n++) {
    const int type = bondlist[n][2];
    if (type <= 0) continue;
    int iA = bondlist[n][0], iB = bondlist[n][1];
    if (tag[iB] < tag[iA]) std::swap(iA, iB);

    int sA = slot_cache[2 * n], sB = slot_cache[2 * n + 1];
    if (!slot_cache_valid) {    // a bond was removed earlier in this loop: slots may have moved
      sA = (iA < nlocal) ? find_slot(bond_atom[iA], num_bond[iA], tag[iB]) : -1;
      sB = (iB < nlocal) ? find_slot(bond_atom[iB], num_bond[iB], tag[iA]) : -1;
    }
    if (sA < 0 && sB < 0) error->one(FLERR, "lmpdem/cohfrict: bond {}-{} has no history slot", tag[iA], tag[iB]);
    double *hA = (sA >= 0) ? hist[iA] + NH * sA : nullptr;
    double *hB = (sB >= 0) ? hist[iB] + NH * sB : nullptr;
    const double *h = hA ? hA : hB;

    double r0 = h[H_R0];
    double fs[3] = {h[H_FS], h[H_FS + 1], h[H_FS + 2]};
    double np[3] = {h[H_NPREV], h[H_NPREV + 1], h[H_NPREV + 2]};
    int state = static_cast<int>(h[H_STATE]);

    const double RA = radius[iA], RB = radius[iB];
    Geometry g;
    geometry(x[iA], x[iB], RA, RB, g);
    const double kn = normal_stiffness(Ec[type], RA, RB);
    const double ks = nuc[type] * kn;
    const double rmin = std::min(RA, RB);
    const double Ft = Tstr[type] * rmin * rmin;
    const double Fc = Cstr[type] * rmin * rmin;
    const double tm = tanmu[type];

    if (state == UNSET) {
      // reference state: the distance when the bond is first computed
      r0 = g.r;
      fs[0] = fs[1] = fs[2] = 0.0;
      np[0] = g.n[0];
      np[1] = g.n[1];
      np[2] = g.n[2];
      state = INTACT;
    } else if (advance) {
      advance_shear(g, v[iA], v[iB], omega[iA], omega[iB], ks, dt, fs, np);
    }

    double fn = kn * (r0 - g.r);
    const double fs_trial = std::sqrt(dot3(fs, fs));
    enum { NOBREAK, TENSION, SHEAR } event = NOBREAK;
    double released = 0.0, friction = 0.0;
    const double fn_trial = fn;
    bool remove = false;

    if (state == INTACT) {
      if (-fn >= Ft) {
        // tension break: the interaction ends, all stored energy is released
        event = TENSION;
        released = spring_energy(fn * fn, kn) + spring_energy(fs_trial * fs_trial, ks);
        remove = true;
      } else if (fs_trial > std::max(0.0, Fc + fn * tm)) {
        // shear break (YADE compares with max(0, F_c + F_n tan_mu)): becomes a sliding contact
        event = SHEAR;
        state = SLIDING;
      }
    }
    if (state == SLIDING && !remove) {
      // frictional contact with the same r0: no tension, Coulomb cap (also on the break step)
      if (fn < 0.0) {
        if (event == SHEAR) released += spring_energy(fn * fn, kn);
        fn = 0.0;
      }
      if (advance || event == SHEAR) {
        const double drop = cap_shear(fs, fn * tm, ks);
        if (event == SHEAR)
          released += drop;
        else
          friction += drop;
      }
      // the sliding contact ends once the particles no longer touch (nor are pressed)
      if (g.r >= std::max(r0, RA + RB)) {
        const double left = spring_energy(fn * fn, kn) + spring_energy(dot3(fs, fs), ks);
        if (event == SHEAR)
          released += left;
        else
          friction += left;
        remove = true;
      }
    }

    const bool mineA = iA < nlocal;    // tallies and log lines belong to the lower-tag atom
    if (event != NOBREAK && mineA) {
      const double xc[3] = {x[iA][0] + g.aA * g.n[0], x[iA][1] + g.aA * g.n[1],
                            x[iA][2] + g.aA * g.n[2]};
      log_break(tag[iA], tag[iB], event == TENSION ? "tension" : "shear", xc, fn_trial, fs_trial,
                released);
      if (event == TENSION) {
        acc[iA][A_ETENSION] += released;
        acc[iA][A_NTENSION] += 1.0;
      } else {
        acc[iA][A_ESHEAR] += released;
        acc[iA][A_NSHEAR] += 1.0;
      }
    }
    if (mineA && friction != 0.0) acc[iA][A_FRICTION] += friction;

    if (remove) {
      // no force on the removal step; the pair style takes the pair over at the next step
      bondlist[n][2] = 0;
      slot_cache_valid = false;    // slots of other bonds of these atoms move
      if (iA < nlocal) remove_bond(iA, tag[iB]);
      if (iB < nlocal) remove_bond(iB, tag[iA]);
      if (mineA) nremoved++;
      continue;
    }

    double *hs[2] = {hA, hB};
    for (double *hh : hs) {
      if (!hh) continue;
      hh[H_R0] = r0;
      hh[H_FS] = fs[0];
      hh[H_FS + 1] = fs[1];
      hh[H_FS + 2] = fs[2];
      hh[H_NPREV] = np[0];
      hh[H_NPREV + 1] = np[1];
      hh[H_NPREV + 2] = np[2];
      hh[H_STATE] = state;
    }

    double fB[3], tA[3], tB[3];
    contact_forces(g, fn, fs, fB, tA, tB);
    if (iA < nlocal) {
      for (int d = 0; d < 3; d++) {
        f[iA][d] -= fB[d];
        torque[iA][d] += tA[d];
      }
    }
    if (iB < nlocal) {
      for (int d = 0; d < 3; d++) {
        f[iB][d] += fB[d];
        torque[iB][d] += tB[d];
      }
    }

    if (mineA || evflag) {
      const double en = spring_energy(fn * fn, kn);
      const double es = spring_energy(dot3(fs, fs), ks);
      if (mineA) {
        cur[C_EN] += en;
        cur[C_ES] += es;
        cur[state == INTACT ? C_NINTACT : C_NSLIDING] += 1.0;
      }
      if (evflag)
        ev_tally_xyz(iA, iB, nlocal, 0, en + es, -fB[0], -fB[1], -fB[2], x[iA][0] - x[iB][0],
                     x[iA][1] - x[iB][1], x[iA][2] - x[iB][2]);
    }
  }

  // atom->nbonds is global: every rank subtracts the bonds removed anywhere
  if (comm->nprocs > 1) {
    int all = 0;
    MPI_Allreduce(&nremoved, &all, 1, MPI_INT, MPI_SUM, world);
    nremoved = all;
  }
  atom->nbonds -= nremoved;
}

/* ---------------------------------------------------------------------- */

void BondLmpdemCohFrict::tallies(double *out)
{
  double local[NTALLY], acc_sum[NACC] = {0.0, 0.0, 0.0, 0.0, 0.0};
  if (idx_acc >= 0) {
    double **acc = atom->darray[idx_acc];
    for (int i = 0; i < atom->nlocal; i++)
      for (int k = 0; k < NACC; k++) acc_sum[k] += acc[i][k];
  }
  local[0] = cur[C_EN];
  local[1] = cur[C_ES];
  local[2] = acc_sum[A_ETENSION] + acc_sum[A_ESHEAR];
  local[3] = acc_sum[A_FRICTION];
  local[4] = cur[C_NINTACT];
  local[5] = cur[C_NSLIDING];
  local[6] = acc_sum[A_NTENSION];
  local[7] = acc_sum[A_NSHEAR];
  local[8] = acc_sum[A_ETENSION];
  local[9] = acc_sum[A_ESHEAR];
  MPI_Allreduce(local, out, NTALLY, MPI_DOUBLE, MPI_SUM, world);
}

double BondLmpdemCohFrict::equilibrium_distance(int /*i*/)
{
  // used by Comm to check the ghost cutoff against bond lengths; estimate once per init
  if (r0_max_estimate == 0.0) {
    double rmax = 0.0;
    double **x = atom->x;
    for (int i = 0; i < atom->nlocal; i++)
      for (int m = 0; m < atom->num_bond[i]; m++) {
        double r = 0.0;
        if (idx_hist >= 0) r = atom->darray[idx_hist][i][NH * m + H_R0];
        if (r == 0.0) {
          const int j = atom->map(atom->bond_atom[i][m]);
          if (j < 0) continue;
          double d[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
          domain->minimum_image(FLERR, d[0], d[1], d[2]);
          r = std::sqrt(dot3(d, d));
        }
        rmax = std::max(rmax, r);
      }
    MPI_Allreduce(&rmax, &r0_max_estimate, 1, MPI_DOUBLE, MPI_MAX, world);
  }
  // Comm multiplies this by a 1.5 heuristic for newton_bond off: undo it (as BPM does)
  return r0_max_estimate / 1.5;
}

void BondLmpdemCohFrict::write_restart(FILE *fp)
{
  const int n = atom->nbondtypes;
  fwrite(&Ec[1], sizeof(double), n, fp);
  fwrite(&nuc[1], sizeof(double), n, fp);
  fwrite(&tanmu[1], sizeof(double), n, fp);
  fwrite(&Tstr[1], sizeof(double), n, fp);
  fwrite(&Cstr[1], sizeof(double), n, fp);
}

void BondLmpdemCohFrict::read_restart(FILE *fp)
{
  allocate();
  const int n = atom->nbondtypes;
  if (comm->me == 0) {
    utils::sfread(FLERR, &Ec[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &nuc[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &tanmu[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &Tstr[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &Cstr[1], sizeof(double), n, fp, nullptr, error);
  }
  MPI_Bcast(&Ec[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&nuc[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&tanmu[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&Tstr[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&Cstr[1], n, MPI_DOUBLE, 0, world);
  for (int i = 1; i <= n; i++) setflag[i] = 1;
}

void BondLmpdemCohFrict::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++)
    fprintf(fp, "%d %.17g %.17g %.17g %.17g %.17g\n", i, Ec[i], nuc[i], tanmu[i], Tstr[i],
            Cstr[i]);
}

// For compute bond/local: energy = stored elastic energy, fforce = F_n / r (LAMMPS' sign
// convention: force on i = fforce * (x_i - x_j)); svector = F_n, |F_s|, state, r0.
double BondLmpdemCohFrict::single(int type, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  for (int k = 0; k < 4; k++) svector[k] = 0.0;
  if (type <= 0 || idx_hist < 0) return 0.0;
  const int nlocal = atom->nlocal;
  int s = (i < nlocal) ? slot_of(i, atom->tag[j]) : -1;
  int owner = i;
  if (s < 0 && j < nlocal) {
    s = slot_of(j, atom->tag[i]);
    owner = j;
  }
  if (s < 0) return 0.0;
  const double *h = atom->darray[idx_hist][owner] + NH * s;
  const int state = static_cast<int>(h[H_STATE]);
  if (state == UNSET) return 0.0;
  const double r = std::sqrt(rsq);
  const double kn = normal_stiffness(Ec[type], atom->radius[i], atom->radius[j]);
  const double ks = nuc[type] * kn;
  double fn = kn * (h[H_R0] - r);
  if (state == SLIDING) fn = std::max(fn, 0.0);
  const double fs2 = h[H_FS] * h[H_FS] + h[H_FS + 1] * h[H_FS + 1] + h[H_FS + 2] * h[H_FS + 2];
  fforce = fn / r;
  svector[0] = fn;
  svector[1] = std::sqrt(fs2);
  svector[2] = state;
  svector[3] = h[H_R0];
  return spring_energy(fn * fn, kn) + spring_energy(fs2, ks);
}

double BondLmpdemCohFrict::memory_usage()
{
  return Bond::memory_usage() + 5.0 * (atom->nbondtypes + 1) * sizeof(double);
}

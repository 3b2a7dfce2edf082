#include "bond_lmpdem_cohfrict.h"

#include "bond_lmpdem_lanes.h"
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
#include <initializer_list>

using namespace LAMMPS_NS;
using namespace LMPDEM;

static const char *FIX_ID = "LMPDEM_BOND_HISTORY";
static const char *SYNC_ID = "LMPDEM_BOND_SYNC";
static const char *HIST_NAME = "lmpdem_bond_hist";
static const char *ACC_NAME = "lmpdem_bond_acc";

// slot of the bond to `partner` in atom i's bond arrays (internal linkage: inlined, no PLT call)
static inline int find_slot(const tagint *bond_atom, int nbond, tagint partner)
{
  for (int m = 0; m < nbond; m++)
    if (bond_atom[m] == partner) return m;
  return -1;
}

// The fix that calls sync_history() before atoms migrate and at the end of runs.  Created with
// the first bond_coeff (the bond_style's place in the input, where the box exists) or by
// read_restart, so that it precedes fixes defined later; init_style() makes sure it exists.
static void ensure_sync_fix(LAMMPS *lmp)
{
  if (!lmp->modify->get_fix_by_id(SYNC_ID))
    lmp->modify->add_fix(std::string(SYNC_ID) + " all lmpdem/bond/sync");
}

int BondLmpdemCohFrict::slot_of(int i, tagint partner) const
{
  return find_slot(atom->bond_atom[i], atom->num_bond[i], partner);
}

BondLmpdemCohFrict::BondLmpdemCohFrict(LAMMPS *_lmp) :
    Bond(_lmp), Ec(nullptr), nuc(nullptr), tanmu(nullptr), Tstr(nullptr), Cstr(nullptr),
    idx_hist(-1), idx_acc(-1), energy_step(-1), r0_max_estimate(0.0), logfp(nullptr), slot_cache_stamp(-1),
    slot_cache_valid(false), slots_moved(false), store(nullptr), store_cap(0), store_dirty(false),
    kernel(-1), tension_contact(true)
{
  partial_flag = 1;
  writedata = 1;
  single_extra = 6;
  svector = new double[single_extra];
  for (double &c : cur) c = 0.0;
}

BondLmpdemCohFrict::~BondLmpdemCohFrict()
{
  delete[] svector;
  if (logfp) fclose(logfp);
  free(store);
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

// keyword arg[iarg] takes `yes` (returns true) or `no` (returns false)
bool BondLmpdemCohFrict::two_way(int narg, char **arg, int iarg, const char *yes, const char *no)
{
  if (iarg + 2 > narg)
    error->all(FLERR, "bond_style lmpdem/cohfrict: {} needs {} or {}", arg[iarg], yes, no);
  if (strcmp(arg[iarg + 1], yes) == 0) return true;
  if (strcmp(arg[iarg + 1], no) == 0) return false;
  error->all(FLERR, "bond_style lmpdem/cohfrict: {} must be {} or {}", arg[iarg], yes, no);
  return false;
}

void BondLmpdemCohFrict::settings(int narg, char **arg)
{
  if (kernel < 0) kernel = choose_kernel("auto");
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
    } else if (strcmp(arg[iarg], "tension") == 0) {
      // contact (default): after a tension break a still-overlapping pair stays a cohesionless
      // contact measured from r0; end: the interaction ends at once (YADE's literal rule)
      tension_contact = two_way(narg, arg, iarg, "contact", "end");
      iarg += 2;
    } else if (strcmp(arg[iarg], "kernel") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "bond_style lmpdem/cohfrict: kernel needs a value");
      kernel = choose_kernel(arg[iarg + 1]);
      iarg += 2;
    } else
      error->all(FLERR, "Unknown bond_style lmpdem/cohfrict keyword {}", arg[iarg]);
  }
}

// auto (or lanes): the widest vector kernel this CPU runs; scalar: the reference path only;
// sse2, avx2: that width (all give identical results: tests/plugin/test_bond_lanes.py)
int BondLmpdemCohFrict::choose_kernel(const char *name)
{
  const bool avx2 = __builtin_cpu_supports("avx2");
  if (strcmp(name, "auto") == 0 || strcmp(name, "lanes") == 0) return avx2 ? K_AVX2 : K_SSE2;
  if (strcmp(name, "scalar") == 0) return K_SCALAR;
  if (strcmp(name, "sse2") == 0) return K_SSE2;
  if (strcmp(name, "avx2") == 0) {
    if (!avx2) error->all(FLERR, "bond_style lmpdem/cohfrict: this CPU has no AVX2");
    return K_AVX2;
  }
  error->all(FLERR, "bond_style lmpdem/cohfrict: kernel must be auto, scalar, sse2 or avx2");
  return K_SCALAR;
}

void BondLmpdemCohFrict::coeff(int narg, char **arg)
{
  if (narg != 6) error->all(FLERR, "bond_coeff for lmpdem/cohfrict needs: N E_c nu_c tan_mu T C");
  if (!allocated) allocate();
  ensure_sync_fix(lmp);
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

  // A fix that moves atoms in its pre_exchange() before the sync would carry stale history.
  ensure_sync_fix(lmp);
  for (Fix *f : modify->get_fix_list()) {
    if (strcmp(f->id, SYNC_ID) == 0) break;
    if (f->setmask() & (FixConst::PRE_EXCHANGE | FixConst::MIN_PRE_EXCHANGE))
      error->all(FLERR,
                 "fix {} ({}) acts before atoms migrate and is defined before bond_style "
                 "lmpdem/cohfrict's history sync (fix {}): define it after the first bond_coeff",
                 f->id, f->style, SYNC_ID);
  }
  sync_history();    // per-atom history current for what init reads (restart, data, r0 estimate)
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

// One bond, every case (first step, breaks, sliding, removal, setup calls, energy/virial
// tallies): the reference implementation of the law.  bond_lanes() evaluates the common case
// (intact bond, regular step, no break) of several bonds at once, bit-identically.
void BondLmpdemCohFrict::bond_scalar(Ctx &c, int n)
{
  double **x = c.x;
  const tagint *tag = c.tag;
  const int nlocal = c.nlocal;
  const int type = c.bondlist[n][2];
  if (type <= 0) return;
  const int iA = slot_cache[n].iA, iB = slot_cache[n].iB;
  double *h = c.store + NH * n;

  double r0 = h[H_R0];
  V3 fs = load3(h + H_FS);
  V3 np = load3(h + H_NPREV);
  int state = static_cast<int>(h[H_STATE]);

  const double RA = c.radius[iA], RB = c.radius[iB];
  Geometry g;
  geometry(x[iA], x[iB], RA, RB, g);
  const double kn = normal_stiffness(Ec[type], RA, RB);
  const double ks = nuc[type] * kn;
  const double tm = tanmu[type];

  V3 fprev = fs;    // shear force of the previous step, carried into the current frame
  if (state == UNSET) {
    // reference state: the distance when the bond is first computed
    r0 = g.r;
    fs = {0.0, 0.0, 0.0};
    fprev = fs;
    np = g.n;
    state = INTACT;
  } else if (c.advance) {
    advance_shear(g, c.v[iA], c.v[iB], c.omega[iA], c.omega[iB], ks, c.dt, fs, np, &fprev);
  }

  double fn = kn * (r0 - g.r);
  // normal force of the previous step: the centres moved by dt v in this step (v is the
  // half-step velocity at force time); released energies use it to stay consistent with the
  // integrator (released_energy in cohfrict_law.h)
  double fn_prev = fn;
  if (c.advance) {
    const double *vA = c.v[iA], *vB = c.v[iB];
    const V3 dp = {g.r * g.n.x - c.dt * (vB[0] - vA[0]), g.r * g.n.y - c.dt * (vB[1] - vA[1]),
                   g.r * g.n.z - c.dt * (vB[2] - vA[2])};
    fn_prev = kn * (r0 - std::sqrt(dot(dp, dp)));
  }
  double fs2 = dot(fs, fs);    // |F_s|^2, kept up to date below
  const double fs_trial = std::sqrt(fs2);
  enum { NOBREAK, TENSION, SHEAR } event = NOBREAK;
  double released = 0.0, friction = 0.0;
  const double fn_trial = fn;
  bool remove = false;

  if (state == INTACT) {
    const double rmin = std::min(RA, RB);
    const double Ft = Tstr[type] * rmin * rmin;
    const double Fc = Cstr[type] * rmin * rmin;
    if (-fn >= Ft) {
      // tension break: cohesion is lost and all stored energy is released
      event = TENSION;
      released = released_energy(fn * fn_prev, kn) + released_energy(dot(fs, fprev), ks);
      if (tension_contact) {
        // while the spheres still overlap the pair stays a contact measured from r0, with no
        // force now (r > r0): the pair style measures from R_A + R_B and would push the pair
        // apart with K_n (R_A + R_B - r) at once.  It ends as a sliding contact does.
        state = SLIDING;
        fs = {0.0, 0.0, 0.0};
        fprev = fs;
        fs2 = 0.0;
      } else {
        remove = true;
      }
    } else if (fs_trial > std::max(0.0, Fc + fn * tm)) {
      // shear break (YADE compares with max(0, F_c + F_n tan_mu)): becomes a sliding contact
      event = SHEAR;
      state = SLIDING;
    }
  }
  if (state == SLIDING && !remove) {
    // frictional contact with the same r0: no tension, Coulomb cap (also on the break step)
    if (fn < 0.0) {
      if (event == SHEAR) released += released_energy(fn * fn_prev, kn);
      fn = 0.0;
    }
    if (c.advance || event == SHEAR) {
      const double cap = fn * tm;
      const bool capped = !(fs2 <= cap * cap);    // cap_shear's own test
      const double drop = cap_shear(fs, fs2, cap, ks, fprev);
      if (capped) fs2 = dot(fs, fs);
      if (event == SHEAR)
        released += drop;
      else
        friction += drop;
    }
    // the sliding contact ends once the particles no longer touch (nor are pressed); its forces
    // of this step are never applied
    if (g.r >= std::max(r0, RA + RB)) {
      const double left = released_energy(fn * std::max(fn_prev, 0.0), kn) +
          released_energy(dot(fs, fprev), ks);
      if (event != NOBREAK)
        released += left;
      else
        friction += left;
      remove = true;
    }
  }

  const bool mineA = iA < nlocal;    // tallies and log lines belong to the lower-tag atom
  if (event != NOBREAK || friction != 0.0) {
    double **acc = c.acc;
    if (event != NOBREAK && mineA) {
      const double xc[3] = {x[iA][0] + g.aA * g.n.x, x[iA][1] + g.aA * g.n.y,
                            x[iA][2] + g.aA * g.n.z};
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
  }

  if (remove) {
    // no force on the removal step; the pair style takes the pair over at the next step
    c.bondlist[n][2] = 0;
    slots_moved = true;    // slots of other bonds of these atoms move
    if (iA < nlocal) remove_bond(iA, tag[iB]);
    if (iB < nlocal) remove_bond(iB, tag[iA]);
    if (mineA) c.nremoved++;
    return;
  }

  h[H_R0] = r0;
  store3(h + H_FS, fs);
  store3(h + H_NPREV, np);
  h[H_STATE] = state;

  V3 fB, tA, tB;
  contact_forces(g, fn, fs, fB, tA, tB);
  if (iA < nlocal) {
    double *fa = c.f[iA], *ta = c.torque[iA];
    fa[0] -= fB.x;
    fa[1] -= fB.y;
    fa[2] -= fB.z;
    ta[0] += tA.x;
    ta[1] += tA.y;
    ta[2] += tA.z;
  }
  if (iB < nlocal) {
    double *fb = c.f[iB], *tb = c.torque[iB];
    fb[0] += fB.x;
    fb[1] += fB.y;
    fb[2] += fB.z;
    tb[0] += tB.x;
    tb[1] += tB.y;
    tb[2] += tB.z;
  }

  if (mineA) {
    if (state == INTACT)
      c.nintact += 1.0;
    else
      c.nsliding += 1.0;
  }
  if ((mineA && c.energy) || evflag) {
    const double en = spring_energy(fn * fn, kn);
    const double es = spring_energy(fs2, ks);
    if (mineA && c.energy) {
      c.en += en;
      c.es += es;
    }
    if (evflag)
      ev_tally_xyz(iA, iB, nlocal, 0, en + es, -fB.x, -fB.y, -fB.z, x[iA][0] - x[iB][0],
                   x[iA][1] - x[iB][1], x[iA][2] - x[iB][2]);
  }
}

void BondLmpdemCohFrict::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  Ctx c;
  c.x = atom->x;
  c.v = atom->v;
  c.omega = atom->omega;
  c.f = atom->f;
  c.torque = atom->torque;
  c.acc = atom->darray[idx_acc];
  c.radius = atom->radius;
  c.tag = atom->tag;
  c.bondlist = neighbor->bondlist;
  c.nlocal = atom->nlocal;
  // the setup force call of every run must not advance the incremental history
  c.advance = !update->setupflag;
  c.dt = update->dt;
  c.energy = energy_wanted(lmp, eflag_global);
  c.en = c.es = c.nintact = c.nsliding = 0.0;
  c.nremoved = 0;
  const int nbondlist = neighbor->nbondlist;

  if (!slot_cache_valid || slot_cache_stamp != neighbor->ncalls ||
      (int) slot_cache.size() != nbondlist)
    load_history(nbondlist);
  store_dirty = true;

  c.store = store;
  c.slots = slot_cache.data();
  int n = 0;
  if (c.advance && !evflag) {
    // regular step: the vector kernel of the chosen width
    if (kernel == K_AVX2)
      n = run_lanes_avx2(c, n, nbondlist);
    else if (kernel == K_SSE2)
      n = run_lanes<v2d>(c, n, nbondlist);
  }
  for (; n < nbondlist; n++) bond_scalar(c, n);

  if (c.energy) {
    cur[C_EN] = c.en;
    cur[C_ES] = c.es;
    energy_step = update->ntimestep;
  }
  cur[C_NINTACT] = c.nintact;
  cur[C_NSLIDING] = c.nsliding;

  // atom->nbonds is global: every rank subtracts the bonds removed anywhere
  int nremoved = c.nremoved;
  if (comm->nprocs > 1) {
    int all = 0;
    MPI_Allreduce(&nremoved, &all, 1, MPI_INT, MPI_SUM, world);
    nremoved = all;
  }
  atom->nbonds -= nremoved;
}

/* ---------------------------------------------------------------------- */

// After a neighbour build (atom indices change): each bond's slots in its atoms' arrays, by tag
// search, with A (the lower tag) first, and its history from the per-atom array into the store.
void BondLmpdemCohFrict::load_history(int nbondlist)
{
  const tagint *tag = atom->tag;
  tagint **bond_atom = atom->bond_atom;
  const int *num_bond = atom->num_bond;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  double **hist = atom->darray[idx_hist];
  if (nbondlist > store_cap) {
    free(store);
    store_cap = std::max(nbondlist, store_cap + store_cap / 2);
    // rows of NH = 8 doubles on cache-line boundaries
    store = static_cast<double *>(aligned_alloc(64, sizeof(double) * NH * (size_t) store_cap));
    if (!store) error->one(FLERR, "lmpdem/cohfrict: cannot allocate the history of {} bonds", store_cap);
  }
  slot_cache.resize(nbondlist);
  for (int n = 0; n < nbondlist; n++) {
    int iA = bondlist[n][0], iB = bondlist[n][1];
    if (tag[iB] < tag[iA]) std::swap(iA, iB);
    BondSlots &bs = slot_cache[n];
    bs.iA = iA;
    bs.iB = iB;
    bs.sA = (iA < nlocal) ? find_slot(bond_atom[iA], num_bond[iA], tag[iB]) : -1;
    bs.sB = (iB < nlocal) ? find_slot(bond_atom[iB], num_bond[iB], tag[iA]) : -1;
    double *h = store + NH * n;
    if (bondlist[n][2] <= 0) {
      memset(h, 0, sizeof(double) * NH);
      continue;
    }
    if (bs.sA < 0 && bs.sB < 0)
      error->one(FLERR, "lmpdem/cohfrict: bond {}-{} has no history slot", tag[iA], tag[iB]);
    memcpy(h, bs.sA >= 0 ? hist[iA] + NH * bs.sA : hist[iB] + NH * bs.sB, sizeof(double) * NH);
  }
  slot_cache_stamp = neighbor->ncalls;
  slot_cache_valid = true;
  slots_moved = false;
  store_dirty = false;
}

void BondLmpdemCohFrict::sync_history()
{
  if (!store_dirty || idx_hist < 0) return;
  // the store is indexed by the bond list it was loaded for: a newer list has other indices
  if (slot_cache_stamp != neighbor->ncalls)
    error->one(FLERR, "lmpdem/cohfrict: the bond list was rebuilt before the bond history was "
               "written back (atoms moved without fix {}'s pre_exchange)", SYNC_ID);
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  int **bondlist = neighbor->bondlist;
  double **hist = atom->darray[idx_hist];
  const int nbond = std::min((int) slot_cache.size(), neighbor->nbondlist);
  for (int n = 0; n < nbond; n++) {
    if (bondlist[n][2] <= 0) continue;    // removed: its slots are gone
    const BondSlots &bs = slot_cache[n];
    int sA = bs.sA, sB = bs.sB;
    if (slots_moved) {
      sA = (bs.iA < nlocal) ? slot_of(bs.iA, tag[bs.iB]) : -1;
      sB = (bs.iB < nlocal) ? slot_of(bs.iB, tag[bs.iA]) : -1;
    }
    const double *h = store + NH * n;
    if (sA >= 0) memcpy(hist[bs.iA] + NH * sA, h, sizeof(double) * NH);
    if (sB >= 0) memcpy(hist[bs.iB] + NH * sB, h, sizeof(double) * NH);
  }
  store_dirty = false;
}

/* ---------------------------------------------------------------------- */

void BondLmpdemCohFrict::tallies(double *out)
{
  check_energy_step(lmp, energy_step, "bond");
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

void BondLmpdemCohFrict::write_restart_settings(FILE *fp)
{
  const int flag = tension_contact ? 1 : 0;
  fwrite(&flag, sizeof(int), 1, fp);
}

void BondLmpdemCohFrict::read_restart_settings(FILE *fp)
{
  int flag = 1;
  if (comm->me == 0) utils::sfread(FLERR, &flag, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&flag, 1, MPI_INT, 0, world);
  tension_contact = flag != 0;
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
  ensure_sync_fix(lmp);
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
// convention: force on i = fforce * (x_i - x_j)); svector = F_n, |F_s|, state, r0, id_i, id_j.
double BondLmpdemCohFrict::single(int type, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  for (int k = 0; k < single_extra; k++) svector[k] = 0.0;
  if (type <= 0 || idx_hist < 0) return 0.0;
  sync_history();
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
  svector[4] = static_cast<double>(atom->tag[i]);
  svector[5] = static_cast<double>(atom->tag[j]);
  return spring_energy(fn * fn, kn) + spring_energy(fs2, ks);
}

double BondLmpdemCohFrict::memory_usage()
{
  return Bond::memory_usage() + 5.0 * (atom->nbondtypes + 1) * sizeof(double) +
      (double) store_cap * NH * sizeof(double) + (double) slot_cache.capacity() * sizeof(BondSlots);
}

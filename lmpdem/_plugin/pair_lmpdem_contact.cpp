#include "pair_lmpdem_contact.h"

#include "cohfrict_law.h"
#include "lmpdem_util.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace LMPDEM;

static inline void add3(double *a, const V3 &b)
{
  a[0] += b.x;
  a[1] += b.y;
  a[2] += b.z;
}

static inline void sub3(double *a, const V3 &b)
{
  a[0] -= b.x;
  a[1] -= b.y;
  a[2] -= b.z;
}

static const char *FIX_ID = "LMPDEM_CONTACT_HISTORY";
static const char *HIST_NAME = "lmpdem_contact_hist";
static const char *ACC_NAME = "lmpdem_contact_acc";

PairLmpdemContact::PairLmpdemContact(LAMMPS *_lmp) :
    Pair(_lmp), Ec(nullptr), nuc(nullptr), tanmu(nullptr), maxrad(nullptr), maxslots(24),
    idx_hist(-1), idx_acc(-1), energy_step(-1), ncount_stamp(-1), cand_stamp(-1), cand_epoch(-1),
    bpm_special(-1), cand_bonds(0)
{
  single_enable = 0;
  restartinfo = 1;
  writedata = 1;
  finitecutflag = 1;
  // forces go to owned atoms only (newton off); f.r over ghosts would be wrong across
  // periodic images, so the virial is tallied pair by pair
  no_virial_fdotr_compute = 1;
  for (double &c : cur) c = 0.0;
}

PairLmpdemContact::~PairLmpdemContact()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(Ec);
    memory->destroy(nuc);
    memory->destroy(tanmu);
    delete[] maxrad;
  }
}

void PairLmpdemContact::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(Ec, n, n, "pair:Ec");
  memory->create(nuc, n, n, "pair:nuc");
  memory->create(tanmu, n, n, "pair:tanmu");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  maxrad = new double[n];
  for (int i = 0; i < n; i++) maxrad[i] = 0.0;
}

void PairLmpdemContact::settings(int narg, char **arg)
{
  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "slots") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "pair_style lmpdem/contact: slots needs a value");
      maxslots = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (maxslots < 1) error->all(FLERR, "pair_style lmpdem/contact: slots must be >= 1");
      iarg += 2;
    } else
      error->all(FLERR, "Unknown pair_style lmpdem/contact keyword {}", arg[iarg]);
  }
}

void PairLmpdemContact::coeff(int narg, char **arg)
{
  if (narg != 5) error->all(FLERR, "pair_coeff for lmpdem/contact needs: I J E_c nu_c tan_mu");
  if (!allocated) allocate();
  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double e = utils::numeric(FLERR, arg[2], false, lmp);
  const double nu = utils::numeric(FLERR, arg[3], false, lmp);
  const double tm = utils::numeric(FLERR, arg[4], false, lmp);
  if (e <= 0.0 || nu < 0.0 || tm < 0.0)
    error->all(FLERR, "pair_coeff lmpdem/contact: need E_c > 0, nu_c >= 0, tan_mu >= 0");
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++) {
      Ec[i][j] = e;
      nuc[i][j] = nu;
      tanmu[i][j] = tm;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients");
}

void PairLmpdemContact::init_style()
{
  if (!atom->radius_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair_style lmpdem/contact requires atom attributes radius, omega, torque");
  if (!comm->ghost_velocity) error->all(FLERR, "pair_style lmpdem/contact requires comm_modify vel yes");
  // Half size-based list without newton (whatever newton_pair says): every owned atom keeps
  // its own copy of each contact's history, so nothing has to be communicated, and both owners
  // of a contact across ranks compute it identically (in the lower-tag-first orientation).
  // No force goes to ghost atoms, so with newton_pair on LAMMPS sends zeros back each step.
  neighbor->add_request(this, NeighConst::REQ_SIZE | NeighConst::REQ_NEWTON_OFF);

  // largest radius per type sets the type-pair cutoff (size lists then prune by R_i + R_j)
  const int n = atom->ntypes + 1;
  std::vector<double> local(n, 0.0);
  for (int i = 0; i < atom->nlocal; i++)
    local[atom->type[i]] = std::max(local[atom->type[i]], atom->radius[i]);
  MPI_Allreduce(local.data(), maxrad, n, MPI_DOUBLE, MPI_MAX, world);

  const std::string names[2] = {HIST_NAME, ACC_NAME};
  const int ncols[2] = {1 + NS * maxslots, 1};
  int idx[2];
  bool fresh;
  ensure_property_fix(lmp, FIX_ID, names, ncols, 2, idx, fresh);
  idx_hist = idx[0];
  idx_acc = idx[1];
  ncount_stamp = -1;
  cand_stamp = -1;
  // BPM creates its fix update/special/bonds in its own init_style, after this one: looked up
  // at the first force evaluation
  bpm_special = -1;
}

// Bonds of the local atoms (BPM removes a broken bond from num_bond at once, and the special
// bits of its pair from the neighbour lists only at the next pre_force); 0 without BPM's fix.
bigint PairLmpdemContact::bpm_bonds() const
{
  if (bpm_special <= 0 || !atom->num_bond) return 0;
  bigint n = 0;
  const int *num_bond = atom->num_bond;
  for (int i = 0; i < atom->nlocal; i++) n += num_bond[i];
  return n;
}

void PairLmpdemContact::build_candidates()
{
  const double *special_lj = force->special_lj;
  const int inum = list->inum;
  cand_off.resize(inum + 1);
  cand.clear();
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    cand_off[ii] = (int) cand.size();
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj];
      if (special_lj[sbmask(j)] == 0.0) continue;    // bonded: the bond style owns the pair
      cand.push_back(j & NEIGHMASK);
    }
  }
  cand_off[inum] = (int) cand.size();
  cand_stamp = neighbor->ncalls;
  cand_epoch = special_epoch();
  cand_bonds = bpm_bonds();
}

double PairLmpdemContact::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    if (setflag[j][i] == 0)
      error->all(FLERR, "pair_style lmpdem/contact: pair_coeff {} {} is not set (no mixing)", i, j);
    Ec[i][j] = Ec[j][i];
    nuc[i][j] = nuc[j][i];
    tanmu[i][j] = tanmu[j][i];
  }
  Ec[j][i] = Ec[i][j];
  nuc[j][i] = nuc[i][j];
  tanmu[j][i] = tanmu[i][j];
  return maxrad[i] + maxrad[j];
}

/* ---------------------------------------------------------------------- */

void PairLmpdemContact::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  double **f = atom->f;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  double **hist = atom->darray[idx_hist];
  double **acc = atom->darray[idx_acc];

  const bool advance = !update->setupflag;
  const bool energy = energy_wanted(lmp, eflag_global);
  const double dt = update->dt;
  double cur_en = 0.0, cur_es = 0.0, cur_n = 0.0;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  if (bpm_special < 0)
    bpm_special = modify->get_fix_by_style("^UPDATE_SPECIAL_BONDS$").empty() ? 0 : 1;
  if (cand_stamp != neighbor->ncalls || cand_epoch != special_epoch() ||
      (int) cand_off.size() != inum + 1 || (bpm_special && bpm_bonds() != cand_bonds))
    build_candidates();

  // Number of history slots in use per local atom, mirrored from column 0 of the (large,
  // 8 + 56 * slots bytes per atom) history array so that atoms without contacts never touch
  // their history row.  Local atoms are renumbered only when neighbour lists are rebuilt
  // (sorting, migration, setup, restart), so the mirror is refreshed after every build.
  const int nlocal = atom->nlocal;
  if (ncount_stamp != neighbor->ncalls || (int) ncount.size() < nlocal) {
    ncount.resize(atom->nmax > nlocal ? atom->nmax : nlocal);
    for (int i = 0; i < nlocal; i++) ncount[i] = static_cast<int>(hist[i][0]);
    ncount_stamp = neighbor->ncalls;
  }
  int *ncnt = ncount.data();
  // which slots this call saw touching (per local atom), to erase the others afterwards
  if ((int) nseen.size() < nlocal) {
    nseen.resize(ncount.size());
    seen.resize(ncount.size() * (size_t) maxslots);
  }
  int *nsn = nseen.data();
  for (int i = 0; i < nlocal; i++) {
    nsn[i] = 0;
    if (ncnt[i]) memset(&seen[(size_t) i * maxslots], 0, ncnt[i]);
  }

  // Half list without newton: a pair of two owned atoms is listed once, a pair with a ghost on
  // each rank that owns one of them.  One evaluation serves both atoms' copies of the history
  // and both forces where both are owned here; with a ghost, only the owned side.
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = cand.data() + cand_off[ii];
    const int jnum = cand_off[ii + 1] - cand_off[ii];
    const double *xi = x[i];
    const double radi = radius[i];
    const tagint tagi = tag[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj];
      const double dx = x[j][0] - xi[0], dy = x[j][1] - xi[1], dz = x[j][2] - xi[2];
      const double radsum = radi + radius[j];
      if (dx * dx + dy * dy + dz * dz >= radsum * radsum) continue;

      const bool j_owned = j < nlocal;
      const bool i_is_A = tagi < tag[j];
      const int iA = i_is_A ? i : j, iB = i_is_A ? j : i;
      Geometry g;
      geometry(x[iA], x[iB], radius[iA], radius[iB], g);

      bool fresh, fresh_j;    // both copies hold the same history: i's is read
      double *hi = contact_slot(i, tag[j], hist[i], fresh);
      double *hj = j_owned ? contact_slot(j, tagi, hist[j], fresh_j) : nullptr;
      V3 fs, np;
      if (fresh) {
        fs = {0.0, 0.0, 0.0};
        np = g.n;
      } else {
        fs = load3(hi + S_FS);
        np = load3(hi + S_NPREV);
      }

      const int ti = type[iA], tjj = type[iB];
      const double kn = normal_stiffness(Ec[ti][tjj], radius[iA], radius[iB]);
      const double ks = nuc[ti][tjj] * kn;
      double drop = 0.0;
      const double fn = kn * g.delta;
      if (advance) {
        V3 fprev;
        advance_shear(g, v[iA], v[iB], omega[iA], omega[iB], ks, dt, fs, np, &fprev);
        drop = cap_shear(fs, fn * tanmu[ti][tjj], ks, fprev);
      }
      store3(hi + S_FS, fs);
      store3(hi + S_NPREV, np);
      if (hj) {
        store3(hj + S_FS, fs);
        store3(hj + S_NPREV, np);
      }

      V3 fB, tA, tB;
      contact_forces(g, fn, fs, fB, tA, tB);
      const V3 fi = i_is_A ? V3{-fB.x, -fB.y, -fB.z} : fB;
      const V3 &ti_ = i_is_A ? tA : tB;
      add3(f[i], fi);
      add3(torque[i], ti_);
      if (j_owned) {
        sub3(f[j], fi);
        add3(torque[j], i_is_A ? tB : tA);
      }

      // each contact is tallied once: here if its lower-tag atom is owned here
      const bool tally = j_owned || i_is_A;
      if (tally) {
        cur_n += 1.0;
        if (drop != 0.0) acc[iA][0] += drop;
      }
      if ((tally && energy) || evflag) {
        const double en = spring_energy(fn * fn, kn);
        const double es = spring_energy(dot(fs, fs), ks);
        if (tally && energy) {
          cur_en += en;
          cur_es += es;
        }
        if (evflag) ev_tally_xyz(i, j, nlocal, 0, en + es, 0.0, fi.x, fi.y, fi.z, -dx, -dy, -dz);
      }
    }
  }

  // contacts not seen in this call have opened (or their partner is gone): erase them
  for (int i = 0; i < nlocal; i++) {
    const int nc = ncnt[i];
    if (nsn[i] == nc) continue;    // all slots in use were seen (the common case)
    double *h = hist[i];
    const char *sk = &seen[(size_t) i * maxslots];
    int keep = 0;
    for (int k = 0; k < nc; k++) {
      if (!sk[k]) continue;
      if (k != keep) memcpy(h + 1 + NS * keep, h + 1 + NS * k, sizeof(double) * NS);
      keep++;
    }
    for (int k = keep; k < nc; k++) memset(h + 1 + NS * k, 0, sizeof(double) * NS);
    h[0] = ncnt[i] = keep;
  }
  if (energy) {
    cur[0] = cur_en;
    cur[1] = cur_es;
    energy_step = update->ntimestep;
  }
  cur[2] = cur_n;
}

// The history slot of local atom i for its contact with `partner`, marked as seen; a new
// slot holding the partner's tag (fresh = true) when the contact is new.  (A periodic image of
// the same partner shares the slot.)
double *PairLmpdemContact::contact_slot(int i, tagint partner, double *h, bool &fresh)
{
  const double tj = static_cast<double>(partner);
  const int nc = ncount[i];
  int s = 0;
  while (s < nc && h[1 + NS * s + S_TAG] != tj) s++;
  fresh = s == nc;
  if (fresh) {
    if (nc == maxslots)
      error->one(FLERR,
                 "pair lmpdem/contact: atom {} has more than {} contacts; raise "
                 "'pair_style lmpdem/contact slots N'",
                 atom->tag[i], maxslots);
    h[0] = ncount[i] = nc + 1;
    h[1 + NS * s + S_TAG] = tj;
  }
  char &mark = seen[(size_t) i * maxslots + s];
  if (!mark) {
    mark = 1;
    nseen[i]++;
  }
  return h + 1 + NS * s;
}

// One row per contact touching at the last force evaluation, each contact once (on the rank
// owning its lower-tag atom): id_A, id_B, F_n, |F_s| (rows == nullptr: count only).
int PairLmpdemContact::contact_rows(double **rows)
{
  if (idx_hist < 0) return 0;
  double **hist = atom->darray[idx_hist];
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  int n = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    const double *h = hist[i];
    const int nc = static_cast<int>(h[0]);
    for (int k = 0; k < nc; k++) {
      const double *hs = h + 1 + NS * k;
      const auto tj = static_cast<tagint>(hs[S_TAG]);
      if (tag[i] > tj) continue;
      int j = atom->map(tj);
      if (j < 0)
        error->one(FLERR, "compute lmpdem/contact/local: partner {} of atom {} is not present", tj,
                   tag[i]);
      j = domain->closest_image(i, j);
      if (rows) {
        Geometry g;
        geometry(x[i], x[j], radius[i], radius[j], g);
        const double kn = normal_stiffness(Ec[type[i]][type[j]], radius[i], radius[j]);
        const V3 fs = load3(hs + S_FS);
        rows[n][0] = static_cast<double>(tag[i]);
        rows[n][1] = static_cast<double>(tj);
        rows[n][2] = kn * g.delta;
        rows[n][3] = std::sqrt(dot(fs, fs));
      }
      n++;
    }
  }
  return n;
}

void PairLmpdemContact::tallies(double *out)
{
  check_energy_step(lmp, energy_step, "contact");
  double local[NTALLY] = {cur[0], cur[1], 0.0, cur[2]};
  if (idx_acc >= 0) {
    double **acc = atom->darray[idx_acc];
    for (int i = 0; i < atom->nlocal; i++) local[2] += acc[i][0];
  }
  MPI_Allreduce(local, out, NTALLY, MPI_DOUBLE, MPI_SUM, world);
}

/* ---------------------------------------------------------------------- */

void PairLmpdemContact::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&Ec[i][j], sizeof(double), 1, fp);
        fwrite(&nuc[i][j], sizeof(double), 1, fp);
        fwrite(&tanmu[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairLmpdemContact::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &Ec[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &nuc[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &tanmu[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&Ec[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&nuc[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&tanmu[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

void PairLmpdemContact::write_restart_settings(FILE *fp)
{
  fwrite(&maxslots, sizeof(int), 1, fp);
}

void PairLmpdemContact::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) utils::sfread(FLERR, &maxslots, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&maxslots, 1, MPI_INT, 0, world);
}

void PairLmpdemContact::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    fprintf(fp, "%d %.17g %.17g %.17g\n", i, Ec[i][i], nuc[i][i], tanmu[i][i]);
}

void PairLmpdemContact::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      fprintf(fp, "%d %d %.17g %.17g %.17g\n", i, j, Ec[i][j], nuc[i][j], tanmu[i][j]);
}

double PairLmpdemContact::memory_usage()
{
  return Pair::memory_usage() + (double) seen.capacity() +
         (double) sizeof(int) *
             (ncount.capacity() + nseen.capacity() + cand.capacity() + cand_off.capacity());
}

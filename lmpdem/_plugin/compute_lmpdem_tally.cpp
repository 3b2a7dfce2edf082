#include "compute_lmpdem_tally.h"

#include "bond_lmpdem_cohfrict.h"
#include "pair_lmpdem_contact.h"

#include "error.h"
#include "memory.h"
#include "force.h"
#include "update.h"

using namespace LAMMPS_NS;

// The tallies are sums over all bonds/contacts (the group argument is accepted for the usual
// compute syntax but not used): both styles count each interaction once, on the rank that
// owns its lower-tag atom, and the values are summed over ranks here.

ComputeLmpdemBond::ComputeLmpdemBond(LAMMPS *_lmp, int narg, char **arg) : Compute(_lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "Illegal compute lmpdem/bond command: compute ID group lmpdem/bond");
  vector_flag = 1;
  size_vector = BondLmpdemCohFrict::NTALLY;
  // an energy compute: steps on which it is read request energy from the force evaluation
  // (Integrate::ev_set), the only steps on which the styles tally their elastic energies
  peflag = 1;
  timeflag = 1;
  extvector = 1;
  vector = new double[size_vector];
  for (int k = 0; k < size_vector; k++) vector[k] = 0.0;
}

ComputeLmpdemBond::~ComputeLmpdemBond()
{
  delete[] vector;
}

void ComputeLmpdemBond::init()
{
  if (!force->bond_match("lmpdem/cohfrict"))
    error->all(FLERR, "compute lmpdem/bond requires bond_style lmpdem/cohfrict");
}

void ComputeLmpdemBond::compute_vector()
{
  invoked_vector = update->ntimestep;
  auto *bond = dynamic_cast<BondLmpdemCohFrict *>(force->bond_match("lmpdem/cohfrict"));
  if (!bond) error->all(FLERR, "compute lmpdem/bond requires bond_style lmpdem/cohfrict");
  bond->tallies(vector);
}

static PairLmpdemContact *contact_pair(Error *error, Force *force, const char *who)
{
  auto *pair = dynamic_cast<PairLmpdemContact *>(force->pair_match("lmpdem/contact", 1));
  if (!pair) error->all(FLERR, "compute {} requires pair_style lmpdem/contact", who);
  return pair;
}

ComputeLmpdemContact::ComputeLmpdemContact(LAMMPS *_lmp, int narg, char **arg) :
    Compute(_lmp, narg, arg)
{
  if (narg != 3)
    error->all(FLERR, "Illegal compute lmpdem/contact command: compute ID group lmpdem/contact");
  vector_flag = 1;
  size_vector = PairLmpdemContact::NTALLY;
  peflag = 1;    // as compute lmpdem/bond
  timeflag = 1;
  extvector = 1;
  vector = new double[size_vector];
  for (int k = 0; k < size_vector; k++) vector[k] = 0.0;
}

ComputeLmpdemContact::~ComputeLmpdemContact()
{
  delete[] vector;
}

void ComputeLmpdemContact::init()
{
  contact_pair(error, force, "lmpdem/contact");
}

void ComputeLmpdemContact::compute_vector()
{
  invoked_vector = update->ntimestep;
  contact_pair(error, force, "lmpdem/contact")->tallies(vector);
}

ComputeLmpdemContactLocal::ComputeLmpdemContactLocal(LAMMPS *_lmp, int narg, char **arg) :
    Compute(_lmp, narg, arg), nmax(0), rows(nullptr)
{
  if (narg != 3)
    error->all(FLERR, "Illegal compute lmpdem/contact/local command: compute ID group "
                      "lmpdem/contact/local");
  local_flag = 1;
  size_local_cols = 4;
}

ComputeLmpdemContactLocal::~ComputeLmpdemContactLocal()
{
  memory->destroy(rows);
}

void ComputeLmpdemContactLocal::init()
{
  contact_pair(error, force, "lmpdem/contact/local");
}

void ComputeLmpdemContactLocal::compute_local()
{
  invoked_local = update->ntimestep;
  PairLmpdemContact *pair = contact_pair(error, force, "lmpdem/contact/local");
  const int n = pair->contact_rows(nullptr);
  if (n > nmax) {
    nmax = n;
    memory->destroy(rows);
    memory->create(rows, nmax, size_local_cols, "lmpdem/contact/local:rows");
  }
  pair->contact_rows(rows);
  size_local_rows = n;
  array_local = rows;
}

double ComputeLmpdemContactLocal::memory_usage()
{
  return static_cast<double>(nmax) * size_local_cols * sizeof(double);
}

#include "fix_lmpdem_bondsync.h"

#include "bond_lmpdem_cohfrict.h"

#include "error.h"
#include "force.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixLmpdemBondSync::FixLmpdemBondSync(LAMMPS *_lmp, int narg, char **arg) : Fix(_lmp, narg, arg)
{
  if (narg != 3) error->all(FLERR, "fix lmpdem/bond/sync takes no arguments");
}

int FixLmpdemBondSync::setmask()
{
  return PRE_EXCHANGE | MIN_PRE_EXCHANGE | POST_RUN;
}

// the current bond style, if it is lmpdem/cohfrict (it may have been replaced since)
void FixLmpdemBondSync::sync()
{
  if (auto *bond = dynamic_cast<BondLmpdemCohFrict *>(force->bond)) bond->sync_history();
}

void FixLmpdemBondSync::pre_exchange()
{
  sync();
}

void FixLmpdemBondSync::min_pre_exchange()
{
  sync();
}

void FixLmpdemBondSync::post_run()
{
  sync();
}

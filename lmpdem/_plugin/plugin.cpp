// Registration of lmpdem's LAMMPS styles (loaded with `plugin load lmpdemplugin.so`).
#include "lmpdem_plugin.h"

#include "error.h"
#include "lammps.h"

using namespace LAMMPS_NS;

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto *lammps = static_cast<LAMMPS *>(lmp);
  // Nothing in LAMMPS checks a plugin's ABI: refuse to run against another build than ours.
  if (lammps->num_ver != LMPDEM_LAMMPS_NUM_VER)
    lammps->error->all(FLERR, "lmpdem plugin was built for LAMMPS {} (wheel {}) but runs in LAMMPS {}",
                       LMPDEM_LAMMPS_NUM_VER, LMPDEM_LAMMPS_WHEEL, lammps->num_ver);
  (void) handle;
  (void) regfunc;
}

// Registration of lmpdem's LAMMPS styles (loaded with `plugin load lmpdemplugin.so`).
#include "lmpdem_plugin.h"

#include "bond_lmpdem_cohfrict.h"
#include "compute_lmpdem_tally.h"
#include "fix_lmpdem_energy.h"
#include "fix_lmpdem_adaptive.h"
#include "fix_lmpdem_bondsync.h"
#include "fix_lmpdem_move.h"
#include "fix_lmpdem_nve.h"
#include "fix_lmpdem_peaks.h"
#include "fix_lmpdem_peakstop.h"
#include "fix_lmpdem_platen.h"
#include "pair_lmpdem_contact.h"

#include "error.h"
#include "lammps.h"

#include <cstdio>

using namespace LAMMPS_NS;

namespace {
void *bond_cohfrict(void *lmp) { return new BondLmpdemCohFrict(static_cast<LAMMPS *>(lmp)); }
void *pair_contact(void *lmp) { return new PairLmpdemContact(static_cast<LAMMPS *>(lmp)); }
template <class T> void *make2(void *lmp, int argc, char **argv)
{
  return new T(static_cast<LAMMPS *>(lmp), argc, argv);
}

struct Style {
  const char *kind, *name, *info;
  lammpsplugin_factory1 *v1;
  lammpsplugin_factory2 *v2;
};

const Style STYLES[] = {
    {"bond", "lmpdem/cohfrict", "cohesive-frictional bond (Nitka & Tejchman, YADE CohFrictMat)",
     &bond_cohfrict, nullptr},
    {"pair", "lmpdem/contact", "linear contact with rotated incremental shear spring", &pair_contact,
     nullptr},
    {"compute", "lmpdem/bond", "energy tallies of bond_style lmpdem/cohfrict", nullptr,
     &make2<ComputeLmpdemBond>},
    {"compute", "lmpdem/contact", "energy tallies of pair_style lmpdem/contact", nullptr,
     &make2<ComputeLmpdemContact>},
    {"compute", "lmpdem/contact/local", "contact list with forces of pair_style lmpdem/contact",
     nullptr, &make2<ComputeLmpdemContactLocal>},
    {"fix", "lmpdem/nve/sphere", "velocity Verlet of spheres without the orientation", nullptr,
     &make2<FixLmpdemNVESphere>},
    {"fix", "lmpdem/damping", "Cundall's local damping and its dissipation", nullptr,
     &make2<FixLmpdemDampingTally>},
    {"fix", "lmpdem/damping/tally", "dissipation of fix damping/cundall", nullptr,
     &make2<FixLmpdemDampingTally>},
    {"fix", "lmpdem/work", "external work of a driven group", nullptr, &make2<FixLmpdemWork>},
    {"fix", "lmpdem/platen", "flat moving platen (smooth or frictional) with its work and energy", nullptr,
     &make2<FixLmpdemPlaten>},
    {"fix", "lmpdem/peakstop", "stop rule: a variable below a fraction of its peak", nullptr,
     &make2<FixLmpdemPeakStop>},
    {"fix", "lmpdem/peaks", "largest and first peak of a variable at every step", nullptr,
     &make2<FixLmpdemPeaks>},
    {"fix", "lmpdem/adaptive", "plate speed that follows a quasi-static indicator", nullptr,
     &make2<FixLmpdemAdaptive>},
    {"fix", "lmpdem/bond/sync", "writes lmpdem/cohfrict's working bond history to the atoms",
     nullptr, &make2<FixLmpdemBondSync>},
    {"fix", "lmpdem/move", "axial velocity from a fix's scalar, lateral motion free", nullptr,
     &make2<FixLmpdemMove>},
};
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto *lammps = static_cast<LAMMPS *>(lmp);
  // Nothing in LAMMPS checks a plugin's ABI: refuse to run against another build than ours.
  if (lammps->num_ver != LMPDEM_LAMMPS_NUM_VER)
    lammps->error->all(FLERR, "lmpdem plugin was built for LAMMPS {} (wheel {}) but runs in LAMMPS {}",
                       LMPDEM_LAMMPS_NUM_VER, LMPDEM_LAMMPS_WHEEL, lammps->num_ver);

  // LAMMPS keeps a copy of the record (with its pointers) in a process-wide list: point it at
  // storage of this library rather than at the LAMMPS instance, which may be destroyed first.
  static char version[64];
  snprintf(version, sizeof(version), "%s", lammps->version);

  auto reg = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  for (const Style &st : STYLES) {
    lammpsplugin_t plugin;
    plugin.version = version;    // the running version (checked above): no mismatch warning
    plugin.style = st.kind;
    plugin.name = st.name;
    plugin.info = st.info;
    plugin.author = "lmpdem";
    if (st.v1)
      plugin.creator.v1 = st.v1;
    else
      plugin.creator.v2 = st.v2;
    plugin.handle = handle;
    (*reg)(&plugin, lmp);
  }
}

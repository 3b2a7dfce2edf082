// The vector kernel of bond_style lmpdem/cohfrict with 4 bonds per 256-bit register, compiled
// for AVX2 (`#pragma GCC target`; the rest of the plugin stays baseline x86-64) and called only
// when the CPU has it (BondLmpdemCohFrict::choose_kernel).  No FMA: a fused multiply-add
// rounds once where the scalar law rounds twice (setup.py also passes -ffp-contract=off).
// Every header that is not the law's comes before the pragma, so that no inline function
// shared with other translation units is compiled for AVX2.
#include "bond_lmpdem_cohfrict.h"

#include <cmath>
#include <utility>

#pragma GCC target("avx2")
#define LMPDEM_AVX2
#include "bond_lmpdem_lanes.h"

using namespace LAMMPS_NS;

int BondLmpdemCohFrict::run_lanes_avx2(Ctx &c, int n, int nbondlist)
{
  return run_lanes<v4d>(c, n, nbondlist);
}

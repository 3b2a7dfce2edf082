// Helpers shared by lmpdem's styles: per-atom storage owned by a fix property/atom, and the
// bookkeeping that turns a bonded pair into an ordinary (pair-style) neighbour.
#ifndef LMPDEM_UTIL_H
#define LMPDEM_UTIL_H

#include "lmptype.h"

#include <cstdio>
#include <string>

namespace LAMMPS_NS {
class LAMMPS;
class Fix;
}    // namespace LAMMPS_NS

namespace LMPDEM {

// Find or create `fix <fix_id> all property/atom d2_<name> <ncol> ... writedata no` holding
// per-atom double arrays (so they migrate with atoms, survive sorting and go into restart
// files).  `arrays` is a list of (name, ncol).  Returns the fix; `fresh` is true when the data
// were neither restored from a restart file nor kept from an earlier instance of the style
// (then they are zeroed here).  The fix is deliberately NOT deleted with the style: a
// re-issued bond_style/pair_style command keeps the history of the previous one.
LAMMPS_NS::Fix *ensure_property_fix(LAMMPS_NS::LAMMPS *lmp, const std::string &fix_id,
                                    const std::string *names, const int *ncols, int narrays,
                                    int *indices, bool &fresh);

// Remove tag `partner` from the 1-2 special list of local atom i (1-3/1-4 counts follow).
void remove_special(LAMMPS_NS::LAMMPS *lmp, int i, LAMMPS_NS::tagint partner);

// Clear the special-bond bits of the entries for `partner` in local atom i's lists of every
// perpetual pairwise neighbour list, so the pair style sees the pair as unbonded at once.
void clear_neighbor_special(LAMMPS_NS::LAMMPS *lmp, int i, LAMMPS_NS::tagint partner);

// Changes whenever clear_neighbor_special() has run (in this process): a copy of a neighbour
// list without its bonded entries is stale once it changed.
long special_epoch();

// Whether a force evaluation tallies the current elastic energies of its interactions: when
// LAMMPS asks for energy on this step (eflag_global: a thermo, fix ave/time, variable or dump
// request of compute lmpdem/bond or lmpdem/contact, which are energy computes), in the setup
// call of a run, and on the last step of a run (what is read between runs, from Python).
// Other steps skip two divisions per interaction; where tallied, the sums are unchanged.
bool energy_wanted(LAMMPS_NS::LAMMPS *lmp, int eflag_global);

// Stop with an error when energies are read on a step that did not tally them (`step`: the
// last step that did, -1 before the first force evaluation: then the zeros stand).
void check_energy_step(LAMMPS_NS::LAMMPS *lmp, LAMMPS_NS::bigint step, const char *what);

// The equal-style variable `ivar` of a fix that reads it every `nevery` steps, as fix halt
// does: wrapped in clearstep/addstep_compute, so that the computes it reads (energy tallies
// included) are current on those steps and on no others.  `arm_variable_every` in the fix's
// init() requests the first such step.
void arm_variable_every(LAMMPS_NS::LAMMPS *lmp, int nevery);
double variable_every(LAMMPS_NS::LAMMPS *lmp, int ivar, int nevery);

// A fix's global restart record: n doubles, written by rank 0 (the values must be the same on
// every rank or already summed), in the size + values layout Modify::write_restart expects.
void write_restart_values(LAMMPS_NS::LAMMPS *lmp, FILE *fp, const double *values, int n);

}    // namespace LMPDEM

#endif

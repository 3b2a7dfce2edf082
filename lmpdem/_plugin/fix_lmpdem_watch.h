// Base of lmpdem's fixes that act every N steps on an equal-style variable:
//   fix ID group STYLE N v_name ARGS... [tallies yes|no]
// It parses N and v_name, checks at init that the variable exists and is equal-style, and
// evaluates it as fix halt does (LMPDEM::variable_every), so that the computes it reads are
// current on those steps and on no others.  `tallies no` (for a variable of fix values only)
// evaluates it plainly: the wrapping asks every energy compute for its step, which at N = 1
// tallied the bond energies on every step (Bond time x 2.3 on the 2D prism).  A variable that
// reads an energy tally anyway stops with LAMMPS' (or lmpdem's) 'not tallied' error.
// Subclasses parse ARGS and act in end_of_step(); their state is their global scalar and
// their restart record.
#ifndef LMPDEM_FIX_WATCH_H
#define LMPDEM_FIX_WATCH_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixLmpdemWatch : public Fix {
 public:
  // narg_expected: the full argument count; usage: what follows "N v_name" in the error text
  FixLmpdemWatch(class LAMMPS *, int narg, char **arg, int narg_expected, const char *usage);
  int setmask() override;
  void init() override;

 protected:
  double watched();    // the variable's value on a step of this fix

 private:
  std::string varname;
  int ivar;
  bool tallies = true;    // wrap the evaluation so that energy computes are current
};

}    // namespace LAMMPS_NS

#endif

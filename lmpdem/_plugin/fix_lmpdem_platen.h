// A flat, frictionless, moving platen (the smooth steel plate of a lab test):
//   fix ID group lmpdem/platen x|y|z lower|upper POSITION VELOCITY Ec_1 ... Ec_ntypes
// Each grain of the group whose surface crosses the plane is pushed back with the contact law's
// normal stiffness against a flat (R_B -> infinity): K_n = 2 E_c(type) R.  Overlaps are measured
// from the grain's overlap when the fix first sets up (a ground face: the specimen starts
// stress-free); no glue, no shear.  Global vector: work done on the grains (J), force on the
// platen along the axis (N), velocity (m/s), displacement (m), stored elastic energy (J),
// touching grains.  The scalar is the work.
#ifndef LMPDEM_FIX_PLATEN_H
#define LMPDEM_FIX_PLATEN_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixLmpdemPlaten : public Fix {
 public:
  FixLmpdemPlaten(class LAMMPS *, int, char **);
  ~FixLmpdemPlaten() override;
  void post_constructor() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  int dim;
  double side;                 // +1: lower platen (pushes towards +axis), -1: upper
  double pos0, vel;            // plane position at definition (m), velocity (m/s)
  std::vector<double> ec;      // E_c per atom type (index 1..ntypes)
  std::string ref_name;        // per-atom overlap at the first setup
  int idx_ref;
  bool refset;
  double work, disp;           // cumulative work (J) and displacement (m); same on all ranks
  double fprev, fnow;          // force on the platen at the previous and this step (N)
  double energy_local;         // this rank's stored elastic energy (J)
  double touching_local;
  void apply();
};

}    // namespace LAMMPS_NS

#endif

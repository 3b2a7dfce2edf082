// A flat, moving platen (the steel plate of a lab test), frictionless or with Coulomb friction:
//   fix ID group lmpdem/platen x|y|z lower|upper POSITION VELOCITY Ec_1 ... Ec_ntypes
//       [friction MU nu_1 ... nu_ntypes] [servo SIGMA v_AREA GAIN VMAX]
// Each grain of the group whose surface crosses the plane is pushed back with the contact law's
// normal stiffness against a flat (R_B -> infinity): K_n = 2 E_c(type) R.  Overlaps are measured
// from the grain's overlap when the fix first sets up (a ground face: the specimen starts
// stress-free); no glue.  With `friction`, a tangential spring K_s = nu(type) K_n per touching
// grain (the contact law's, cohfrict_law.h: the platen is body A, at rest across the axis and
// without spin), capped at MU F_n; its force is per-atom history (migrates, goes into restart
// files) and vanishes when the grain leaves the platen.  Global vector: work done on the grains
// (J), force on the platen along the axis (N), velocity (m/s), displacement (m), normal elastic
// energy (J), touching grains, tangential elastic energy (J), frictional dissipation (J),
// force of the grains on the platen along x, y, z (N; 0 along the axis), the servo's target force
// in the sign of the force (N; 0 without servo), the time integral of the force (N s: its mean
// over an interval is the difference over the time).  The scalar is the work.
// With `servo` (or `fix_modify ID servo SIGMA v_AREA GAIN VMAX`) the platen's velocity follows
// the force error, as YADE's TriaxialStressController moves its walls: each step it moves with
// the grains touching it (their K_n-weighted mean velocity) and by GAIN (P - SIGMA A) / K, P the
// grains' push on it, A the equal-style variable AREA, K the summed K_n of the grains touching
// it, that correction at most VMAX dt (VMAX towards the grains while none touches and the push
// is short).  `fix_modify ID velocity V` goes back to a constant velocity.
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
  int modify_param(int, char **) override;
  void restart(char *) override;

 protected:
  int dim;
  double side;                 // +1: lower platen (pushes towards +axis), -1: upper
  double pos0, vel;            // plane position at definition (m), velocity (m/s)
  std::vector<double> ec;      // E_c per atom type (index 1..ntypes)
  double mu;                   // friction coefficient (0: frictionless, no shear history)
  std::vector<double> nu;      // K_s / K_n per atom type (with friction)
  std::string ref_name;        // per-atom overlap at the first setup
  std::string shear_name;      // per-atom tangential force (with friction)
  int idx_ref, idx_shear;
  bool refset;
  double work, disp;           // cumulative work (J) and displacement (m); same on all ranks
  double fprev, fnow;          // force on the platen at the previous and this step (N)
  double slip;                 // cumulative frictional dissipation (J); same on all ranks
  double lateral[3];           // tangential force of the grains on the platen (N)
  double energy_local;         // this rank's stored normal elastic energy (J)
  double shear_energy_local;   // this rank's stored tangential elastic energy (J)
  double touching_local;
  bool servo;                  // the velocity follows the force error (servo_velocity)
  double sigma, gain, vmax;    // target stress (Pa), gain (per step, of error / K), speed cap (m/s)
  std::string area_name;       // equal-style variable: the platen's current area (m^2)
  int ivar;
  double ktouch;               // summed K_n of the touching grains at the last step (N/m)
  double vtouch;               // their K_n-weighted mean velocity along the axis (m/s)
  double target;               // SIGMA A at the last step (N)
  double impulse;              // time integral of the force on the platen (N s; trapezoid)
  int servo_args(int narg, char **arg);
  double servo_velocity();
  void apply(bool advance);
  double shear(int i, double kn, double fn, double delta, bool advance, double *lat);
};

}    // namespace LAMMPS_NS

#endif

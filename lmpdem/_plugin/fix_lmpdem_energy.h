// Energy-tally fixes (pure observers, they never change forces or velocities):
//   fix ID group lmpdem/damping/tally gamma_lin gamma_ang [disc] [driven x|y|z]
//   fix ID group lmpdem/work x|y|z
#ifndef LMPDEM_FIX_ENERGY_H
#define LMPDEM_FIX_ENERGY_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLmpdemDampingTally : public Fix {
 public:
  FixLmpdemDampingTally(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double gamma_lin, gamma_ang, inertia;
  int driven;           // force component not tallied (prescribed motion), -1: none
  double dlin, dang;    // this rank's share of the cumulative dissipation (J)
};

class FixLmpdemWork : public Fix {
 public:
  FixLmpdemWork(class LAMMPS *, int, char **);
  ~FixLmpdemWork() override;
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
  double work, disp;      // cumulative work (J) and displacement (m); identical on all ranks
  double fprev, fnow, vnow;
  void measure(double &force, double &vel);
};

}    // namespace LAMMPS_NS

#endif

// Energy-tally fixes:
//   fix ID group lmpdem/damping gamma_lin gamma_ang [disc] [driven x|y|z]
//     Cundall's local damping (as fix damping/cundall) and its dissipation, in one pass
//   fix ID group lmpdem/damping/tally gamma_lin gamma_ang [disc] [driven x|y|z]
//     the dissipation of a fix damping/cundall defined just before it (observer)
//   fix ID group lmpdem/work x|y|z (observer)
#ifndef LMPDEM_FIX_ENERGY_H
#define LMPDEM_FIX_ENERGY_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLmpdemDampingTally : public Fix {
 public:
  FixLmpdemDampingTally(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  bool apply;    // style lmpdem/damping: damp the forces too
  double gamma_lin, gamma_ang, inertia;
  int driven;           // force component not tallied (prescribed motion), -1: none
  double dlin, dang;    // this rank's share of the cumulative dissipation (J)
  double dyade;         // ... as YADE books it, driven components included (J)
  template <bool DAMP, bool TALLY> void pass();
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

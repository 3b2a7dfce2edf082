// fix ID group lmpdem/nve/sphere [disc]: velocity Verlet of finite-size spheres (translation and
// spin) without the orientation update of nve/bpm/sphere (the paper's law has no bending or
// twisting moment, so nothing reads the orientation).  See docs/plugin.md.
#ifndef LMPDEM_FIX_NVE_H
#define LMPDEM_FIX_NVE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLmpdemNVESphere : public Fix {
 public:
  FixLmpdemNVESphere(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;

 protected:
  double dtv, dtf;    // time step and half-kick factor dt/2 (units si: ftm2v = 1)
  double inertia;     // moment of inertia prefactor: 0.4 (sphere) or 0.5 (disc)
  template <bool DRIFT> void update_atoms();
};

}    // namespace LAMMPS_NS

#endif

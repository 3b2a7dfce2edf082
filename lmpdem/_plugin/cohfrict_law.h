// The cohesive-frictional contact law shared by bond_style lmpdem/cohfrict and
// pair_style lmpdem/contact: contact geometry, the incremental rotated tangential spring
// (YADE ScGeom semantics), the Coulomb cap and the application of forces and torques.
//
// Conventions (both styles): A is the atom with the LOWER tag, B the other one, so that the
// two ranks that compute a bond/contact across a sub-domain boundary do bit-identical
// arithmetic.  n points from A to B.  F_n > 0 is compression (pushes B away from A).
// fs is the tangential force acting ON B (the force on A is -fs), always orthogonal to n.
#ifndef LMPDEM_COHFRICT_LAW_H
#define LMPDEM_COHFRICT_LAW_H

#include <cmath>

namespace LMPDEM {

static inline double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cross3(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

struct Geometry {
  double n[3];     // unit normal A -> B
  double r;        // centre distance
  double delta;    // geometric overlap R_A + R_B - r (negative when apart)
  double aA, aB;   // lever arms centre -> contact point (mid-overlap)
};

static inline void geometry(const double *xA, const double *xB, double RA, double RB, Geometry &g)
{
  const double d[3] = {xB[0] - xA[0], xB[1] - xA[1], xB[2] - xA[2]};
  g.r = std::sqrt(dot3(d, d));
  const double rinv = 1.0 / g.r;
  g.n[0] = d[0] * rinv;
  g.n[1] = d[1] * rinv;
  g.n[2] = d[2] * rinv;
  g.delta = RA + RB - g.r;
  // Contact point in the middle of the overlap (or of the gap): a_A + a_B = r exactly, so a
  // rigid-body rotation of the pair produces no tangential increment.
  g.aA = RA - 0.5 * g.delta;
  g.aB = RB - 0.5 * g.delta;
}

// Carry the stored shear force into the current contact frame, then add -ks * du_s.
//  1. rotation that takes the previous normal onto the current one (exact Rodrigues form of
//     YADE's  F -= F x (n_prev x n));
//  2. twist about n by dt * (w_A + w_B)/2 . n (YADE's twist_axis);
//  3. increment from the relative velocity of the two contact points (lever arms aA, aB, the
//     same ones used to apply the torque, so the tangential spring is energy consistent).
// Velocities are LAMMPS' half-step values, so v*dt is exactly the displacement of the step.
static inline void advance_shear(const Geometry &g, const double *vA, const double *vB, const double *wA,
                          const double *wB, double ks, double dt, double *fs, double *nprev)
{
  const double *n = g.n;
  // 1. normal-change rotation (c = cos, k = n_prev x n, |k| = sin)
  double k[3];
  cross3(nprev, n, k);
  const double c = dot3(nprev, n);
  if (c > -0.999999) {
    double kxf[3];
    cross3(k, fs, kxf);
    const double kf = dot3(k, fs) / (1.0 + c);
    for (int d = 0; d < 3; d++) fs[d] = c * fs[d] + kxf[d] + kf * k[d];
  }
  // 2. twist by the mean spin about the normal
  const double phi = 0.5 * dt * (dot3(wA, n) + dot3(wB, n));
  if (phi != 0.0) {
    double nxf[3];
    cross3(n, fs, nxf);
    // per-step angles are tiny: the series are exact to double precision below 1e-3 rad
    double cp, sp;
    if (std::fabs(phi) < 1e-3) {
      const double p2 = phi * phi;
      cp = 1.0 - 0.5 * p2 * (1.0 - p2 / 12.0);
      sp = phi * (1.0 - p2 / 6.0 * (1.0 - p2 / 20.0));
    } else {
      cp = std::cos(phi);
      sp = std::sin(phi);
    }
    for (int d = 0; d < 3; d++) fs[d] = cp * fs[d] + sp * nxf[d];
  }
  // keep fs in the tangent plane (round-off of the rotations)
  double fn_part = dot3(fs, n);
  for (int d = 0; d < 3; d++) fs[d] -= fn_part * n[d];

  // 3. relative velocity of B's contact point w.r.t. A's:  v_B - v_A - (aA w_A + aB w_B) x n
  if (ks != 0.0) {
    const double w[3] = {g.aA * wA[0] + g.aB * wB[0], g.aA * wA[1] + g.aB * wB[1],
                         g.aA * wA[2] + g.aB * wB[2]};
    double wxn[3];
    cross3(w, n, wxn);
    double vr[3] = {vB[0] - vA[0] - wxn[0], vB[1] - vA[1] - wxn[1], vB[2] - vA[2] - wxn[2]};
    const double vn = dot3(vr, n);
    for (int d = 0; d < 3; d++) fs[d] -= ks * dt * (vr[d] - vn * n[d]);
  }
  nprev[0] = n[0];
  nprev[1] = n[1];
  nprev[2] = n[2];
}

// Scale fs down to |fs| <= cap (cap >= 0).  Returns the exact drop of stored shear energy
// (|F_trial|^2 - |F_cap|^2) / (2 ks): the frictional (or break) dissipation of this step.
static inline double cap_shear(double *fs, double cap, double ks)
{
  const double f2 = dot3(fs, fs);
  if (f2 <= cap * cap) return 0.0;
  const double fmag = std::sqrt(f2);
  const double s = cap / fmag;
  fs[0] *= s;
  fs[1] *= s;
  fs[2] *= s;
  return ks > 0.0 ? 0.5 * (f2 - cap * cap) / ks : 0.0;
}

// Force on B (force on A = -fB) and torques on A and B for a force acting at the contact
// point x_A + aA n = x_B - aB n.  Only fs produces a torque: tA = -aA n x fs, tB = -aB n x fs.
static inline void contact_forces(const Geometry &g, double fn, const double *fs, double *fB, double *tA,
                           double *tB)
{
  for (int d = 0; d < 3; d++) fB[d] = fn * g.n[d] + fs[d];
  double nxf[3];
  cross3(g.n, fs, nxf);
  for (int d = 0; d < 3; d++) {
    tA[d] = -g.aA * nxf[d];
    tB[d] = -g.aB * nxf[d];
  }
}

// Contact stiffness of the paper, eq. (3): K_n = E_c 2 R_A R_B / (R_A + R_B).
static inline double normal_stiffness(double Ec, double RA, double RB)
{
  return Ec * 2.0 * RA * RB / (RA + RB);
}

static inline double spring_energy(double f2, double k)
{
  return k > 0.0 ? 0.5 * f2 / k : 0.0;
}

}    // namespace LMPDEM

#endif

// The vector kernel of bond_style lmpdem/cohfrict (bond_lanes<T>) and what it shares with the
// scalar path (Ctx).  Included by bond_lmpdem_cohfrict.cpp (2 lanes, SSE2) and by
// bond_lanes_avx2.cpp (4 lanes), which includes it after its `#pragma GCC target`, so that the
// law of cohfrict_law.h is compiled for AVX2 there.
#ifndef LMPDEM_BOND_LANES_H
#define LMPDEM_BOND_LANES_H

#include "bond_lmpdem_cohfrict.h"
#include "cohfrict_law.h"

namespace LAMMPS_NS {

using namespace LMPDEM;

// What one force evaluation shares between the per-bond routines.
struct BondLmpdemCohFrict::Ctx {
  double **x, **v, **omega, **f, **torque, **acc;
  double *store;    // the working store: bondlist entry n at store + NH n
  const double *radius;
  const tagint *tag;
  int **bondlist;
  const BondSlots *slots;    // slot_cache, one entry per bondlist entry
  int nlocal;
  bool advance;
  bool energy;    // tally the current elastic energies (en, es) in this evaluation
  double dt;
  // current-state tallies of this evaluation (stored in cur[] at the end)
  double en, es, nintact, nsliding;
  int nremoved;
};

// Bonds n .. n+N-1 (N = lanes of T) in one vector evaluation of the law.  Used in regular
// steps without energy/virial tallies; a bond that is not intact is left to bond_scalar(), and
// so is a bond that breaks in this step (their vector results are dropped; nothing was written).
// Results are committed in bond order, so forces and tallies are summed in the same order as
// by bond_scalar() alone.
template <class T> void BondLmpdemCohFrict::bond_lanes(Ctx &c, int n)
{
  using L = Lanes<T>;
  using G = Gather<T>;
  constexpr int N = L::N;
  const BondSlots *bs = c.slots + n;
  int type[N], iA[N], iB[N];
  double *h[N];
  bool intact[N];
  int nintact = 0;
#pragma GCC unroll 4
  for (int l = 0; l < N; l++) {
    type[l] = c.bondlist[n + l][2];
    iA[l] = bs[l].iA;
    iB[l] = bs[l].iB;
    h[l] = c.store + NH * (n + l);
    intact[l] = type[l] > 0 && h[l][H_STATE] == (double) INTACT;
    nintact += intact[l];
  }
  if (nintact == 0) {
    for (int l = 0; l < N; l++) bond_scalar(c, n + l);
    return;
  }
  // lanes of other bonds (sliding, removed) compute values that are not used: their type may
  // be 0, so parameters are read at index 1
#pragma GCC unroll 4
  for (int l = 0; l < N; l++)
    if (!intact[l]) type[l] = 1;

  const V3T<T> xA = gather3_row<T>(c.x, iA), xB = gather3_row<T>(c.x, iB);
  const T RA = G::vec(c.radius, iA), RB = G::vec(c.radius, iB);
  GeometryT<T> g;
  geometry<T>({xB.x - xA.x, xB.y - xA.y, xB.z - xA.z}, RA, RB, g);
  const T kn = normal_stiffness<T>(G::vec(Ec, type), RA, RB);
  const T ks = G::vec(nuc, type) * kn;
  const T tm = G::vec(tanmu, type);
  const T r0 = G::ptr(h, H_R0);
  V3T<T> fs = gather3_ptr<T>(h, H_FS);
  V3T<T> np = gather3_ptr<T>(h, H_NPREV);
  advance_shear<T>(g, gather3_row<T>(c.v, iA), gather3_row<T>(c.v, iB),
                   gather3_row<T>(c.omega, iA), gather3_row<T>(c.omega, iB), ks, c.dt, fs, np);
  const T fn = kn * (r0 - g.r);
  const T fs2 = dot(fs, fs);
  const T fs_trial = L::sqrt(fs2);
  const T rmin = L::sel(RB < RA, RB, RA);    // std::min(RA, RB)
  const T Ft = G::vec(Tstr, type) * rmin * rmin;
  const T Fc = G::vec(Cstr, type) * rmin * rmin;
  const T smax = Fc + fn * tm;
  const auto brk = (-fn >= Ft) | (fs_trial > L::sel(0.0 < smax, smax, T{}));
  V3T<T> fB, tA, tB;
  contact_forces<T>(g, fn, fs, fB, tA, tB);
  T en{}, es{};
  if (c.energy) {
    en = spring_energy<T>(fn * fn, kn);
    es = spring_energy<T>(fs2, ks);
  }

  const int nlocal = c.nlocal;
#pragma GCC unroll 4
  for (int l = 0; l < N; l++) {
    // not intact, or a break: the reference path
    if (!intact[l] || L::lane(brk, l)) {
      bond_scalar(c, n + l);
      continue;
    }
    // r0 and the state (intact) are unchanged
    double *hh = h[l];
    hh[H_FS] = L::get(fs.x, l);
    hh[H_FS + 1] = L::get(fs.y, l);
    hh[H_FS + 2] = L::get(fs.z, l);
    hh[H_NPREV] = L::get(np.x, l);
    hh[H_NPREV + 1] = L::get(np.y, l);
    hh[H_NPREV + 2] = L::get(np.z, l);
    const double bx = L::get(fB.x, l), by = L::get(fB.y, l), bz = L::get(fB.z, l);
    if (iA[l] < nlocal) {
      double *fa = c.f[iA[l]], *ta = c.torque[iA[l]];
      fa[0] -= bx;
      fa[1] -= by;
      fa[2] -= bz;
      ta[0] += L::get(tA.x, l);
      ta[1] += L::get(tA.y, l);
      ta[2] += L::get(tA.z, l);
      if (c.energy) {
        c.en += L::get(en, l);
        c.es += L::get(es, l);
      }
      c.nintact += 1.0;
    }
    if (iB[l] < nlocal) {
      double *fb = c.f[iB[l]], *tb = c.torque[iB[l]];
      fb[0] += bx;
      fb[1] += by;
      fb[2] += bz;
      tb[0] += L::get(tB.x, l);
      tb[1] += L::get(tB.y, l);
      tb[2] += L::get(tB.z, l);
    }
  }
}


// Bonds from n on in vector evaluations of Lanes<T>::N bonds; returns the first bond not done.
template <class T> int BondLmpdemCohFrict::run_lanes(Ctx &c, int n, int nbondlist)
{
  constexpr int NL = Lanes<T>::N;
  while (n + NL <= nbondlist) {
    bond_lanes<T>(c, n);
    n += NL;
  }
  return n;
}

}    // namespace LAMMPS_NS

#endif

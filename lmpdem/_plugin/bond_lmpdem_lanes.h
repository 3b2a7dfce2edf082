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
// steps without virial tallies, for intact and sliding bonds; a bond that breaks or ends in this
// step is left to bond_scalar(), and so is a removed one (their vector results are dropped;
// nothing was written).  Results are committed in bond order, so forces and tallies are summed
// in the same order as by bond_scalar() alone.
template <class T> void BondLmpdemCohFrict::bond_lanes(Ctx &c, int n)
{
  using L = Lanes<T>;
  using G = Gather<T>;
  constexpr int N = L::N;
  const BondSlots *bs = c.slots + n;
  int type[N], iA[N], iB[N];
  double *h[N];
  bool intact[N], sliding[N];
  int nintact = 0, nsliding = 0;
  T slide_lanes{};
#pragma GCC unroll 4
  for (int l = 0; l < N; l++) {
    type[l] = c.bondlist[n + l][2];
    iA[l] = bs[l].iA;
    iB[l] = bs[l].iB;
    h[l] = c.store + NH * (n + l);
    const double state = type[l] > 0 ? h[l][H_STATE] : (double) UNSET;
    intact[l] = state == (double) INTACT;
    sliding[l] = state == (double) SLIDING;
    nintact += intact[l];
    nsliding += sliding[l];
    L::set(slide_lanes, l, sliding[l] ? 1.0 : 0.0);
  }
  if (nintact + nsliding == 0) {
    for (int l = 0; l < N; l++) bond_scalar(c, n + l);
    return;
  }
  // lanes of other bonds (first step, removed) compute values that are not used: their type may
  // be 0, so parameters are read at index 1
#pragma GCC unroll 4
  for (int l = 0; l < N; l++)
    if (!intact[l] && !sliding[l]) type[l] = 1;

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
  V3T<T> fprev;
  advance_shear<T>(g, gather3_row<T>(c.v, iA), gather3_row<T>(c.v, iB),
                   gather3_row<T>(c.omega, iA), gather3_row<T>(c.omega, iB), ks, c.dt, fs, np,
                   nsliding ? &fprev : nullptr);
  T fn = kn * (r0 - g.r);
  T fs2 = dot(fs, fs);
  const T fs_trial = L::sqrt(fs2);
  const T rmin = L::sel(RB < RA, RB, RA);    // std::min(RA, RB)
  const T Ft = G::vec(Tstr, type) * rmin * rmin;
  const T Fc = G::vec(Cstr, type) * rmin * rmin;
  const T smax = Fc + fn * tm;
  const auto brk = (-fn >= Ft) | (fs_trial > L::sel(0.0 < smax, smax, T{}));
  // sliding bonds: no tension, Coulomb cap (cap_shear's operations), ended once apart
  T drop{};
  auto ends = g.r != g.r;    // all false
  if (nsliding) {
    const auto slide = slide_lanes != 0.0;
    const T fn_s = L::sel(fn < 0.0, T{}, fn);
    const T cap = fn_s * tm;
    const auto capped = !(fs2 <= cap * cap);
    const T s = cap / L::sqrt(fs2);
    const V3T<T> fs_c = {fs.x * s, fs.y * s, fs.z * s};
    const V3T<T> d = {fs.x - fs_c.x, fs.y - fs_c.y, fs.z - fs_c.z};
    const V3T<T> m = {fprev.x + fs_c.x, fprev.y + fs_c.y, fprev.z + fs_c.z};
    const auto cut = slide & capped;
    drop = L::sel(cut & (ks > 0.0), 0.5 * dot(d, m) / ks, T{});
    const T rsum = RA + RB;
    ends = g.r >= L::sel(r0 < rsum, rsum, r0);    // std::max(r0, RA + RB)
    fn = L::sel(slide, fn_s, fn);
    fs = sel3<T>(cut, fs_c, fs);
    fs2 = L::sel(cut, dot(fs_c, fs_c), fs2);
  }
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
    // first step, removed, a break or a sliding bond that ends: the reference path
    if (intact[l] ? L::lane(brk, l) : !sliding[l] || L::lane(ends, l)) {
      bond_scalar(c, n + l);
      continue;
    }
    // r0 and the state are unchanged
    double *hh = h[l];
    hh[H_FS] = L::get(fs.x, l);
    hh[H_FS + 1] = L::get(fs.y, l);
    hh[H_FS + 2] = L::get(fs.z, l);
    hh[H_NPREV] = L::get(np.x, l);
    hh[H_NPREV + 1] = L::get(np.y, l);
    hh[H_NPREV + 2] = L::get(np.z, l);
    const double bx = L::get(fB.x, l), by = L::get(fB.y, l), bz = L::get(fB.z, l);
    if (iA[l] < nlocal) {
      const double friction = L::get(drop, l);
      if (friction != 0.0) c.acc[iA[l]][A_FRICTION] += friction;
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
      if (intact[l])
        c.nintact += 1.0;
      else
        c.nsliding += 1.0;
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

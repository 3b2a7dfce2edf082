// Lanes.  The kernels are templates on the number type T: `double` (one interaction) or a
// GCC vector of doubles: `v2d` (two interactions side by side in an SSE2 register, baseline
// x86-64) or `v4d` (four, AVX2; compiled only in the translation unit built for AVX2,
// bond_lanes_avx2.cpp, and used after a run-time check of the CPU).  Every operation is an IEEE operation on each
// lane (+ - * / sqrt; no FMA contraction: those units are compiled without the FMA extension;
// no reassociation), and the conditionals of the scalar law are selections made lane by lane,
// so a lane of a vector evaluation is bit-identical to the scalar evaluation of the same
// interaction, whatever the width.  Vector lanes interleave independent dependency chains and
// do the arithmetic of several interactions with one instruction.
#ifndef LMPDEM_COHFRICT_LAW_H
#define LMPDEM_COHFRICT_LAW_H

#include <cmath>
#include <utility>

// 32-byte vectors are passed between inlined helpers only: no ABI is involved
#pragma GCC diagnostic ignored "-Wpsabi"

namespace LMPDEM {

typedef double v2d __attribute__((vector_size(16)));
typedef long v2l __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
typedef long v4l __attribute__((vector_size(32)));

template <class T> struct Lanes;

template <> struct Lanes<double> {
  using mask = bool;
  static constexpr int N = 1;
  static inline double sqrt(double a) { return std::sqrt(a); }
  static inline double fabs(double a) { return std::fabs(a); }
  static inline double sel(bool m, double a, double b) { return m ? a : b; }
  static inline bool lane(bool m, int) { return m; }
  static inline bool any(bool m) { return m; }
  static inline bool all(bool m) { return m; }
  static inline double get(double a, int) { return a; }
  static inline void set(double &a, int, double v) { a = v; }
};

// What every vector width shares (V: NL doubles, M: the matching mask of longs, -1 = true)
template <class V, class M, int NL> struct VectorLanes {
  using mask = M;
  static constexpr int N = NL;
  static inline V fabs(V a) { return (V) ((M) a & 0x7fffffffffffffffL); }
  static inline V sel(M m, V a, V b) { return (V) (((M) a & m) | ((M) b & ~m)); }
  static inline bool lane(M m, int l) { return m[l] != 0; }
  static inline bool any(M m)
  {
    long r = 0;
    for (int l = 0; l < NL; l++) r |= m[l];
    return r != 0;
  }
  static inline bool all(M m)
  {
    long r = -1;
    for (int l = 0; l < NL; l++) r &= m[l];
    return r != 0;
  }
  static inline double get(V a, int l) { return a[l]; }
  static inline void set(V &a, int l, double v) { a[l] = v; }
};

template <> struct Lanes<v2d> : VectorLanes<v2d, v2l, 2> {
  static inline v2d sqrt(v2d a) { return __builtin_ia32_sqrtpd(a); }
};

#ifdef LMPDEM_AVX2    // (the translation unit is compiled for AVX2)
template <> struct Lanes<v4d> : VectorLanes<v4d, v4l, 4> {
  static inline v4d sqrt(v4d a) { return __builtin_ia32_sqrtpd256(a); }
};
#endif


template <class T> struct V3T {
  T x, y, z;
};
using V3 = V3T<double>;

static inline V3 load3(const double *a)
{
  return {a[0], a[1], a[2]};
}

static inline void store3(double *a, const V3 &v)
{
  a[0] = v.x;
  a[1] = v.y;
  a[2] = v.z;
}

template <class T> static inline T dot(const V3T<T> &a, const V3T<T> &b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T> static inline V3T<T> cross(const V3T<T> &a, const V3T<T> &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// a where m, else b (lane by lane); all lanes taking a is the common case
template <class T>
static inline V3T<T> sel3(typename Lanes<T>::mask m, const V3T<T> &a, const V3T<T> &b)
{
  if (Lanes<T>::all(m)) return a;
  return {Lanes<T>::sel(m, a.x, b.x), Lanes<T>::sel(m, a.y, b.y), Lanes<T>::sel(m, a.z, b.z)};
}

static inline double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

template <class T> struct GeometryT {
  V3T<T> n;    // unit normal A -> B
  T r;         // centre distance
  T delta;     // geometric overlap R_A + R_B - r (negative when apart)
  T aA, aB;    // lever arms centre -> contact point (mid-overlap)
};
using Geometry = GeometryT<double>;

// d = x_B - x_A
template <class T>
static inline void geometry(const V3T<T> &d, T RA, T RB, GeometryT<T> &g)
{
  g.r = Lanes<T>::sqrt(dot(d, d));
  const T rinv = 1.0 / g.r;
  g.n = {d.x * rinv, d.y * rinv, d.z * rinv};
  g.delta = RA + RB - g.r;
  // Contact point in the middle of the overlap (or of the gap): a_A + a_B = r exactly, so a
  // rigid-body rotation of the pair produces no tangential increment.
  g.aA = RA - 0.5 * g.delta;
  g.aB = RB - 0.5 * g.delta;
}

static inline void geometry(const double *xA, const double *xB, double RA, double RB, Geometry &g)
{
  const V3 d = {xB[0] - xA[0], xB[1] - xA[1], xB[2] - xA[2]};
  geometry<double>(d, RA, RB, g);
}

// cos and sin of the per-step twist angle.  Per-step angles are tiny: the series are exact to
// double precision below 1e-3 rad; larger angles (lane by lane) use std::cos/std::sin.
template <class T> static inline void twist_cos_sin(T phi, T &cp, T &sp)
{
  const T p2 = phi * phi;
  cp = 1.0 - 0.5 * p2 * (1.0 - p2 / 12.0);
  sp = phi * (1.0 - p2 / 6.0 * (1.0 - p2 / 20.0));
  const auto big = Lanes<T>::fabs(phi) >= 1e-3;
  if (Lanes<T>::any(big)) {
    for (int l = 0; l < Lanes<T>::N; l++)
      if (Lanes<T>::lane(big, l)) {
        const double p = Lanes<T>::get(phi, l);
        Lanes<T>::set(cp, l, std::cos(p));
        Lanes<T>::set(sp, l, std::sin(p));
      }
  }
}

// Carry the stored shear force into the current contact frame, then add -ks * du_s.
//  1. rotation that takes the previous normal onto the current one (exact Rodrigues form of
//     YADE's  F -= F x (n_prev x n)); skipped for n_prev . n <= -0.999999;
//  2. twist about n by dt * (w_A + w_B)/2 . n (YADE's twist_axis); skipped for a zero angle;
//  3. increment from the relative velocity of the two contact points (lever arms aA, aB, the
//     same ones used to apply the torque, so the tangential spring is energy consistent);
//     skipped for ks = 0.
// Velocities are LAMMPS' half-step values, so v*dt is exactly the displacement of the step.
// fs and nprev are updated in place (nprev becomes the current normal); if fprev is given it
// receives the previous force carried into the current frame (before the increment).
template <class T>
static inline void advance_shear(const GeometryT<T> &g, const V3T<T> &vA, const V3T<T> &vB,
                                 const V3T<T> &wA, const V3T<T> &wB, T ks, double dt,
                                 V3T<T> &fs, V3T<T> &nprev, V3T<T> *fprev = nullptr)
{
  using L = Lanes<T>;
  const V3T<T> n = g.n;
  // 1. normal-change rotation (c = cos, k = n_prev x n, |k| = sin)
  const V3T<T> k = cross(nprev, n);
  const T c = dot(nprev, n);
  {
    const V3T<T> kxf = cross(k, fs);
    const T kf = dot(k, fs) / (1.0 + c);
    const V3T<T> fr = {c * fs.x + kxf.x + kf * k.x, c * fs.y + kxf.y + kf * k.y,
                       c * fs.z + kxf.z + kf * k.z};
    fs = sel3<T>(c > -0.999999, fr, fs);
  }
  // 2. twist by the mean spin about the normal
  const T phi = 0.5 * dt * (dot(wA, n) + dot(wB, n));
  {
    const V3T<T> nxf = cross(n, fs);
    T cp, sp;
    twist_cos_sin(phi, cp, sp);
    const V3T<T> ft = {cp * fs.x + sp * nxf.x, cp * fs.y + sp * nxf.y, cp * fs.z + sp * nxf.z};
    fs = sel3<T>(phi != 0.0, ft, fs);
  }
  // keep fs in the tangent plane (round-off of the rotations)
  const T fn_part = dot(fs, n);
  fs = {fs.x - fn_part * n.x, fs.y - fn_part * n.y, fs.z - fn_part * n.z};
  if (fprev) *fprev = fs;

  // 3. relative velocity of B's contact point w.r.t. A's:  v_B - v_A - (aA w_A + aB w_B) x n
  {
    const V3T<T> w = {g.aA * wA.x + g.aB * wB.x, g.aA * wA.y + g.aB * wB.y,
                      g.aA * wA.z + g.aB * wB.z};
    const V3T<T> wxn = cross(w, n);
    const V3T<T> vr = {vB.x - vA.x - wxn.x, vB.y - vA.y - wxn.y, vB.z - vA.z - wxn.z};
    const T vn = dot(vr, n);
    const T ksdt = ks * dt;
    const V3T<T> fi = {fs.x - ksdt * (vr.x - vn * n.x), fs.y - ksdt * (vr.y - vn * n.y),
                       fs.z - ksdt * (vr.z - vn * n.z)};
    fs = sel3<T>(ks != 0.0, fi, fs);
  }
  nprev = n;
}

static inline void advance_shear(const Geometry &g, const double *vA, const double *vB,
                                 const double *wA, const double *wB, double ks, double dt,
                                 V3 &fs, V3 &nprev, V3 *fprev = nullptr)
{
  advance_shear<double>(g, load3(vA), load3(vB), load3(wA), load3(wB), ks, dt, fs, nprev, fprev);
}

// Scale fs down to |fs| <= cap (cap >= 0) and return the energy this dissipates, consistent
// with the leapfrog integrator: (F_trial - F_cap) . (F_prev + F_cap) / (2 ks), F_prev the force
// of the previous step in the current frame.  The drop of stored energy (|F_trial|^2 -
// |F_cap|^2)/(2 ks) differs from it by (F_trial - F_cap) . (F_trial - F_prev) / (2 ks), a term
// proportional to the step's displacement that the energy balance would otherwise accumulate.
// f2 = |fs|^2 on entry.
static inline double cap_shear(V3 &fs, double f2, double cap, double ks, const V3 &fprev)
{
  if (f2 <= cap * cap) return 0.0;
  const double s = cap / std::sqrt(f2);
  const V3 trial = fs;
  fs = {fs.x * s, fs.y * s, fs.z * s};
  if (!(ks > 0.0)) return 0.0;
  const V3 d = {trial.x - fs.x, trial.y - fs.y, trial.z - fs.z};
  const V3 m = {fprev.x + fs.x, fprev.y + fs.y, fprev.z + fs.z};
  return 0.5 * dot(d, m) / ks;
}

static inline double cap_shear(V3 &fs, double cap, double ks, const V3 &fprev)
{
  return cap_shear(fs, dot(fs, fs), cap, ks, fprev);
}

// Energy a spring of stiffness k releases when its force f (this step's value, never applied)
// vanishes, f_prev being the force applied in the previous step: f . f_prev / (2k), the
// integrator-consistent counterpart of f^2/(2k) (they differ by f . (f - f_prev)/(2k)).
static inline double released_energy(double f_dot_fprev, double k)
{
  return k > 0.0 ? 0.5 * f_dot_fprev / k : 0.0;
}

// Force on B (force on A = -fB) and torques on A and B for a force acting at the contact
// point x_A + aA n = x_B - aB n.  Only fs produces a torque: tA = -aA n x fs, tB = -aB n x fs.
template <class T>
static inline void contact_forces(const GeometryT<T> &g, T fn, const V3T<T> &fs, V3T<T> &fB,
                                  V3T<T> &tA, V3T<T> &tB)
{
  fB = {fn * g.n.x + fs.x, fn * g.n.y + fs.y, fn * g.n.z + fs.z};
  const V3T<T> nxf = cross(g.n, fs);
  const T ma = -g.aA, mb = -g.aB;
  tA = {ma * nxf.x, ma * nxf.y, ma * nxf.z};
  tB = {mb * nxf.x, mb * nxf.y, mb * nxf.z};
}

// Contact stiffness of the paper, eq. (3): K_n = E_c 2 R_A R_B / (R_A + R_B).
template <class T> static inline T normal_stiffness(T Ec, T RA, T RB)
{
  return Ec * 2.0 * RA * RB / (RA + RB);
}

template <class T> static inline T spring_energy(T f2, T k)
{
  const auto pos = k > 0.0;
  const T e = 0.5 * f2 / k;
  return Lanes<T>::all(pos) ? e : Lanes<T>::sel(pos, e, T{});
}

// Gathers: lane l of the result is p[l][off], a[idx[l]][off] or a[idx[l]].
template <class T> struct Gather {
  static constexpr int N = Lanes<T>::N;
  template <std::size_t... I>
  static inline T ptr(const double *const *p, int off, std::index_sequence<I...>)
  {
    return T{p[I][off]...};
  }
  template <std::size_t... I>
  static inline T row(double *const *a, const int *idx, int off, std::index_sequence<I...>)
  {
    return T{a[idx[I]][off]...};
  }
  template <std::size_t... I>
  static inline T vec(const double *a, const int *idx, std::index_sequence<I...>)
  {
    return T{a[idx[I]]...};
  }
  static inline T ptr(const double *const *p, int off)
  {
    return ptr(p, off, std::make_index_sequence<N>{});
  }
  static inline T row(double *const *a, const int *idx, int off)
  {
    return row(a, idx, off, std::make_index_sequence<N>{});
  }
  static inline T vec(const double *a, const int *idx)
  {
    return vec(a, idx, std::make_index_sequence<N>{});
  }
};
template <class T> static inline V3T<T> gather3_ptr(const double *const *p, int off)
{
  return {Gather<T>::ptr(p, off), Gather<T>::ptr(p, off + 1), Gather<T>::ptr(p, off + 2)};
}
template <class T> static inline V3T<T> gather3_row(double *const *a, const int *idx)
{
  return {Gather<T>::row(a, idx, 0), Gather<T>::row(a, idx, 1), Gather<T>::row(a, idx, 2)};
}

}    // namespace LMPDEM

#endif

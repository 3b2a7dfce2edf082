"""Critical time step of velocity-Verlet integration for a bonded / contacting particle set.

The linearised system M q'' = -K q (translations and rotations of every particle; normal springs
K_n along the contact normal, tangential springs K_s acting at the contact points) is stable under
velocity Verlet for dt < 2 / omega_max, omega_max^2 the largest eigenvalue of M^-1 K.
``omega_max`` is computed exactly (dense or Lanczos) up to ``EXACT_LIMIT`` degrees of freedom and
bounded from above by Gershgorin's theorem beyond that (a safe, smaller time step).  SI units.

Memory: the exact path assembles the sparse K from one 12 x 12 block per pair, which is bounded
by ``EXACT_LIMIT``.  The bound never assembles K: it walks the pairs in chunks of
``CHUNK_PAIRS`` and keeps per-particle sums only (the d x d diagonal block of every particle and
the off-diagonal absolute row sums), so its memory is O(particles) plus one chunk, where the
assembled K grew with the pairs (tests/model/test_timestep.py bounds it).  Its value equals the
Gershgorin bound of the assembled M^-1/2 K M^-1/2 up to rounding (the off-diagonal blocks of
distinct pairs never add up; tests/model/test_timestep.py).

No pair and no ground spring (one sphere, or spheres that touch nothing): omega_max = 0 and the
limit is infinite; ``choose_timestep`` then needs an explicit ``model.timestep``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import memo
from ..errors import StabilityError, check_range

EXACT_LIMIT = 200_000  # degrees of freedom solved with Lanczos; larger systems use the bound
DEFAULT_SAFETY = 0.2   # dt = safety * 2/omega_max, i.e. omega_max*dt = 0.4
CHUNK_PAIRS = 65_536   # pairs per chunk of the Gershgorin bound (about 80 MB of 12 x 12 blocks)


@dataclass(frozen=True)
class StabilityLimit:
    omega_max: float  # rad/s
    exact: bool       # False: omega_max is a Gershgorin upper bound

    @property
    def dt_limit(self) -> float:
        """2/omega_max; infinite without any pair or spring (omega_max = 0)."""
        return 2.0 / self.omega_max if self.omega_max > 0 else math.inf


def _cross_matrices(n):
    """[n]_x for each row of n: [n]_x w = n x w."""
    z = np.zeros(len(n))
    return np.stack([
        np.stack([z, -n[:, 2], n[:, 1]], axis=1),
        np.stack([n[:, 2], z, -n[:, 0]], axis=1),
        np.stack([-n[:, 1], n[:, 0], z], axis=1),
    ], axis=1)


def _pair_blocks(x, r, a, b, kn, ks) -> np.ndarray:
    """(m, 12, 12) stiffness block of each pair (a, b) on (u_a, th_a, u_b, th_b); see
    ``stiffness_matrix``."""
    d = x[b] - x[a]
    n = d / np.linalg.norm(d, axis=1)[:, None]
    m = len(a)
    eye = np.broadcast_to(np.eye(3), (m, 3, 3))
    P = eye - n[:, :, None] * n[:, None, :]
    C = _cross_matrices(n)
    # G maps (u_a, th_a, u_b, th_b) to the 3-vector of relative tangential displacement
    G = np.concatenate([-P, r[a][:, None, None] * C, P, r[b][:, None, None] * C], axis=2)
    gn = np.concatenate([-n, np.zeros((m, 3)), n, np.zeros((m, 3))], axis=1)
    return kn[:, None, None] * gn[:, :, None] * gn[:, None, :] + \
        ks[:, None, None] * np.einsum("cki,ckj->cij", G, G)


def stiffness_matrix(positions, radii, pairs, kn, ks, dimension=3, ground=None):
    """Sparse linear stiffness K (6 dof per particle: x y z, rx ry rz) of the given pairs.

    For pair (a, b) with normal n (a to b): normal energy K_n (n.(u_b-u_a))^2 / 2, tangential
    energy K_s |P(u_b-u_a) + R_a [n]x th_a + R_b [n]x th_b|^2 / 2 (contact point at the radii).
    ground: (particle indices, stiffnesses, axis) of springs to fixed walls, each along its axis
    (one for all, or one per spring)."""
    import scipy.sparse as sp

    x = np.asarray(positions, dtype=float)
    r = np.asarray(radii, dtype=float)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    a, b = pairs[:, 0], pairs[:, 1]
    m = len(pairs)
    Kc = _pair_blocks(x, r, a, b, np.broadcast_to(np.asarray(kn, dtype=float), (m,)),
                      np.broadcast_to(np.asarray(ks, dtype=float), (m,)))
    dof = np.concatenate([6 * a[:, None] + np.arange(6), 6 * b[:, None] + np.arange(6)], axis=1)
    rows = np.repeat(dof, 12, axis=1).ravel()
    cols = np.tile(dof, (1, 12)).ravel()
    N = 6 * len(r)
    K = sp.csr_matrix((Kc.ravel(), (rows, cols)), shape=(N, N))
    if ground is not None:
        idx, kg, axis = ground
        dof_g = 6 * np.asarray(idx, dtype=np.int64) + axis
        K = K + sp.csr_matrix((np.broadcast_to(np.asarray(kg, float), dof_g.shape), (dof_g, dof_g)),
                              shape=(N, N))
    if dimension == 2:
        keep = np.flatnonzero(np.tile(np.array([1, 1, 0, 0, 0, 1], bool), len(r)))
        K = K[keep][:, keep]
    return K


def mass_vector(masses, radii, inertia_factor, dimension=3):
    m = np.asarray(masses, dtype=float)
    inertia = inertia_factor * m * np.asarray(radii, dtype=float) ** 2
    per = np.stack([m, m, m, inertia, inertia, inertia], axis=1)
    if dimension == 2:
        per = per[:, [0, 1, 5]]
    return per.ravel()


def stability_limit(positions, radii, masses, pairs, kn, ks, inertia_factor=0.4,
                    dimension=3, exact_limit=EXACT_LIMIT, ground=None) -> StabilityLimit:
    """omega_max of the linearised pair network (see module docstring), with optional springs
    to the ground (``stiffness_matrix``)."""
    if len(np.asarray(pairs).reshape(-1, 2)) == 0 and ground is None:
        return StabilityLimit(omega_max=0.0, exact=True)
    n = (3 if dimension == 2 else 6) * len(np.asarray(radii).reshape(-1))
    if n > exact_limit:   # never assembled: per-particle sums (module docstring)
        return StabilityLimit(np.sqrt(gershgorin_bound(positions, radii, masses, pairs, kn, ks,
                                                       inertia_factor, dimension, ground)), False)
    import scipy.sparse as sp

    K = stiffness_matrix(positions, radii, pairs, kn, ks, dimension, ground)
    s = 1.0 / np.sqrt(mass_vector(masses, radii, inertia_factor, dimension))
    A = sp.diags(s) @ K @ sp.diags(s)
    if n <= 600:
        lam = float(np.linalg.eigvalsh(A.toarray())[-1])
        return StabilityLimit(np.sqrt(max(lam, 0.0)), True)
    from scipy.sparse.linalg import eigsh

    try:
        # a fixed start vector: ARPACK's random one makes omega_max (and dt) vary between runs
        v0 = np.linspace(1.0, 2.0, n)
        lam = float(eigsh(A.tocsc(), k=1, which="LA", tol=1e-6, v0=v0,
                          return_eigenvectors=False)[0])
        return StabilityLimit(np.sqrt(max(lam, 0.0)) * (1 + 1e-5), True)
    except Exception:  # no convergence: fall back to the bound
        pass
    lam = float(abs(A).sum(axis=1).max())
    return StabilityLimit(np.sqrt(lam), False)


def gershgorin_bound(positions, radii, masses, pairs, kn, ks, inertia_factor=0.4, dimension=3,
                     ground=None, chunk: int | None = None) -> float:
    """Gershgorin's upper bound max_i sum_j |A_ij| of the largest eigenvalue of
    A = M^-1/2 K M^-1/2, without assembling K: the pairs' 12 x 12 blocks are made ``chunk`` at
    a time; the diagonal d x d block of each particle (d = 6, 2D: 3) is summed over its pairs and
    springs, the off-diagonal blocks (one pair each) go into absolute row sums at once."""
    chunk = chunk or CHUNK_PAIRS
    x = np.asarray(positions, dtype=float)
    r = np.asarray(radii, dtype=float)
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    N, m = len(r), len(pairs)
    local = np.array([0, 1, 5]) if dimension == 2 else np.arange(6)   # kept dof of a particle
    d = len(local)
    s = (1.0 / np.sqrt(mass_vector(masses, r, inertia_factor, dimension))).reshape(N, d)
    kn = np.broadcast_to(np.asarray(kn, dtype=float), (m,))
    ks = np.broadcast_to(np.asarray(ks, dtype=float), (m,))
    diag = np.zeros((N, d, d))   # sum of the pairs' (a, a) blocks
    off = np.zeros((N, d))       # sum_j |K_ij| s_j over the columns of other particles
    ia, ib = np.ix_(local, local), np.ix_(local + 6, local + 6)
    iab, iba = np.ix_(local, local + 6), np.ix_(local + 6, local)
    for lo in range(0, m, chunk):
        a, b = pairs[lo:lo + chunk, 0], pairs[lo:lo + chunk, 1]
        Kc = _pair_blocks(x, r, a, b, kn[lo:lo + chunk], ks[lo:lo + chunk])
        np.add.at(diag, a, Kc[:, ia[0], ia[1]])
        np.add.at(diag, b, Kc[:, ib[0], ib[1]])
        np.add.at(off, a, np.einsum("cij,cj->ci", np.abs(Kc[:, iab[0], iab[1]]), s[b]))
        np.add.at(off, b, np.einsum("cij,cj->ci", np.abs(Kc[:, iba[0], iba[1]]), s[a]))
        del Kc
    if ground is not None:
        idx, kg, axis = ground
        idx = np.asarray(idx, dtype=np.int64)
        kg, axes = (np.broadcast_to(np.asarray(v), idx.shape) for v in (np.asarray(kg, float), axis))
        for a in np.unique(axes):
            k = np.flatnonzero(local == a)
            if k.size:
                np.add.at(diag[:, k[0], k[0]], idx[axes == a], kg[axes == a])
    rows = s * (off + np.einsum("nij,nj->ni", np.abs(diag), s))
    return float(rows.max()) if rows.size else 0.0


def round_down(dt: float, digits: int = 4) -> float:
    """dt rounded down to ``digits`` significant digits: a reproducible number in every deck, never
    above the value it comes from."""
    mant, exp = f"{dt:.{digits - 1}e}".split("e")
    m = int(mant.replace(".", ""))
    e = int(exp) - digits + 1
    out = float(f"{m}e{e}")  # the double nearest to the decimal: prints as written
    return out if out <= dt else float(f"{m - 1}e{e}")


def choose_timestep(limit: StabilityLimit, timestep: float | None = None,
                    safety: float = DEFAULT_SAFETY) -> float:
    """The time step to use: ``timestep`` if given (refused above the limit), else safety*limit."""
    check_range("timestep_safety", safety, 0.0, 1.0, lo_open=True, hi_open=True)
    if limit.omega_max == 0.0:
        if timestep is None:
            raise StabilityError(
                "no bonds, contacts or plate springs to derive a time step from (one sphere, or "
                "spheres that touch nothing): set model.timestep, or bond the spheres "
                "(specimen.bond_range, a denser grading: grading.volume_ratio)")
        return check_range("timestep", timestep, 0.0, lo_open=True, unit="s")
    if timestep is None:
        return round_down(safety * limit.dt_limit)
    dt = check_range("timestep", timestep, 0.0, lo_open=True, unit="s")
    if dt >= limit.dt_limit:
        kind = "stability limit" if limit.exact else "stability bound (Gershgorin)"
        raise StabilityError(
            f"timestep = {dt:.4g} s is above the {kind} 2/omega_max = {limit.dt_limit:.4g} s of "
            f"this scene; allowed range (0, {limit.dt_limit:.4g}) s")
    return dt


def network_limit(scene, ground=None) -> StabilityLimit:
    """Stability limit of a scene's initial network: bonds plus touching unbonded pairs, and
    ``ground`` springs (particle indices, stiffnesses [N/m], axis) to walls.  Kept on disk under
    its inputs (``memo``): a run of a cached packing needs no eigensolver."""
    from .scene import inertia_factor

    # per phase pair, not per particle pair: a Python call per pair is slow for millions of pairs
    n_ph = len(scene.phases)
    table = [[scene.interactions(i, j) for j in range(n_ph)] for i in range(n_ph)]
    e_c = np.array([[it.E_c for it in row] for row in table], dtype=float)
    nu_c = np.array([[it.nu_c for it in row] for row in table], dtype=float)
    inertia = inertia_factor(scene.dimension, scene.mass_2d)
    springs = (None,) if ground is None else tuple(np.asarray(g) for g in ground)   # axis: one, or one each
    masses = scene.masses()
    parts = (scene.positions, scene.radii, masses, scene.bonds, scene.phase, e_c, nu_c, inertia, scene.dimension,
             *springs)
    omega, exact = memo.array("stability", parts, lambda: _network_limit(scene, masses, e_c, nu_c, inertia, ground),
                              (__file__,))
    return StabilityLimit(float(omega), bool(exact))


def _network_limit(scene, masses, e_c, nu_c, inertia, ground) -> np.ndarray:
    from .scene import touching_pairs

    pairs = touching_pairs(scene.positions, scene.radii)
    if scene.n_bonds:
        pairs = np.unique(np.concatenate([pairs, np.sort(scene.bonds, axis=1)]), axis=0)
    if len(pairs) == 0 and ground is None:
        return np.array([0.0, 1.0])
    ra, rb = scene.radii[pairs[:, 0]], scene.radii[pairs[:, 1]]
    pa, pb = scene.phase[pairs[:, 0]], scene.phase[pairs[:, 1]]
    kn = e_c[pa, pb] * 2 * ra * rb / (ra + rb)
    ks = nu_c[pa, pb] * kn
    limit = stability_limit(scene.positions, scene.radii, masses, pairs, kn, ks, inertia,
                            scene.dimension, ground=ground)
    return np.array([limit.omega_max, float(limit.exact)])

"""Stability limit of the linearised network: exact for a pair, Gershgorin bound above it."""
import math

import numpy as np
import pytest

from lmpdem import StabilityError
from lmpdem.model.timestep import choose_timestep, stability_limit
from lmpdem.verify.pair import MAT, RA, RB

RHO = MAT.density


def pair():
    x = np.array([[0, 0, 0], [RA + RB, 0, 0]])
    r = np.array([RA, RB])
    m = 4 / 3 * np.pi * r**3 * RHO
    return x, r, m


def test_pair_limit_is_the_normal_mode():
    # with K_s = 0.2 K_n the tangential-rotational mode (K_s*3.5/m_eff) stays below K_n/m_eff
    x, r, m = pair()
    lim = stability_limit(x, r, m, [[0, 1]], 2e7, 4e6)
    m_eff = m[0] * m[1] / (m[0] + m[1])
    assert lim.exact
    assert lim.omega_max == pytest.approx(math.sqrt(2e7 / m_eff), rel=1e-12)


def test_tangential_mode_dominates_when_stiff():
    # K_s = K_n: tangential mode K_s (1/mA + 1/mB + RA^2/IA + RB^2/IB) = 3.5 K_n / m_eff
    x, r, m = pair()
    lim = stability_limit(x, r, m, [[0, 1]], 2e7, 2e7)
    m_eff = m[0] * m[1] / (m[0] + m[1])
    assert lim.omega_max == pytest.approx(math.sqrt(3.5 * 2e7 / m_eff), rel=1e-12)


def test_gershgorin_bound_is_above_exact_value():
    rng = np.random.default_rng(3)
    g = np.array([[i, j, k] for i in range(5) for j in range(5) for k in range(5)], float) * 2e-3
    r = 1e-3 * (1 + 0.01 * rng.random(len(g)))
    m = 4 / 3 * np.pi * r**3 * RHO
    d = np.linalg.norm(g[:, None] - g[None], axis=2)
    pairs = np.argwhere(np.triu(np.isclose(d, 2e-3), 1))
    exact = stability_limit(g, r, m, pairs, 2e7, 4e6)
    bound = stability_limit(g, r, m, pairs, 2e7, 4e6, exact_limit=0)
    assert exact.exact and not bound.exact
    assert exact.omega_max <= bound.omega_max <= 4 * exact.omega_max


def test_timestep_above_limit_is_refused():
    x, r, m = pair()
    lim = stability_limit(x, r, m, [[0, 1]], 2e7, 4e6)
    dt = choose_timestep(lim)  # 0.2 x the limit, rounded down to 4 significant digits
    assert 0.2 * lim.dt_limit * (1 - 1e-3) <= dt <= 0.2 * lim.dt_limit
    assert repr(dt) == f"{dt:.4g}" or len(repr(dt)) <= 10
    with pytest.raises(StabilityError, match="timestep = .* is above the stability limit"):
        choose_timestep(lim, 1.01 * lim.dt_limit)


def lattice(n, dimension=3, spacing=2e-3):
    """A cubic lattice of equal touching spheres and its nearest-neighbour pairs."""
    axes = [np.arange(n)] * dimension + ([np.zeros(1, int)] if dimension == 2 else [])
    idx = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    x = idx * spacing
    r = np.full(len(x), 0.5 * spacing)
    shape = (n,) * dimension + ((1,) if dimension == 2 else ())
    ids = np.arange(len(x)).reshape(shape)
    pairs = []
    for ax in range(dimension):
        a = np.take(ids, np.arange(n - 1), axis=ax).ravel()
        b = np.take(ids, np.arange(1, n), axis=ax).ravel()
        pairs.append(np.stack([a, b], axis=1))
    return x, r, 4 / 3 * np.pi * r**3 * RHO, np.concatenate(pairs)


@pytest.mark.parametrize("dimension", [2, 3])
def test_unassembled_bound_equals_the_assembled_gershgorin_bound(dimension):
    import scipy.sparse as sp

    from lmpdem.model.timestep import gershgorin_bound, mass_vector, stiffness_matrix

    rng = np.random.default_rng(5)
    x, r, m, pairs = lattice(7, dimension)
    x = x + (rng.random(x.shape) - 0.5) * 1e-5 * (np.arange(3) < dimension)
    kn = 2e7 * (1 + rng.random(len(pairs)))
    ks = 0.3 * kn
    ground = (np.arange(5), 3e7, 1)
    K = stiffness_matrix(x, r, pairs, kn, ks, dimension, ground)
    s = 1 / np.sqrt(mass_vector(m, r, 0.4, dimension))
    assembled = float(abs(sp.diags(s) @ K @ sp.diags(s)).sum(axis=1).max())
    for chunk in (None, 1, 17):
        assert gershgorin_bound(x, r, m, pairs, kn, ks, 0.4, dimension, ground, chunk) == \
            pytest.approx(assembled, rel=1e-13)
    bound = stability_limit(x, r, m, pairs, kn, ks, dimension=dimension, ground=ground, exact_limit=0)
    assert not bound.exact and bound.omega_max == pytest.approx(np.sqrt(assembled), rel=1e-13)


def test_bound_never_assembles_the_stiffness_matrix(monkeypatch):
    """Above EXACT_LIMIT no per-pair blocks of all pairs: memory of one chunk plus O(particles)
    (assembled, the K of 2 M pairs needs gigabytes)."""
    import tracemalloc

    from lmpdem.model import timestep

    x, r, m, pairs = lattice(26)   # 17 576 spheres, 50 700 pairs
    monkeypatch.setattr(timestep, "stiffness_matrix", lambda *a, **k: pytest.fail("assembled K"))
    monkeypatch.setattr(timestep, "CHUNK_PAIRS", 4096)
    tracemalloc.start()
    lim = stability_limit(x, r, m, pairs, 2e7, 4e6, exact_limit=1000)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert not lim.exact and lim.omega_max > 0
    # the 12 x 12 blocks of every pair alone: 50 700 x 144 x 8 B = 58 MB (and twice that in indices)
    assert peak < 25e6


def test_no_pair_and_no_spring_gives_an_infinite_limit_not_a_zero_division():
    x, r, m = pair()
    lim = stability_limit(x[:1], r[:1], m[:1], np.zeros((0, 2), int), 2e7, 4e6)
    assert lim.omega_max == 0.0 and lim.dt_limit == math.inf
    assert choose_timestep(lim, 1e-7) == 1e-7    # an explicit model.timestep runs
    with pytest.raises(StabilityError, match="set model.timestep, or bond the spheres"):
        choose_timestep(lim)


def test_network_limit_takes_each_pair_s_phase_interaction():
    """network_limit looks E_c and nu_c up per phase pair: the same bits as asking the scene's
    interaction of every particle pair."""
    from lmpdem.model.material import Material
    from lmpdem.model.scene import Scene, inertia_factor, touching_pairs
    from lmpdem.model.timestep import network_limit

    x, r, m, pairs = lattice(5)
    phase = np.arange(len(r)) % 3
    mats = (Material(E_c=50e9, name="a"), Material(E_c=10e9, nu_c=0.3, name="b"),
            Material(E_c=5e9, nu_c=0.1, name="c"))
    scene = Scene(x, r, mats, phase=phase, bonds=pairs)
    p = np.unique(np.concatenate([touching_pairs(x, r), np.sort(pairs, axis=1)]), axis=0)
    inter = [scene.interactions(int(phase[i]), int(phase[j])) for i, j in p]
    ra, rb = r[p[:, 0]], r[p[:, 1]]
    kn = np.array([it.E_c for it in inter]) * 2 * ra * rb / (ra + rb)
    ks = np.array([it.nu_c for it in inter]) * kn
    ref = stability_limit(x, r, scene.masses(), p, kn, ks, inertia_factor(3), 3)
    assert network_limit(scene) == ref

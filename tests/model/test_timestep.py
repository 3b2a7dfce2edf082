"""Stability limit of the linearised network: exact for a pair, Gershgorin bound above it."""
import math

import numpy as np
import pytest

from lmpdem import StabilityError
from lmpdem.model.timestep import choose_timestep, stability_limit

RA, RB, RHO = 1e-3, 2e-3, 2500.0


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

"""The DIC-like strain field (lmpdem.analysis.strain_field): an affine motion gives its own
Green-Lagrange strain in every cell, a rigid rotation none; the cells count every grain; an erf
jump of the horizontal displacement gives its width back across the line and its strain in the
cells around it."""
import math

import numpy as np
import pytest
from scipy.special import erf

from lmpdem import ParameterError
from lmpdem.analysis.strain_field import strain_field, zone_width


def grains(n, d, seed=0, size=0.08):
    return np.random.default_rng(seed).uniform(0.0, size, (n, d))


@pytest.mark.parametrize("d", [2, 3])
def test_an_affine_motion_gives_its_exact_strain_in_every_cell(d):
    X = grains(3000 if d == 2 else 12000, d)
    A = np.eye(d) + np.random.default_rng(1).uniform(-0.05, 0.05, (d, d))
    x = X @ A.T + 0.01
    field = strain_field(X, x, 0.01, origin=np.zeros(d))
    want = 0.5 * (A.T @ A - np.eye(d))
    fitted = ~np.isnan(field.E[..., 0, 0])
    assert fitted.sum() >= 0.9 * field.count.size
    assert np.max(np.abs(field.E[fitted] - want)) < 1e-12
    assert np.max(np.abs(field.F[fitted] - A)) < 1e-12
    assert field.count.sum() == len(X) and field.count.shape == (8,) * d
    assert np.allclose(field.centres[0], 0.005 + 0.01 * np.arange(8))


def test_a_rigid_rotation_has_no_strain():
    X = grains(3000, 2)
    q = math.radians(30)
    Q = np.array([[math.cos(q), -math.sin(q)], [math.sin(q), math.cos(q)]])
    field = strain_field(X, X @ Q.T + [0.3, -0.1], 0.01)
    fitted = ~np.isnan(field.E[..., 0, 0])
    assert fitted.any() and np.max(np.abs(field.E[fitted])) < 1e-12
    assert np.max(np.abs(field.F[fitted] - Q)) < 1e-12        # the rotation is in F, not in E


def test_cells_with_too_few_grains_or_grains_on_a_line_have_no_fit():
    X = np.array([[0.001, 0.001], [0.002, 0.003], [0.004, 0.002], [0.003, 0.004],    # cell (0, 0)
                  [0.011, 0.001], [0.012, 0.002],                                    # cell (1, 0): 2
                  [0.001, 0.011], [0.002, 0.012], [0.003, 0.013], [0.004, 0.014]])   # (0, 1): a line
    field = strain_field(X, 1.01 * X, 0.01, origin=(0, 0), shape=(2, 2))
    assert field.count.tolist() == [[4, 4], [2, 0]]
    assert field.E[0, 0, 0, 0] == pytest.approx(0.5 * (1.01 ** 2 - 1), rel=1e-12)
    assert np.isnan(field.E[1, 0]).all() and np.isnan(field.E[0, 1]).all() and np.isnan(field.E[1, 1]).all()
    assert strain_field(X, 1.01 * X, 0.01, origin=(0, 0), shape=(2, 2), min_grains=3).count[0, 1] == 4
    for kw, word in (({"h": 0.0}, "cell size"), ({"h": 0.01, "min_grains": 2}, "min_grains")):
        with pytest.raises(ParameterError, match=word):
            strain_field(X, X, **kw)
    with pytest.raises(ParameterError, match="same"):
        strain_field(X, X[:, :1], 0.01)


def test_an_erf_jump_across_the_ligament_gives_its_width_and_its_strain():
    X = grains(40000, 2, seed=3, size=0.04)
    s, jump, x0 = 1.5e-3, 30e-6, 0.0215
    u = np.zeros_like(X)
    u[:, 0] = 0.5 * jump * erf((X[:, 0] - x0) / (s * math.sqrt(2)))
    fit = zone_width(X, X + u, (0.002, 0.02), (0.038, 0.02), cell=0.5e-3, step=0.25e-3)
    # the 0.5 mm cells widen s by sqrt(1 + (0.5 / 1.5)^2 / 12): 0.5 %
    assert fit["width"] == pytest.approx(4 * s, rel=0.02) and fit["jump"] == pytest.approx(jump, rel=0.01)
    assert fit["x0"] == pytest.approx(x0 - 0.002, abs=0.1 * s) and fit["localized"]   # along the section
    centres, means = fit["profile"]
    assert len(centres) == len(means) > 100
    h = 1e-3
    exx = strain_field(X, X + u, h, origin=(0, 0)).component(0, 0)
    row = exx[:, 20]
    assert np.nanargmax(row) == int(x0 // h)                   # the zone's cell column
    assert np.nansum(row) * h == pytest.approx(jump, rel=0.02)  # the strain adds up to the jump

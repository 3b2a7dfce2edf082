"""Displacement fluctuations and vortices on synthetic fields with known answers."""
import numpy as np
import pytest

from lmpdem.analysis.fluctuations import affine_part, displacement_fluctuations, vortices

D50 = 2e-3


def grains(seed=3, size=0.08):
    """A jittered square lattice of spacing d50 over size x size."""
    rng = np.random.default_rng(seed)
    g = np.arange(0, size, D50)
    x = np.column_stack([a.ravel() for a in np.meshgrid(g, g)])
    return x + rng.uniform(-0.3, 0.3, x.shape) * D50, rng


def spin(x, centre, radius, angle):
    """Displacements of a disc-shaped cluster turned rigidly by ``angle``; the rest still."""
    d = x - np.asarray(centre)
    inside = np.hypot(d[:, 0], d[:, 1]) <= radius
    u = np.zeros_like(x)
    u[inside] = angle * np.column_stack([-d[inside, 1], d[inside, 0]])
    return u


def test_a_purely_affine_field_has_no_fluctuation():
    x, _ = grains()
    grad = np.array([[2e-4, -3e-5], [1e-5, -1e-3]])
    u = x @ grad.T + np.array([1e-6, -4e-6])
    assert np.abs(displacement_fluctuations(x, u)).max() < 1e-18
    assert affine_part(x, u) == pytest.approx(u, rel=1e-10, abs=1e-18)
    assert vortices(x, displacement_fluctuations(x, u), D50) == []


@pytest.mark.parametrize("centre, radius, angle", [((0.03, 0.045), 5e-3, 5e-3),
                                                   ((0.05, 0.03), 4e-3, -3e-3),
                                                   ((0.04, 0.04), 8e-3, 2e-3)])
def test_rigid_rotation_of_a_disc_cluster_is_one_vortex(centre, radius, angle):
    x, rng = grains()
    u = spin(x, centre, radius, angle) + rng.normal(0, 0.02 * abs(angle) * radius, x.shape)
    # within a homogeneous deformation, seen through the fluctuations
    u += x @ np.array([[1e-4, 0.0], [0.0, -3e-4]]).T
    found = vortices(x, displacement_fluctuations(x, u), D50)
    assert len(found) == 1
    v = found[0]
    assert np.hypot(*(v["centre"] - centre)) < 0.25 * D50
    assert v["diameter"] == pytest.approx(2 * radius, rel=0.1)
    assert v["rotation"] == pytest.approx(angle, rel=0.05)
    assert v["coherence"] > 0.9 and v["swirl"] > 3


def test_two_vortices_turning_opposite_ways():
    x, rng = grains()
    u = spin(x, (0.02, 0.02), 5e-3, 4e-3) + spin(x, (0.06, 0.06), 6e-3, -4e-3)
    found = vortices(x, u + rng.normal(0, 2e-7, x.shape), D50)
    assert len(found) == 2
    by_x = sorted(found, key=lambda v: v["centre"][0])
    assert np.sign([v["rotation"] for v in by_x]).tolist() == [1, -1]
    assert np.hypot(*(by_x[1]["centre"] - (0.06, 0.06))) < 0.25 * D50


def test_grains_flying_apart_are_not_a_vortex():
    x, rng = grains()
    d = x - (0.04, 0.04)
    u = np.where(np.hypot(d[:, 0], d[:, 1])[:, None] < 6e-3, 0.01 * d, 0.0)     # a local blow-up
    assert vortices(x, u + rng.normal(0, 1e-7, x.shape), D50) == []


def test_a_turning_half_disc_at_the_edge_is_not_a_vortex():
    x, rng = grains()
    u = spin(x, (0.0, 0.04), 6e-3, 4e-3)          # centred on the left edge: grains on one side
    assert vortices(x, u + rng.normal(0, 2e-7, x.shape), D50) == []

"""Grading curves: the sampled cumulative volume curve follows the target, the recipe's V_I."""
import numpy as np
import pytest

from lmpdem import ParameterError
from lmpdem.specimen.grading import (GradingCurve, Recipe, cumulative_volume, measure_coeff,
                            snap_to_classes)

SIZES = np.linspace(1e-3, 12e-3, 400)


@pytest.mark.parametrize("dim, measure", [(2, 0.01), (3, 1e-3)])
@pytest.mark.parametrize("axis", ["linear", "log"])
def test_sampled_curve_within_two_points(dim, measure, axis):
    g = GradingCurve(1e-3, 2e-3, 12e-3, axis=axis)
    d = g.sample(0.9 * measure, dim, np.random.default_rng(4))
    err = np.max(np.abs(cumulative_volume(d, SIZES, dim) - g.cdf(SIZES)))
    assert err < 0.02  # 2 percentage points at every size (issue 3)


@pytest.mark.parametrize("dim, measure", [(2, 0.01), (3, 1e-3)])
def test_recipe_reaches_volume_ratio_and_aggregate_share(dim, measure):
    g = GradingCurve(1e-3, 2e-3, 12e-3)
    c, p = measure_coeff(dim)
    for vi in (0.75, 0.9, 1.25):
        d = Recipe(vi).diameters(g, measure, dim, np.random.default_rng(1))
        vol = c * d**p
        assert abs(vol.sum() / measure - vi) < 0.01          # V_I within 1 percentage point
        agg = vol[d >= 2e-3].sum() / measure
        assert abs(agg - 0.75) < 0.01                      # 75 % of the measure is aggregate
        expected = Recipe(vi).expected_count(g, measure, dim)
        assert abs(len(d) - expected) <= 2


def test_same_seed_same_diameters_and_section_fidelity():
    g = GradingCurve(0.5e-3, 2e-3, 12e-3)
    a = Recipe().diameters(g, 0.01, 2, np.random.default_rng(7))
    b = Recipe().diameters(g, 0.01, 2, np.random.default_rng(7))
    assert np.array_equal(a, b)
    fines = a[a < 2e-3]
    s = np.linspace(0.5e-3, 2e-3, 100)
    # within the fines section the volume curve is linear from d_min to d50
    target = (s - 0.5e-3) / 1.5e-3
    assert np.max(np.abs(cumulative_volume(fines, s, 2) - target)) < 0.02


def test_snapping_keeps_the_curve():
    g = GradingCurve(1e-3, 2e-3, 12e-3)
    d = g.sample(0.01, 2, np.random.default_rng(2))
    snapped = snap_to_classes(d, 1.02)
    assert len(np.unique(snapped)) <= int(np.log(12) / np.log(1.02)) + 2
    assert np.max(np.abs(snapped / d - 1)) <= 0.0101
    err = np.max(np.abs(cumulative_volume(snapped, SIZES, 2) - g.cdf(SIZES)))
    assert err < 0.02


@pytest.mark.parametrize("kw, name", [
    ({"d_min": 2e-3}, "d_min"), ({"d_min": 3e-3}, "d_min"), ({"d50": 12e-3}, "d50"),
    ({"d_min": -1e-3}, "d_min"), ({"basis": "mass"}, "basis"),
])
def test_bad_grading_names_parameter(kw, name):
    with pytest.raises(ParameterError, match=name):
        GradingCurve(**{**{"d_min": 1e-3, "d50": 2e-3, "d_max": 12e-3}, **kw})


@pytest.mark.parametrize("vi", [0.0, -0.1, 1.6])
def test_volume_ratio_range(vi):
    with pytest.raises(ParameterError, match=r"grading.volume_ratio .* \(0, 1.5\]"):
        Recipe(vi)


@pytest.mark.parametrize("d_min", [1e-30, 1e-9])
def test_a_curve_beyond_lammps_particle_count_names_grading_d_min(d_min):
    """A tiny d_min asked for 1e28 particles: numpy's 'Maximum allowed size exceeded' or a
    MemoryError; now a one-line error naming the keys, before any array is made."""
    with pytest.raises(ParameterError, match=r"more than LAMMPS can hold .* raise grading.d_min"):
        Recipe().diameters(GradingCurve(d_min, 2e-3, 4e-3), 1.0, 3, np.random.default_rng(1))

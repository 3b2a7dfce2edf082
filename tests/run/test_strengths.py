"""The numbers of the splitting and bending tests (lmpdem.run.strengths): the work of fracture
of piecewise-linear and hyperbolic-tail curves."""
import numpy as np
import pytest

from lmpdem import ParameterError
from lmpdem.run.strengths import END_FRACTION, work_of_fracture

P, D1, D2 = 4e3, 0.2e-3, 1.0e-3     # a triangle: peak 4 kN at 0.2 mm, back to zero at 1 mm


def triangle(n=201):
    d = np.linspace(0, D2, n)
    return d, np.where(d <= D1, P * d / D1, P * (D2 - d) / (D2 - D1))


def test_the_work_of_a_triangle_is_its_area_less_the_cut_below_the_end_fraction():
    d, f = triangle()
    area = 0.05 * 0.1
    out = work_of_fracture(d, f, area)
    cut = 0.5 * END_FRACTION * P * END_FRACTION * (D2 - D1)   # the triangle beyond the end load
    assert out["work"] == pytest.approx(0.5 * P * D2 - cut, rel=1e-12)
    assert out["G_F"] == pytest.approx(out["work"] / area, rel=1e-12)
    assert out["complete"] and out["tail_fraction"] == pytest.approx(END_FRACTION)
    assert out["deflection_at_peak"] == pytest.approx(D1) and out["peak_force"] == pytest.approx(P)
    assert out["end_deflection"] == pytest.approx(D2 - END_FRACTION * (D2 - D1))
    assert out["tail_estimate"] == 0 and out["G_F_with_tail"] == out["G_F"]
    # compression-signed series, from a start that is not zero, give the same
    again = work_of_fracture(-(d + 1e-3), -f, area)
    assert again["work"] == pytest.approx(out["work"], rel=1e-12)


def test_a_run_stopped_early_is_a_lower_bound_and_the_hyperbolic_tail_completes_it():
    d0, A = 0.1e-3, 2e-6 * 0.1e-3          # linear to P0 = A / d0^2 = 20 N... then P = A / d^2
    d = np.concatenate([np.linspace(0, d0, 400, endpoint=False), np.geomspace(d0, 3e-3, 20000)])
    f = np.where(d < d0, A / d0 ** 2 * d / d0, A / np.maximum(d, d0) ** 2)
    total = 0.5 * A / d0 + A / d0              # the rise and the tail to infinity
    stop = d <= 1e-3
    out = work_of_fracture(d[stop], f[stop], 1.0)
    assert not out["complete"] and out["tail_fraction"] == pytest.approx((d0 / 1e-3) ** 2, rel=1e-3)
    assert out["work"] < total and out["tail_estimate"] == pytest.approx(A / 1e-3, rel=1e-3)
    assert out["G_F_with_tail"] == pytest.approx(total, rel=1e-4)


def test_bad_curves_are_refused():
    d, f = triangle()
    for args, word in (((d, f[:-1], 1.0), "same length"), ((d, f, 0.0), "ligament_area"),
                       ((d, f, 1.0, 1.5), "end_fraction")):
        with pytest.raises(ParameterError, match=word):
            work_of_fracture(*args)


def test_a_load_that_swings_below_the_end_and_back_is_integrated_on():
    """A DEM beam's load swings through zero as its crack runs: the curve ends where the load
    stays below the end fraction, not at its first dip."""
    d = np.linspace(0, D2, 1001)
    f = np.where(d <= D1, P * d / D1, P * (D2 - d) / (D2 - D1))
    dip = (d > 0.4e-3) & (d < 0.41e-3)
    swung = np.where(dip, -0.05 * P, f)
    out, smooth = work_of_fracture(d, swung, 1.0), work_of_fracture(d, f, 1.0)
    assert out["complete"] and out["end_deflection"] == pytest.approx(smooth["end_deflection"])
    lost = np.trapezoid(np.where(dip, f - swung, 0.0), d)   # the dip's own area, no more
    assert out["work"] == pytest.approx(smooth["work"] - lost, rel=1e-3)

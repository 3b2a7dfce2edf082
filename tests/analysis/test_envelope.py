"""The Mohr-Coulomb fit against synthetic failure points of known c and phi: exact points give
c and phi back to round-off, Mohr's circles of the fit touch its line, noisy points give them
back within the noise, and too few points are refused."""
import math

import numpy as np
import pytest

from lmpdem import ParameterError
from lmpdem.analysis.envelope import envelope_figure, mohr_coulomb

C, PHI = 4.0e6, 35.0   # Pa, degrees
S3 = np.array([0.0, 1.0e6, 2.5e6, 4.0e6, 6.0e6])


def sigma_1(sigma_3, c=C, phi=PHI):
    """sigma_1 at failure on the envelope tau = c + sigma tan(phi)."""
    s = math.sin(math.radians(phi))
    return 2 * c * math.cos(math.radians(phi)) / (1 - s) + (1 + s) / (1 - s) * sigma_3


@pytest.mark.parametrize("c, phi", [(C, PHI), (1.0e6, 20.0), (10.0e6, 45.0), (2.0e6, 0.0)])
def test_exact_points_give_c_and_phi_back(c, phi):
    env = mohr_coulomb(S3, sigma_1(S3, c, phi))
    assert env.cohesion == pytest.approx(c, rel=1e-9) and env.n == len(S3)
    assert env.friction_deg == pytest.approx(phi, rel=1e-9, abs=1e-9)
    assert env.rms < 1e-9 * sigma_1(S3, c, phi).max()


def test_mohr_circles_of_the_fit_touch_its_line():
    """The distance from each circle's centre (p, 0) to tau = c + sigma tan(phi) is its radius."""
    s1 = sigma_1(S3)
    env = mohr_coulomb(S3, s1)
    t = math.tan(math.radians(env.friction_deg))
    centre, radius = (s1 + S3) / 2, (s1 - S3) / 2
    distance = (env.cohesion + t * centre) / math.sqrt(1 + t * t)
    np.testing.assert_allclose(distance, radius, rtol=1e-9)
    assert env.tau(0.0) == pytest.approx(C, rel=1e-9)


def test_noisy_points_give_them_back_within_the_noise():
    rng = np.random.default_rng(7)
    s3 = np.repeat(S3, 20)
    noisy = sigma_1(s3) * (1 + 0.01 * rng.standard_normal(len(s3)))
    env = mohr_coulomb(s3, noisy)
    assert env.cohesion == pytest.approx(C, rel=0.03) and env.friction_deg == pytest.approx(PHI, abs=0.5)
    assert 0.005 * sigma_1(0.0) < env.rms < 0.02 * sigma_1(S3[-1])


def test_too_few_points_and_a_falling_strength_are_refused():
    with pytest.raises(ParameterError, match="needs failure points at two sigma_3 at least, got 1"):
        mohr_coulomb([1e6, 1e6], [5e6, 6e6])
    with pytest.raises(ParameterError, match="peak sigma_1 falls with sigma_3"):
        mohr_coulomb([0.0, 1e6], [5e6, 4e6])


def test_the_figure_is_written(tmp_path):
    env = mohr_coulomb(S3, sigma_1(S3))
    path = envelope_figure(S3, sigma_1(S3), np.linspace(0.6, 0.1, len(S3)), env, tmp_path / "e.png", "synthetic")
    assert path.is_file() and path.stat().st_size > 10_000

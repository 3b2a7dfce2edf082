"""The width of a localized zone: the erf fit gives back a known width from noisy profiles;
profiles along sections; sections laid across a crack."""
import numpy as np
import pytest
from scipy.special import erf

from lmpdem import ParameterError
from lmpdem.analysis import localization_width
from lmpdem.analysis.localization import cell_profile, crack_sections, grain_profile


@pytest.mark.parametrize("s", [0.5e-3, 1e-3, 2e-3])
def test_erf_profile_with_noise_gives_its_width_back_within_5_percent(s):
    rng = np.random.default_rng(11)
    x = np.sort(rng.uniform(-0.016, 0.016, 300))
    jump = 20e-6
    u = 3e-6 + 0.5 * jump * erf((x - 1e-3) / (s * np.sqrt(2))) + rng.normal(0, 0.01 * jump, x.size)
    fit = localization_width(x, u)
    assert fit["width"] == pytest.approx(4 * s, rel=0.05)
    assert fit["s"] == pytest.approx(s, rel=0.05)
    assert fit["jump"] == pytest.approx(jump, rel=0.02)
    assert fit["x0"] == pytest.approx(1e-3, abs=0.1 * s)
    assert fit["rms"] == pytest.approx(0.01 * jump, rel=0.2) and fit["r2"] > 0.99
    assert fit["gap"] < s and fit["localized"]


def _coarse_profiles(noise, seed=0):
    """Erf profiles 32 mm long, jump 20 um, widths s off any grid, samples every s/4 ... s at a
    random phase, centre at random within 2 mm of the middle; noise as a fraction of the jump."""
    rng = np.random.default_rng(seed)
    jump = 20e-6
    for s in (0.5e-3, 1.2e-3, 2.7e-3):
        for spacing in (0.25 * s, 0.5 * s, 0.75 * s, s):
            x = np.arange(-0.016, 0.016, spacing) + rng.uniform(0, spacing)
            x0 = rng.uniform(-2e-3, 2e-3)
            u = 3e-6 + 0.5 * jump * erf((x - x0) / (s * np.sqrt(2))) + rng.normal(0, noise * jump, x.size)
            yield s, spacing, x, u


def test_coarsely_sampled_noisy_profiles_give_every_width_within_5_percent():
    # the fit converges (the profile in metres once stopped it at its starting grid point,
    # off by up to 11 % without noise and 26 % with it): noise-free profiles give s back
    for s, spacing, x, u in _coarse_profiles(noise=0.0):
        assert localization_width(x, u)["s"] == pytest.approx(s, rel=1e-5), (s, spacing)
    # 1 % noise: the least-squares scatter of s is 1.1-2.9 % (spacing s/4 ... s), so 5 % is
    # about 2 sigma at spacing s; this seed's worst is 3.4 % (docs/analysis.md)
    errors = [localization_width(x, u)["width"] / (4 * s) - 1 for s, _, x, u in _coarse_profiles(0.01)]
    assert np.max(np.abs(errors)) < 0.05, np.round(errors, 4)


def test_a_ramp_is_no_localized_zone():
    x = np.linspace(0, 0.03, 100)
    fit = localization_width(x, 1e-3 * x)
    assert not fit["localized"]


def test_background_strain_term():
    x = np.linspace(-0.02, 0.02, 200)
    u = 5e-6 * erf(x / (1e-3 * np.sqrt(2))) + 2e-4 * x
    fit = localization_width(x, u, linear=True)
    assert fit["width"] == pytest.approx(4e-3, rel=5e-3) and fit["c"] == pytest.approx(2e-4, rel=5e-3)
    assert localization_width(x, u)["width"] > 1.5 * 4e-3      # without it the strain widens the zone


def test_too_short_a_profile_is_refused():
    with pytest.raises(ParameterError, match="at least 5 points"):
        localization_width([0, 1, 2], [0, 1, 2])


def test_profiles_along_a_section_across_a_step():
    rng = np.random.default_rng(2)
    x = rng.uniform(0, 0.1, (4000, 2))
    u = np.where(x[:, 1:] > 0.05, [[1e-6, 10e-6]], [[0.0, 0.0]])     # the upper half moved up
    start, end = (0.05, 0.03), (0.05, 0.07)
    s, v = grain_profile(x, u, start, end, band=0.01)
    assert np.all(np.diff(s) >= 0) and np.all(np.abs(x[:, 0] - 0.05)[np.isin(x[:, 1] - 0.03, s)] <= 0.005)
    jump = np.hypot(1e-6, 10e-6)                    # "jump": u along the jump's own direction
    assert v[s < 0.019] == pytest.approx(0, abs=1e-18) and v[s > 0.021] == pytest.approx(jump)
    assert grain_profile(x, u, start, end, 0.01, component=(0, 1))[1].max() == pytest.approx(10e-6)
    # the paper's 5 d50 cells (here 10 mm) moved by 2 mm smear the step into a ramp 10 mm long
    cs, cv = cell_profile(x, u, start, end, 0.01, 0.002)
    assert cs == pytest.approx(np.arange(0.005, 0.0351, 0.002))
    inside = (cs > 0.016) & (cs < 0.024)
    assert np.all(np.diff(cv[inside]) > 0) and cv[0] == 0 and cv[-1] == pytest.approx(jump)


def test_sections_are_laid_across_the_main_crack():
    rng = np.random.default_rng(5)
    d50 = 2e-3
    t = np.linspace(0, 0.06, 40)
    crack = np.column_stack([0.02 + t, 0.08 + 0.25 * t]) + rng.normal(0, 2e-4, (40, 2))
    stray = np.array([[0.01, 0.01], [0.09, 0.14]])            # isolated breaks elsewhere
    sections = crack_sections(np.vstack([crack, stray]), d50)
    normal = np.array([-0.25, 1.0]) / np.hypot(0.25, 1.0)
    assert len(sections) == 3
    for (a, b), q in zip(sections, (0.25, 0.5, 0.75)):
        a, b = np.asarray(a), np.asarray(b)
        assert np.linalg.norm(b - a) == pytest.approx(16 * d50)
        assert (b - a) @ normal / np.linalg.norm(b - a) == pytest.approx(1, abs=1e-3)
        mid = 0.5 * (a + b)
        assert np.hypot(*(mid - (0.02 + q * 0.06, 0.08 + 0.25 * q * 0.06))) < d50

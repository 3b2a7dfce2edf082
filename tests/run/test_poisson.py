"""Poisson's ratio and the volumetric strain in every uniaxial summary: nu = -d(lateral strain) /
d(axial strain) over exactly the points Young's modulus is fitted over, checked against a fit
of the series written here from the rule of run.summary (|stress| within 10-40 % of the first
peak, before it)."""
import re

import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen, read_results
from lmpdem.run.summary import first_peak, format_summary


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    test = UniaxialTest(build_specimen(small_spec()), UniaxialLoading("compression", 1.0, 0.012, 0.5),
                        Numerics(damping=0.08), RunOutput(progress=False))
    path = tmp_path_factory.mktemp("poisson") / "c.h5"
    return test.run(path), read_results(path).series


def test_poissons_ratio_is_the_lateral_slope_over_youngs_window(run):
    summary, s = run
    e, lateral, stress = s["strain"], s["lateral_strain"], np.abs(s["stress"])
    ip = first_peak(stress)
    window = np.zeros(len(e), bool)
    window[: ip + 1] = (stress[: ip + 1] >= 0.1 * stress[ip]) & (stress[: ip + 1] <= 0.4 * stress[ip])
    assert window.sum() >= 5
    assert summary["young_modulus"] == pytest.approx(np.polyfit(e[window], s["stress"][window], 1)[0], rel=1e-12)
    nu = summary["poisson_ratio"]
    assert nu == pytest.approx(-np.polyfit(e[window], lateral[window], 1)[0], rel=1e-12)
    # measured 0.33; a sign error gives -0.33, the points from 0 to the peak 0.40 (and from 40 %
    # of the peak to it 0.48: the specimen dilates as it cracks)
    assert 0.25 < nu < 0.38, nu
    to_peak = np.arange(len(e)) <= ip
    assert -np.polyfit(e[to_peak], lateral[to_peak], 1)[0] > 0.38


def test_the_volumetric_strain_at_the_peak(run):
    summary, s = run
    ip = int(np.argmax(np.abs(s["stress"])))
    assert summary["volumetric_strain_at_peak"] == s["volumetric_strain"][ip]
    assert summary["volumetric_strain_at_peak"] == pytest.approx(s["strain"][ip] + s["lateral_strain"][ip], rel=1e-12)
    assert summary["volumetric_strain_at_peak"] < 0, "compacted at the peak (measured -0.044 %)"
    text = format_summary(summary)
    assert re.search(r"poisson_ratio: 0\.\d+$", text, re.M), text
    assert re.search(r"volumetric_strain_at_peak: -0\.\d+ %$", text, re.M), text

"""The confinement study: its points (plates.model confined, sigma_3 = 0 ... 0.5 f_c, the
compression rate of every study) and two of its quick points run through ``run_study``: the
confined specimen carries at least sigma_3 more, the report fits the Mohr-Coulomb envelope
through the points and draws it."""
import json
import math
import os

import pytest

from lmpdem.analysis.envelope import mohr_coulomb
from lmpdem.studies import run_study, study
from lmpdem.studies.definitions import CONFINED_FC, RATE


@pytest.mark.parametrize("quick", [False, True])
def test_the_points_are_the_confined_apparatus_at_fractions_of_f_c(quick):
    s = study("confinement", quick)
    fractions = [p.value * 1e6 / CONFINED_FC[quick] for p in s.points]
    assert fractions[0] == 0.0 and fractions[-1] == pytest.approx(0.5) and fractions == sorted(fractions)
    assert s.modes == ["compression"] and s.metric == "sigma_1_at_peak"
    for p in s.points:
        assert "plates.model=confined" in p.sets and f"plates.confinement={p.value * 1e6:g}" in p.sets
        if not quick:
            assert f"loading.strain_rate={RATE['compression']:g}" in p.sets


def test_quick_points_give_the_envelope_of_their_peaks(tmp_path):
    states, files = run_study("confinement", tmp_path, quick=True, jobs=os.cpu_count(), values=[0, 1.2])
    assert set(states.values()) == {"complete"}, states
    r = json.loads(files[0].read_text())
    peaks = {p["value"]: p["stats"]["sigma_1_at_peak"]["mean"] for p in r["points"]}
    assert sorted(peaks) == [0.0, 1.2] and peaks[1.2] > peaks[0.0] + 1.2e6
    env = mohr_coulomb([0.0, 1.2e6], [peaks[0.0], peaks[1.2]])
    fit = [f for f in r["findings"] if f.startswith("Mohr-Coulomb fit over 2 points")]
    assert fit and f"c = {env.cohesion / 1e6:.3g} MPa, phi = {env.friction_deg:.1f} deg" in fit[0]
    assert math.isfinite(env.friction_deg) and env.friction_deg > 0
    assert [f.name for f in files] == ["confinement-quick.json", "confinement-quick.md", "confinement-quick.png",
                                      "confinement-quick_envelope.png"]
    assert all(f.stat().st_size > 1000 for f in files)

"""The platen-friction study: its points (plates.model wall, mu_p 0 ... 0.5, the compression
rate of every study) and its quick version run through ``run_study``: frictional platens hold
the end faces, so the specimen is stronger and peaks later than between smooth platens."""
import json
import os

import pytest

from lmpdem.studies import run_study, study
from lmpdem.studies.definitions import RATE


def test_the_points_are_the_wall_at_each_friction():
    s = study("platen-friction")
    assert [p.value for p in s.points] == [0.0, 0.1, 0.2, 0.3, 0.5] and s.modes == ["compression"]
    for p in s.points:
        assert "plates.model=wall" in p.sets and f"plates.friction={p.value:g}" in p.sets
        assert f"loading.strain_rate={RATE['compression']:g}" in p.sets


@pytest.mark.slow
def test_quick(tmp_path):
    states, files = run_study("platen-friction", tmp_path, quick=True, jobs=os.cpu_count())
    assert set(states.values()) == {"complete"}, states
    r = json.loads(files[0].read_text())
    stats = {p["value"]: p["stats"] for p in r["points"]}
    assert sorted(stats) == [0.0, 0.2, 0.5]
    for mu in (0.2, 0.5):
        assert stats[mu]["peak_stress"]["mean"] > 1.2 * stats[0.0]["peak_stress"]["mean"]
        assert stats[mu]["strain_at_peak"]["mean"] > stats[0.0]["strain_at_peak"]["mean"]
        assert stats[mu]["energy_balance_error"]["mean"] < 1e-3

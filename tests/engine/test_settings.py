"""The throughput that `lmpdem plan` and a test's planned time assume is the benchmark's, as its
committed results files give it (rerun the benchmark, then update engine.settings)."""
import json
import statistics

import pytest

from helpers import ROOT
from lmpdem.engine import settings


def test_the_assumed_throughput_is_the_benchmarks():
    runs = json.loads((ROOT / "bench" / "results" / "speed_error.json").read_text())["runs"]
    rates = [r["n_particles"] * r["steps"] / r["wall_s"] for name, r in runs.items()
             if r["case"] in ("cL", "tL") and "wall_s" in r and "ranks" not in name]
    assert len(rates) >= 10 and settings.THROUGHPUT_2D == pytest.approx(statistics.median(rates), rel=0.005)
    scaling = json.loads((ROOT / "bench" / "results" / "scaling.json").read_text())
    a, b, smallest = settings.STEP_TIME_3D
    fit = scaling["fits"]["step_s"]
    assert (a, b) == pytest.approx((fit["prefactor"], fit["exponent"]), rel=1e-4)
    assert smallest == min(s["spheres"] for s in scaling["sizes"])
    for size in scaling["sizes"]:   # the fit within 25 % of every measured size
        assert settings.particle_steps_per_s(3, size["spheres"]) == pytest.approx(size["particle_steps_per_s"], rel=0.25)

"""The dynamics stay as they were: a small 2D and a small 3D compression, from packings frozen in
tests/data, give the stress-strain curves, energies and break logs of the reference, bit for bit
(tests/data/make_reference.py writes it and says why the packings are frozen)."""
import sys

import numpy as np
import pytest

from helpers import ROOT

sys.path.insert(0, str(ROOT / "tests" / "data"))
from make_reference import KEYS, run_case  # noqa: E402

REFERENCE = np.load(ROOT / "tests" / "data" / "reference_curves.npz")


@pytest.mark.parametrize("name", ["c2d", pytest.param("c3d", marks=pytest.mark.slow)])
def test_curves_and_breaks_bit_identical_to_the_reference(tmp_path, name):
    r = run_case(name, tmp_path)
    for key in KEYS:
        assert np.array_equal(r.series[key], REFERENCE[f"{name}_{key}"]), key
    assert len(r.breaks) > 50
    assert np.array_equal(r.breaks, REFERENCE[f"{name}_breaks"])

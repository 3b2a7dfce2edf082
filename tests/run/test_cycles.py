"""The unloading fit of a cyclic run's series (lmpdem.run.cycles): real unloading branches give
their slopes as they are, stiffer or softer than the one before; branches too short, of too
small a stress range, whose stress does not fall, or steeper than an elastic unloading are
refused, NaN with the reason, not clipped."""
import math

import numpy as np
import pytest

from lmpdem.run.cycles import FITTED, MAX_STIFFENING, MIN_ROWS, branches, loops

E0 = 10e9


def compression_series(peaks, unloadings):
    """Loops of a compression run: loading at E0 from the end of the last unloading to each
    peak strain, then ``unloadings``: (rows, slope [Pa], fraction of the turning stress it
    falls by); the turning row is the last of its loading branch."""
    strain, stress, v = [0.0], [0.0], [-1.0]
    for peak, (rows, slope, fall) in zip(peaks, unloadings):
        e = np.linspace(strain[-1], peak, 50)[1:]
        s = stress[-1] + E0 * (e - strain[-1])
        strain += e.tolist(); stress += s.tolist(); v += [-1.0] * len(e)
        e = np.linspace(peak, peak - fall * stress[-1] / slope, rows + 1)[1:]
        s = stress[-1] + slope * (e - peak)
        strain += e.tolist(); stress += s.tolist(); v += [1.0] * len(e)
    return {"strain": np.array(strain), "stress": np.array(stress), "velocity_top": np.array(v)}


def test_real_unloadings_are_fitted_and_the_others_refused_with_their_reason():
    peaks = [-4e-4, -8e-4, -1.0e-3, -1.2e-3, -1.3e-3, -1.4e-3, -1.5e-3]
    unloadings = [(40, E0, 1.0),            # elastic: d = 0
                  (40, 0.7 * E0, 1.0),      # damaged
                  (40, 0.8 * E0, 1.0),      # stiffer than the one before: kept as it is
                  (40, 3.0 * E0, 1.0),      # the specimen failing while unloaded (d = -2)
                  (MIN_ROWS - 2, 0.6 * E0, 1.0),   # too few rows, with the turning one
                  (30, 0.6 * E0, 0.05),     # the run ended just after the turn
                  (30, -0.6 * E0, -0.5)]    # the stress rises by half as the plate returns
    s = compression_series(peaks, unloadings)
    rows = branches(s)
    assert len(rows) == 2 * len(peaks)
    out = loops(s, rows, E0)
    notes = out["cycle_unloading_fit"]
    assert notes[:3] == [FITTED] * 3
    assert "steeper than an elastic unloading" in notes[3] and notes[3].startswith("3 x E_0")
    assert notes[4] == f"too few rows ({MIN_ROWS - 1} < {MIN_ROWS})"
    assert notes[5].startswith("a stress range of 5.0% of the turning stress")
    assert notes[6] == "not an unloading: the stress does not fall with the strain"
    modulus, damage = np.array(out["cycle_unloading_modulus"]), np.array(out["cycle_damage"])
    np.testing.assert_allclose(modulus[:3], [E0, 0.7 * E0, 0.8 * E0], rtol=1e-9)
    np.testing.assert_allclose(damage[:3], [0.0, 0.3, 0.2], atol=1e-9)
    assert np.isnan(modulus[3:]).all() and np.isnan(damage[3:]).all()
    # the refused loops keep their turning points and, where the stress reached zero, the strain there
    assert out["cycle_peak_strain"] == pytest.approx(peaks)
    assert math.isfinite(out["cycle_plastic_strain"][3]) and math.isnan(out["cycle_plastic_strain"][5])


def test_a_slightly_stiffer_unloading_is_kept_and_one_past_the_bound_refused():
    for factor, fitted in ((1 + 0.5 * MAX_STIFFENING, True), (1 + 2 * MAX_STIFFENING, False)):
        s = compression_series([-4e-4], [(40, factor * E0, 1.0)])
        out = loops(s, branches(s), E0)
        assert (out["cycle_unloading_fit"] == [FITTED]) == fitted
        assert math.isfinite(out["cycle_damage"][0]) == fitted


def test_a_tension_run_is_fitted_in_its_own_direction():
    s = compression_series([-4e-4, -8e-4], [(40, E0, 1.0), (40, 0.5 * E0, 1.0)])
    tension = {k: -v for k, v in s.items()}
    out = loops(tension, branches(tension), E0)
    assert out["cycle_unloading_fit"] == [FITTED, FITTED]
    np.testing.assert_allclose(out["cycle_damage"], [0.0, 0.5], atol=1e-9)

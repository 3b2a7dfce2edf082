"""Summary measures of a stress-strain curve, on curves whose answer is known by construction;
the first peak over every step (kept by LAMMPS: the output interval, which only samples the same
trajectory, does not move it) and a dog-bone's peak over both sections."""
import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.run.summary import first_peak
from lmpdem.run.summary import post_peak_shape
from lmpdem.run.summary import young_modulus


def test_first_peak_before_rehardening():
    # rises to 10, softens to 7, re-hardens to 12 (a fragmented specimen between the plates)
    s = -np.concatenate([np.linspace(0, 10, 11), np.linspace(9.8, 7, 5), np.linspace(7.5, 12, 6)])
    i = first_peak(s)
    assert i == 10 and s[i] == -10
    assert int(np.argmax(np.abs(s))) == len(s) - 1


def test_first_peak_ignores_noise_below_the_drop():
    # dips of 2 % < FIRST_PEAK_DROP (5 %) are not a peak: the first peak is the global one
    s = np.array([0, 5, 4.9, 8, 7.9, 10, 6, 3])
    assert first_peak(s) == 5


def test_first_peak_monotonic_is_last_point():
    s = np.linspace(0, 3, 7)
    assert first_peak(s) == 6


def test_first_peak_bad_input():
    with pytest.raises(ValueError, match="drop"):
        first_peak([1.0, 2.0], drop=1.5)
    with pytest.raises(ValueError, match="stress"):
        first_peak([])


def test_young_modulus_of_a_line_is_its_slope():
    e = np.linspace(0, 1e-3, 50)
    s = 3e10 * e
    s[30:] = s[29] * np.linspace(1, 0.2, 20)   # softening after the peak is outside the window
    E, (lo, hi) = young_modulus(e, s)
    assert E == pytest.approx(3e10, rel=1e-9)
    assert 0.10 * s[29] / 3e10 <= lo + 1e-12 and hi <= 0.40 * s[29] / 3e10 + 1e-12


def test_first_peak_skips_start_up_transient():
    # an overshoot to 1 and back to 0.5 while the global peak is 10 is the plate starting, not a peak
    s = np.array([0, 1.0, 0.5, 3, 6, 10, 4])
    assert first_peak(s) == 5


def test_post_peak_shape_of_a_softening_curve():
    # linear to 10 at strain 1, then down by 1 per 0.1 of strain: 8 (< 0.8 x 10) at 1.2
    e = np.r_[np.linspace(0, 1, 11), 1 + 0.1 * np.arange(1, 6)]
    s = np.r_[np.linspace(0, 10, 11), 10 - np.arange(1, 6)]
    shape = post_peak_shape(-e, -s)          # compression: signs do not matter
    assert shape["stress_before_first_drop"] == 10 and shape["rehardening"] == 1
    assert shape["strain_at_first_drop"] == pytest.approx(1.2)   # 8 < 0.9 x 10 first at 1.2
    assert shape["strain_softened"] == pytest.approx(1.3)        # 7 < 0.8 x 10 first
    assert shape["softened_over_peak_strain"] == pytest.approx(1.3)


def test_post_peak_shape_measures_rehardening():
    # first peak 10, a drop to 8.5 (> 10 %), re-hardening to 15, never below 0.8 x 15
    s = np.array([0, 5, 10, 8.5, 11, 15, 14])
    shape = post_peak_shape(np.arange(7.0), s)
    assert shape["stress_before_first_drop"] == 10 and shape["rehardening"] == 1.5
    assert np.isnan(shape["strain_softened"]) and np.isnan(shape["softened_over_peak_strain"])


def test_first_peak_does_not_depend_on_the_output_interval(tmp_path):
    sp = build_specimen(small_spec())
    loading = UniaxialLoading(strain_rate=1.0, final_strain=0.012, stop_fraction=0.5)
    out = {}
    for every in (23, 400):
        path = tmp_path / f"r{every}.h5"
        out[every] = UniaxialTest(sp, loading, Numerics(damping=0.08), RunOutput(every=every, progress=False)).run(path)
    a, b = out[23], out[400]
    assert a["first_peak_stress"] == b["first_peak_stress"] > 0
    assert a["peak_stress_every_step"] == b["peak_stress_every_step"] >= a["peak_stress"]
    assert abs(a["strain_at_first_peak"] - b["strain_at_first_peak"]) < 1e-9
    # over every step the first peak is at least what the dense outputs saw
    from lmpdem.run.reader import read

    s = read(tmp_path / "r23.h5").series
    assert a["first_peak_stress"] >= abs(s["stress"][first_peak(s["stress"])]) * (1 - 1e-12)
    assert np.all(np.diff(s["peak_stress_every_step"]) >= 0)


def test_a_dogbone_s_peak_over_the_neck_and_over_the_end_width(tmp_path):
    """One force, the paper's two conventions (output.stress_area): the peak over the neck and
    over the end width D, in the ratio of the two sections; a prism has one."""
    sp = build_specimen(small_spec("tension"))
    o = sp.spec.outline
    loading = UniaxialLoading("tension", strain_rate=1.0, final_strain=3e-4)
    out = dict(progress=False, every=100)
    neck = UniaxialTest(sp, loading, Numerics(), RunOutput(**out)).run(tmp_path / "n.h5")
    end = UniaxialTest(sp, loading, Numerics(), RunOutput(**out, stress_area="end")).run(tmp_path / "e.h5")
    assert o.width > o.min_width
    assert abs(neck["peak_stress_over_end"] / neck["peak_stress_over_neck"] - o.min_width / o.width) < 1e-12
    assert neck["peak_stress"] == neck["peak_stress_over_neck"]
    assert abs(end["peak_stress"] / neck["peak_stress_over_end"] - 1) < 1e-12   # the same trajectory
    prism = UniaxialTest(build_specimen(small_spec()), UniaxialLoading(strain_rate=1.0, final_strain=2e-4), Numerics(),
                         RunOutput(**out)).run(tmp_path / "p.h5")
    assert "peak_stress_over_end" not in prism


def test_energy_shares_as_yade_books_them(tmp_path):
    """The paper's Eq. 9 books (E = E_e + E_k + D_p + D_n, no broken-bond term, D_n as YADE books
    damping): the shares add up to 1, the damping book is at least the work of the damping
    (YADE also books the driven components of the plate grains), and E falls short of the
    plates' work by at most what broken bonds released."""
    sp = build_specimen(small_spec())
    loading = UniaxialLoading(strain_rate=1.0, final_strain=0.012, stop_fraction=0.5)
    d = UniaxialTest(sp, loading, Numerics(damping=0.08), RunOutput(every=50, progress=False)).run(tmp_path / "r.h5")
    y, ours = d["energy_shares_yade_at_peak"], d["energy_shares_at_peak"]
    assert sum(y[k] for k in ("elastic", "kinetic", "plastic", "damping")) == pytest.approx(1.0, abs=1e-12)
    total = y["total_over_work"]
    assert y["damping"] * total >= ours["damping"] > 0
    assert y["elastic"] * total == pytest.approx(ours["elastic"], rel=1e-12)
    assert total >= 1.0 - ours["broken"] - d["energy_balance_error"] - 1e-9

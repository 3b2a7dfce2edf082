"""The summary's first peak is kept by LAMMPS over every step: the output interval, which only
samples the same trajectory, does not move it (it moved by 15 % before)."""
import numpy as np

from helpers import small_spec
from lmpdem import Model, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.run.summary import first_peak


def test_first_peak_does_not_depend_on_the_output_interval(tmp_path):
    sp = build_specimen(small_spec())
    loading = UniaxialLoading(strain_rate=1.0, final_strain=0.012, stop_fraction=0.5)
    out = {}
    for every in (23, 400):
        path = tmp_path / f"r{every}.h5"
        out[every] = UniaxialTest(sp, loading, Model(damping=0.08), RunOutput(every=every, progress=False)).run(path)
    a, b = out[23], out[400]
    assert a["first_peak_stress"] == b["first_peak_stress"] > 0
    assert a["peak_stress_every_step"] == b["peak_stress_every_step"] >= a["peak_stress"]
    assert abs(a["strain_at_first_peak"] - b["strain_at_first_peak"]) < 1e-9
    # over every step the first peak is at least what the dense outputs saw
    from lmpdem.run.results import read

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
    neck = UniaxialTest(sp, loading, Model(), RunOutput(**out)).run(tmp_path / "n.h5")
    end = UniaxialTest(sp, loading, Model(), RunOutput(**out, stress_area="end")).run(tmp_path / "e.h5")
    assert o.width > o.min_width
    assert abs(neck["peak_stress_over_end"] / neck["peak_stress_over_neck"] - o.min_width / o.width) < 1e-12
    assert neck["peak_stress"] == neck["peak_stress_over_neck"]
    assert abs(end["peak_stress"] / neck["peak_stress_over_end"] - 1) < 1e-12   # the same trajectory
    prism = UniaxialTest(build_specimen(small_spec()), UniaxialLoading(strain_rate=1.0, final_strain=2e-4), Model(),
                         RunOutput(**out)).run(tmp_path / "p.h5")
    assert "peak_stress_over_end" not in prism

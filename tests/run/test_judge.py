"""A run judges its own result: the checks of lmpdem.run.judge on made-up series, and runs
that used to end as a plain "finished" with exit 0 although their numbers could not be trusted."""
import subprocess
import sys

import numpy as np
import pytest

from helpers import ROOT
from lmpdem.run import judge
from lmpdem.run.reader import read

SCENE = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"


def curve(n=200, peak=100, breaks=None, err=1e-4):
    stress = -np.concatenate([np.linspace(0, 1e7, peak), np.linspace(1e7, 4e6, n - peak)])
    broken = np.linspace(0, 100, n) if breaks is None else breaks
    return {"stress": stress, "balance_error": np.full(n, err), "n_broken_tension": broken,
            "n_broken_shear": np.zeros(n)}


def test_a_resolved_curve_passes_and_each_check_names_its_setting():
    assert judge.reasons(curve()) == []
    assert "model.timestep_safety" in judge.reasons(curve(err=0.5))[0]
    assert "output.every" in judge.reasons(curve(peak=judge.MIN_ROWS_TO_PEAK - 2))[0]
    burst = np.concatenate([np.zeros(150), np.full(50, 100.0)])
    assert "within one output" in judge.reasons(curve(breaks=burst))[0]
    assert "output.every" in judge.reasons(curve(n=5, peak=3))[0]
    assert "no load" in judge.reasons({"stress": np.zeros(50)})[0]


def lmpdem(*args):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *map(str, args)], capture_output=True,
                          text=True, timeout=600)


@pytest.mark.parametrize("setting, reason", [
    ("output.every=1000000000", "output rows"),                 # the failure inside one output
    ("model.density_scaling=1e12", "energy balance error"),     # a one-step run
])
def test_untrustworthy_runs_say_so_and_exit_3(tmp_path, setting, reason):
    out = lmpdem("run", SCENE, "-o", tmp_path / "r.h5", "--set", "output.progress=false", "--set", setting)
    assert out.returncode == 3, out.stderr
    assert "untrustworthy" in out.stdout and reason in out.stdout and "untrustworthy" in out.stderr
    assert reason in read(tmp_path / "r.h5").attrs["untrustworthy"]
    again = lmpdem("summary", tmp_path / "r.h5")
    assert again.returncode == 3 and "(untrustworthy: " in again.stdout
    strict = lmpdem("run", SCENE, "-o", tmp_path / "s.h5", "--strict", "--set", "output.progress=false",
                    "--set", setting)
    assert strict.returncode == 3 and "lmpdem: error:" in strict.stderr and "(--strict)" in strict.stderr


def test_a_stiff_contact_is_resolved_by_the_default_output_interval(tmp_path):
    """E_c = 1e13 Pa: the whole pre-peak lay inside the first output; the default interval
    now follows the strain that breaks the weakest bond."""
    out = lmpdem("run", SCENE, "-o", tmp_path / "r.h5", "--set", "output.progress=false",
                 "--set", "material.E_c=1e13")
    assert out.returncode == 0, out.stdout + out.stderr
    r = read(tmp_path / "r.h5")
    assert "untrustworthy" not in r.attrs
    assert int(np.argmax(np.abs(r.series["stress"]))) >= judge.MIN_ROWS_TO_PEAK


def test_a_tension_run_is_sampled_ten_times_finer_by_default():
    """A dog-bone fails within about a thousand steps (the paper-count case: half its breaks
    in 1 000 steps; at 400 outputs over the run 68 % fell into one interval and the run judged
    itself untrustworthy): tension's default interval is a tenth of compression's."""
    from helpers import small_spec
    from lmpdem import Numerics, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
    from lmpdem.run.uniaxial import DEFAULT_ROWS

    assert DEFAULT_ROWS["tension"] == 10 * DEFAULT_ROWS["compression"]
    sp = build_specimen(small_spec("tension"))
    lo = UniaxialLoading("tension", strain_rate=0.1, final_strain=1e-3)
    t = UniaxialTest(sp, lo, Numerics(), RunOutput(progress=False))
    assert t.every == min(t.total_steps // DEFAULT_ROWS["tension"], t._every_to_break(sp.spec.phases.materials[:-1]))
    assert t.every < t.total_steps // DEFAULT_ROWS["compression"]

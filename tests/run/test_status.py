"""Honest status: a results file says how its run ended, for every way a run can end, and
keeps what was written before."""
import signal
import subprocess
import sys
import time

import h5py
import pytest

from helpers import ROOT
from lmpdem import read_results
from lmpdem.run.summary import summary

SCENE = ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"


def lmpdem(*args):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *map(str, args)], capture_output=True, text=True)


def run_to(tmp_path, *sets):
    out = tmp_path / "r.h5"
    args = ["run", SCENE, "-o", out, "--set", "output.progress=false"]
    for s in sets:
        args += ["--set", s]
    return lmpdem(*args), out


@pytest.mark.parametrize("sets, status, code, reason", [
    (["loading.final_strain=0.0005"], "finished", 0, "final strain"),
    ([], "stopped", 0, "stress below 0.5 x peak"),
    (["model.contact_slots=1"], "failed", 2, "failed: LammpsError"),
])
def test_every_ending_is_recorded(tmp_path, sets, status, code, reason):
    out, path = run_to(tmp_path, *sets)
    assert out.returncode == code, out.stderr
    attrs = read_results(path).attrs
    assert attrs["status"] == status and attrs["stop_reason"] == reason
    assert attrs["complete"] == int(status in ("finished", "stopped"))
    assert (lmpdem("summary", path).returncode == 0) == (status != "failed")
    if status == "failed":
        assert attrs["error_type"] == "LammpsError" and attrs["error_step"] > 0
        assert "model.contact_slots" in attrs["error_message"] and "model.contact_slots" in out.stderr
        assert len(read_results(path).series["step"]) > 10      # what was written stays
        assert "failed at step" in lmpdem("summary", path).stdout


def test_a_python_error_inside_the_run_is_recorded(tmp_path):
    from lmpdem import Reporter, Periodic
    from lmpdem.io import compose, scenefile

    class Boom(Reporter):
        trigger = Periodic(5000)

        def report(self, run, row):
            if row["step"] > 0:
                raise RuntimeError("boom")

    test = compose.uniaxial_test(scenefile.load(SCENE, ["output.progress=false"]))
    test.add_reporter(Boom())
    with pytest.raises(RuntimeError, match="boom"):
        test.run(tmp_path / "p.h5")
    s = summary(tmp_path / "p.h5")
    assert s["status"] == "failed" and not s["complete"] and "boom" in s["status_line"]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_ends_the_run_cleanly_and_marks_the_file(tmp_path, sig):
    path = tmp_path / "s.h5"
    p = subprocess.Popen([sys.executable, "-m", "lmpdem.cli", "run", str(SCENE), "-o", str(path),
                          "--set", "output.progress=false", "--set", "loading.stop_fraction=0",
                          # long enough that the signal lands inside the run, not after it
                          "--set", "loading.strain_rate=0.1"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         # a shell's background job inherits SIGINT ignored (and lmpdem honours
                         # that): the run under test gets the default disposition
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    while p.poll() is None:
        try:
            with h5py.File(path, "r", locking=False) as f:
                if len(f["series"]["step"]) > 5:
                    break
        except (OSError, KeyError):
            pass
        time.sleep(0.02)
    p.send_signal(sig)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    attrs = read_results(path).attrs
    assert attrs["status"] == "interrupted" and attrs["complete"] == 0
    assert attrs["error_type"] in ("KeyboardInterrupt", "Interrupted")
    assert lmpdem("summary", path).returncode == 3

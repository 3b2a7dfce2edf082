"""A wheel, installed as a user installs it (not editable), works from an empty folder: the demo,
a verification case and a quick study of the paper, whose scene files the wheel carries."""
import subprocess
import sys

import pytest

from helpers import ROOT

pytestmark = pytest.mark.slow


def test_a_wheel_runs_demo_verify_and_a_quick_study_from_an_empty_folder(tmp_path, clean_env):
    wheels, site, work = tmp_path / "wheels", tmp_path / "site", tmp_path / "empty"
    work.mkdir()
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    subprocess.run([*pip, "wheel", "--no-deps", "-w", str(wheels), str(ROOT)], check=True)
    (wheel,) = wheels.glob("lmpdem-*.whl")
    subprocess.run([*pip, "install", "--no-deps", "--target", str(site), str(wheel)], check=True)
    env = dict(clean_env, PYTHONPATH=str(site), LMPDEM_CACHE=str(tmp_path / "cache"))

    def lmpdem(*args):
        out = subprocess.run([sys.executable, "-m", "lmpdem.cli", *args], cwd=work, env=env,
                             capture_output=True, text=True, timeout=600)
        assert out.returncode == 0, (args, out.stderr[-2000:])
        return out.stdout

    where = subprocess.run([sys.executable, "-c", "import lmpdem; print(lmpdem.__file__)"], cwd=work, env=env,
                           capture_output=True, text=True, check=True).stdout
    assert where.startswith(str(site)), where          # the wheel's copy, not the checkout's
    assert "young_modulus" in lmpdem("demo", "-o", "demo") and (work / "demo" / "demo.h5").is_file()
    assert "1/1 cases passed" in lmpdem("verify", "--case", "bond_tension_break")
    lmpdem("study", "density", "--quick", "-o", "st")
    assert (work / "st" / "density-quick.json").is_file()

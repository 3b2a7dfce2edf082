"""The command line: verify's table/JSON and exit code, export, errors naming the parameter."""
import json
import subprocess
import sys


def lmpdem(*args, **kw):
    return subprocess.run([sys.executable, "-m", "lmpdem.cli", *args], capture_output=True, text=True, **kw)


def test_verify_json_and_exit_code():
    out = lmpdem("verify", "--case", "normal_stiffness_unbonded", "--json")
    assert out.returncode == 0, out.stderr
    (row,) = json.loads(out.stdout)
    assert set(row) >= {"name", "simulated", "analytic", "rel_error", "tolerance", "passed"}
    assert row["passed"] is True


def test_unknown_case_and_bad_override_are_errors(tmp_path):
    out = lmpdem("verify", "--case", "nope")
    assert out.returncode == 2 and "unknown verification case 'nope'" in out.stderr
    scene = tmp_path / "s.toml"
    scene.write_text('[pair]\nbonded = true\n')
    out = lmpdem("export", str(scene), "-o", str(tmp_path / "d"), "--set", "material.E_c=-1")
    assert out.returncode == 2 and "material.E_c" in out.stderr and "allowed range" in out.stderr

"""Loading LAMMPS from the wheel with no environment set, and repeated instances."""
import subprocess
import sys

from lmpdem.verify import run_case


def test_import_and_instance_with_clean_environment(clean_env):
    code = ("import lmpdem.engine.runtime as r; L = r.new_lammps(); "
            "print(L.version(), L.has_package('BPM'), L.has_package('GRANULAR'), L.has_package('PLUGIN'))")
    out = subprocess.run([sys.executable, "-c", code], env=clean_env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["20250722", "True", "True", "True"]


def test_repeated_bonded_instances_in_one_process_agree():
    # The wheel was once seen to break bonds at once / give NaN in a second bonded instance of a
    # process; lmpdem's decks do not show it, and `lmpdem verify` isolates cases anyway.
    first = run_case("bond_shear_break_compressed")
    second = run_case("bond_shear_break_compressed")
    assert first.details["step"] == second.details["step"]
    assert first.simulated == second.simulated

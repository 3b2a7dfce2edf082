"""Loading LAMMPS from the wheel with no environment set, and repeated instances."""
import subprocess
import sys

import pytest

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


FINISH_LATE = """
import sys, time
from lmpdem.engine import runtime
lmp = runtime.new_lammps()
rank = lmp.extract_setting("world_rank")
lmp.close()
if rank == 1:
    time.sleep(1.0)            # still working when rank 0 is done
if sys.argv[1] == "finalize":
    runtime.finalize_mpi()
# a file per rank: two ranks printing at once may interleave their lines on the launcher's stdout
open(f"{sys.argv[2]}.{rank}", "w").write("done")
"""


@pytest.mark.mpi
def test_a_rank_that_finishes_late_is_not_cut_off(tmp_path):
    """Without MPI_Finalize MPICH's launcher ends the job when rank 0 exits: rank 1's last
    second is lost.  finalize_mpi() (what the CLI calls at exit under MPI) waits for it."""
    from lmpdem.engine import runtime

    script = tmp_path / "late.py"
    script.write_text(FINISH_LATE)
    out = {}
    for how in ("exit", "finalize"):
        p = subprocess.run([str(runtime.mpiexec_executable()), "-n", "2", sys.executable, str(script), how,
                            str(tmp_path / how)], capture_output=True, text=True, timeout=120)
        out[how] = p
    assert not (tmp_path / "exit.1").exists()           # the failure this guards against
    assert out["finalize"].returncode == 0
    assert (tmp_path / "finalize.0").read_text() == (tmp_path / "finalize.1").read_text() == "done"


def test_the_installed_plugin_is_checked_against_its_build_digest(tmp_path):
    """A plugin file that is not the one its build made is refused by name (runtime.plugin_path)."""
    import hashlib

    import pytest

    from lmpdem.engine import runtime

    good = runtime.plugin_path()
    assert good.with_name(good.name + ".sha256").read_text().split()[0] == \
        hashlib.sha256(good.read_bytes()).hexdigest()
    fake = tmp_path / "lmpdemplugin.so"
    fake.write_bytes(good.read_bytes() + b"planted")
    (tmp_path / "lmpdemplugin.so.sha256").write_text(hashlib.sha256(good.read_bytes()).hexdigest())
    with pytest.raises(runtime.RuntimeSetupError, match="does not match the digest"):
        runtime._check_digest(fake, 0, 0)
    (tmp_path / "lmpdemplugin.so.sha256").unlink()
    with pytest.raises(runtime.RuntimeSetupError, match="no digest file"):
        runtime._check_digest(fake, 1, 0)

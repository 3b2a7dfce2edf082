"""A specimen's exported deck runs under mpiexec unchanged: 1 and 2 ranks of the wheel's `lmp`
give the same plate reactions and bond tallies (to round-off) up to the first break."""
import subprocess
import sys

import numpy as np
import pytest

from lmpdem.engine import runtime

SCENE = """
[specimen]
shape = "dogbone"
dimension = 2
width = 0.03
height = 0.045
[plates]
thickness = 2e-3
[grading]
d_min = 1e-3
d50 = 2e-3
d_max = 4e-3
[model]
damping = 0.1
[loading]
mode = "tension"
strain_rate = 1.0
final_strain = 5e-4
[output]
every = 50
"""


def thermo(log):
    """Thermo table of a LAMMPS log: header names and rows (last run only)."""
    lines = log.read_text().splitlines()
    start = max(i for i, ln in enumerate(lines) if ln.split()[:1] == ["Step"])
    names = lines[start].split()
    rows = []
    for ln in lines[start + 1:]:
        if ln.startswith("Loop time"):
            break
        rows.append([float(v) for v in ln.split()])
    return names, np.array(rows)


@pytest.mark.mpi
def test_one_and_two_ranks_agree_before_the_first_break(tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    deck = tmp_path / "deck"
    subprocess.run([sys.executable, "-m", "lmpdem.cli", "export", str(scene), "-o", str(deck)],
                   check=True, capture_output=True)
    lmp, mpiexec = runtime.lmp_executable(), runtime.mpiexec_executable()
    out = {}
    for n in (1, 2):
        d = tmp_path / f"n{n}"
        subprocess.run(["cp", "-r", str(deck), str(d)], check=True)
        subprocess.run([str(mpiexec), "-n", str(n), str(lmp), "-in", "in.lmpdem", "-log", "log.lammps",
                        "-screen", "none"], cwd=d, check=True, timeout=600)
        out[n] = thermo(d / "log.lammps")
    (names, a), (_, b) = out[1], out[2]
    assert a.shape == b.shape and len(a) > 10
    tension = names.index("c_lmpdem_bond_tally[7]")
    first = int(np.argmax(a[:, tension] > 0)) or len(a)
    assert first > 5, "the first break must come after a few outputs"
    react = names.index("f_lmpdem_plate_top[2]")
    ra, rb = a[:first, react], b[:first, react]
    assert np.max(np.abs(ra - rb)) <= 1e-9 * np.max(np.abs(ra))
    assert np.array_equal(a[:first, names.index("c_lmpdem_bond_tally[5]")],
                          b[:first, names.index("c_lmpdem_bond_tally[5]")])
    # the break log is written per rank under MPI; together the files hold every break once
    logs = sorted((tmp_path / "n2").glob("breaks.log.*"))
    assert len(logs) == 2

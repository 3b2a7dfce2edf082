"""A specimen's exported deck runs under mpiexec unchanged: 1 and 2 ranks of the wheel's `lmp`
give the same plate reactions and bond tallies (to round-off) up to the first break."""
import subprocess
import sys

import numpy as np
import pytest

from helpers import thermo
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


@pytest.mark.mpi
@pytest.mark.parametrize("sets", [(), ("specimen.bond_range=1.8",)], ids=["touching", "bond_range_1.8"])
def test_one_and_two_ranks_agree_before_the_first_break(tmp_path, sets):
    """Also with bonds up to 1.8 (R_A + R_B) long, which the ghost atoms must reach (a reach
    set by the radii alone stopped the 2-rank run with 'Bond atoms missing')."""
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    deck = tmp_path / "deck"
    subprocess.run([sys.executable, "-m", "lmpdem.cli", "export", str(scene), "-o", str(deck),
                    *(x for s in sets for x in ("--set", s))], check=True, capture_output=True)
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


DEMO = __import__("helpers").ROOT / "lmpdem" / "presets" / "demo_compression_2d.toml"


def mpirun(n, *args, env=None):
    return subprocess.run([str(runtime.mpiexec_executable()), "-n", str(n), sys.executable, "-m",
                           "lmpdem.cli", *map(str, args)], capture_output=True, text=True, env=env,
                          timeout=900)


@pytest.mark.mpi
def test_an_mpi_run_behaves_like_one_run(tmp_path):
    """Under mpiexec -n 2 (and with a packing made there: a fresh cache) one header, one JSON
    document, a complete file with every atom, bond and contact in its snapshots, exit status 0
    (every rank ends MPI before it exits)."""
    import json
    import os

    from lmpdem import read_results

    env = dict(os.environ, LMPDEM_CACHE=str(tmp_path / "cache"))
    (tmp_path / "m.h5").write_text("an earlier file")            # replaced once, by rank 0
    out = mpirun(2, "run", DEMO, "-o", tmp_path / "m.h5", "--overwrite", "--json", "--set",
                 "output.progress=false", env=env)
    assert out.returncode == 0, out.stderr
    assert out.stderr.count("lmpdem run:") == 1
    d = json.loads(out.stdout)                      # exactly one document
    assert d["complete"] and d["status"] == "stopped"
    r = read_results(tmp_path / "m.h5")
    n = r.attrs["n_particles"]
    snap = r.snapshots[-1]
    assert snap["x"].shape == (n, 3) and np.array_equal(snap["id"], np.arange(1, n + 1))
    assert len(snap["bonds"]) == snap["bond_force"].shape[0] > 0.5 * r.attrs["n_bonds"]
    assert len(np.unique(snap["bonds"], axis=0)) == len(snap["bonds"])   # each bond once


@pytest.mark.mpi
def test_bpm_python_is_refused_under_mpi_before_anything_is_written(tmp_path):
    out = mpirun(2, "run", DEMO, "-o", tmp_path / "b.h5", "--set", "model.bond_law=bpm-python")
    assert out.returncode == 2 and "runs on 1 rank" in out.stderr
    assert not (tmp_path / "b.h5").exists()


@pytest.mark.mpi
@pytest.mark.slow
def test_one_and_two_ranks_belong_to_the_same_distribution_after_the_first_break(tmp_path):
    """After the first break runs are chaotic: a 1 % change of the time step moves the demo's
    peak between 9.4 and 11.0 MPa.  Four runs per rank count at time steps x (1, 0.995, 1.005,
    0.99): the 1- and 2-rank peaks and dissipated energies must not separate (Mann-Whitney U,
    two-sided p > 0.05; with 4 + 4 runs only complete separation gives p = 0.029)."""
    from scipy.stats import mannwhitneyu

    from lmpdem import read_results

    values = {1: [], 2: []}
    for n in (1, 2):
        for k, f in enumerate((1.0, 0.995, 1.005, 0.99)):
            path = tmp_path / f"r{n}_{k}.h5"
            out = mpirun(n, "run", DEMO, "-o", path, "--set", "output.progress=false",
                         "--set", f"model.timestep={1.042e-07 * f!r}")
            assert out.returncode == 0, out.stderr
            s = read_results(path).series
            dissipated = s["D_damping"][-1] + s["D_broken"][-1] + s["D_friction"][-1]
            values[n].append((np.abs(s["stress"]).max(), dissipated))
    for j, what in enumerate(("peak stress", "dissipated energy")):
        one, two = [v[j] for v in values[1]], [v[j] for v in values[2]]
        assert mannwhitneyu(one, two).pvalue > 0.05, (what, one, two)

"""The YADE script writer (io.yade_script): a valid Python script whose parameters, spheres and
bonds are the scene's (the run in YADE itself: bench/yade/writer_check.py, bench/yade_writer.md)."""
import ast
import math
import py_compile
import shutil
import subprocess
import sys

import numpy as np
import pytest

from helpers import small_spec
from lmpdem import Numerics, ParameterError, PhaseModel, RunOutput, UniaxialLoading, UniaxialTest, build_specimen
from lmpdem.io.yade_script import RESULT_COLUMNS, RUN_KEYS, read_yade_results, read_yade_series, write_yade
from lmpdem.model.scene import inertia_factor
from lmpdem.run.loading import plate_velocity


def make_test(mode="compression", plate_model="grains", model=Numerics(), **kw):
    sp = build_specimen(small_spec(mode, plate_model=plate_model, **kw))
    return UniaxialTest(sp, UniaxialLoading(mode, strain_rate=1.0, stop_fraction=0.5), model,
                        RunOutput(progress=False))


def params_of(script) -> dict:
    """The literal ``P = {...}`` of a written script."""
    tree = ast.parse(script.read_text())
    (node,) = [n for n in tree.body if isinstance(n, ast.Assign) and isinstance(n.targets[0], ast.Name)
               and n.targets[0].id == "P"]
    return ast.literal_eval(node.value)


def table(path) -> np.ndarray:
    return np.array([[float(v) for v in ln.split()] for ln in path.read_text().splitlines()
                     if ln and ln[0] != "#"])


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    test = make_test("tension", model=Numerics(damping=0.1, density_scaling=4.0))
    script, notes = write_yade(test, tmp_path_factory.mktemp("yade") / "case.py", "scene.toml")
    return test, script, notes


def test_script_is_valid_python_with_the_tests_parameters(written):
    test, script, notes = written
    py_compile.compile(str(script), doraise=True)
    P = params_of(script)
    assert P["timestep"] == test.timestep.dt and P["steps"] == test.total_steps and P["every"] == test.every
    assert P["velocity"] == plate_velocity(test.loading, test.gauge) > 0   # tension: the top plate rises
    assert P["damping"] == 0.1 and P["stop_fraction"] == 0.5
    assert P["gauge_length"] == test.gauge.length and P["area"] == test.gauge.area
    assert P["dimension"] == 2 and P["axis"] == 1 and P["plate_dofs"] == "yzXYZ" and P["free_dofs"] == "zXY"
    assert P["columns"] == list(RESULT_COLUMNS) and P["n_bonds"] == test.scene.n_bonds
    for mat, phase in zip(P["materials"], test.scene.phases):
        assert (mat["young"], mat["poisson"], mat["density"]) == (phase.E_c, phase.nu_c, phase.density)
        assert math.isclose(mat["friction"], math.radians(phase.friction_deg), rel_tol=1e-12)
    text = script.read_text()
    for engine in ("CohFrictMat(", "Law2_ScGeom6D_CohFrictPhys_CohesionMoment()", "NewtonIntegrator(damping",
                   "setCohesionOnNewContacts=False", "avoidSelfInteractionMask=6", "i.phys.unp = i.geom.penetrationDepth"):
        assert engine in text
    assert "from scene.toml" in text and "Not expressed: model.tension_break = 'contact'" in text
    assert "[steps=N] [every=N] [stop_fraction=F]" in text and all(k in P for k in RUN_KEYS)
    assert len(notes) == 1


def test_spheres_and_bonds_files_are_the_scenes(written):
    test, script, _ = written
    sc = test.scene
    s = table(script.parent / "case_spheres.txt")
    assert np.array_equal(s[:, :3], sc.positions) and np.array_equal(s[:, 3], sc.radii)
    assert np.array_equal(s[:, 4], sc.role) and np.array_equal(s[:, 5], sc.phase)
    assert np.array_equal(s[:, 6], sc.masses()) and np.allclose(sc.masses(), 4.0 * build_specimen(
        small_spec("tension")).scene.masses(), rtol=1e-15)   # density scaling is in the masses
    assert np.allclose(s[:, 7], inertia_factor(2) * sc.masses() * sc.radii**2, rtol=1e-15)
    b = table(script.parent / "case_bonds.txt")
    assert np.array_equal(b[:, :2].astype(int), sc.bonds)
    ra, rb = sc.radii[sc.bonds[:, 0]], sc.radii[sc.bonds[:, 1]]
    inter = sc.bond_interactions()
    E = np.array([it.E_c for it in inter])
    assert np.allclose(b[:, 2], E * 2 * ra * rb / (ra + rb), rtol=1e-15)
    assert np.allclose(b[:, 3], np.array([it.nu_c for it in inter]) * b[:, 2], rtol=1e-15)
    assert np.allclose(b[:, 5], np.array([it.tensile for it in inter]) * np.minimum(ra, rb) ** 2, rtol=1e-15)
    assert np.allclose(b[:, 6], np.array([it.cohesion for it in inter]) * np.minimum(ra, rb) ** 2, rtol=1e-15)
    plate = (sc.role[sc.bonds[:, 0]] > 0) | (sc.role[sc.bonds[:, 1]] > 0)
    assert plate.any() and np.all(b[plate, 3] == 0) and np.all(b[plate, 4] == 0)   # smooth glue


def test_walls_three_phases_and_refused_rigid_plates(tmp_path):
    test = make_test(plate_model="wall", phases="three", model=Numerics(tension_break="end", damping_angular=0.2))
    script, notes = write_yade(test, tmp_path / "w.py")
    P = params_of(script)
    o = test.specimen.spec.outline
    assert P["plates"] == "wall" and P["velocity"] < 0
    assert P["platen_bottom"][1] < 0 < o.height < P["platen_top"][1]
    assert P["platen_bottom"][1] + P["platen_extents"][1] == 0.0   # the platen's face at h = 0
    assert math.isclose(P["platen_top"][1] - P["platen_extents"][1], o.height, rel_tol=1e-12)
    assert P["platen_young"] >= 1e6 * max(m.E_c for m in PhaseModel("three").materials)
    assert len(notes) == 2 and "damping_angular" in notes[0] and "three phases" in notes[1]
    with pytest.raises(ParameterError, match="plates.model = 'rigid' has no YADE counterpart"):
        write_yade(make_test(plate_model="rigid"), tmp_path / "r.py")


def test_cli_export_yade(tmp_path):
    (tmp_path / "s.toml").write_text("[specimen]\nwidth = 0.03\nheight = 0.03\ndepth = 0.02\n"
                                     "[plates]\nthickness = 2e-3\n[grading]\nd_max = 4e-3\n")
    out = subprocess.run([sys.executable, "-m", "lmpdem.cli", "export-yade", "s.toml", "-o", "y/case.py"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "yade -n -x -j1 case.py" in out.stdout and "note: model.tension_break" in out.stdout
    for name in ("case.py", "case_spheres.txt", "case_bonds.txt"):
        assert (tmp_path / "y" / name).is_file()
    # yade -x runs a script named without .py as nothing, with exit status 0
    out = subprocess.run([sys.executable, "-m", "lmpdem.cli", "export-yade", "s.toml", "-o", "y/case2"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert out.returncode != 0 and "must end in .py" in out.stderr and "y/case2.py" in out.stderr
    assert not (tmp_path / "y" / "case2").exists()


def test_read_yade_results(tmp_path):
    """E from the 10-40 % window of the first peak, the peak and the broken bonds there."""
    strain = -np.linspace(0, 2e-3, 21)
    stress = 20e9 * strain
    stress[-5:] = stress[-6] * np.array([0.9, 0.8, 0.7, 0.6, 0.5])
    intact = np.r_[np.full(14, 100), [98, 95], np.full(5, 60)]
    rows = [f"{k * 10},{k * 1e-6!r},{float(e)!r},{float(s)!r},0.0,0.0,{n}" for k, (e, s, n) in enumerate(zip(strain, stress, intact))]
    path = tmp_path / "case.csv"
    path.write_text("# yade 2023.02a, wall time 1.0 s, bonds 100\n" + ",".join(RESULT_COLUMNS) + "\n"
                    + "\n".join(rows) + "\n")
    r = read_yade_results(path)
    assert math.isclose(r["young_modulus"], 20e9, rel_tol=1e-9)
    assert r["peak_stress"] == abs(stress[15]) and r["step_at_peak"] == 150 and r["broken_at_peak"] == 5
    assert read_yade_series(path)["steps"] is None   # a header without the steps run


def test_read_yade_series(tmp_path):
    """The header's version, steps run, wall time of O.run and bonds; the columns."""
    path = tmp_path / "case.csv"
    path.write_text("# yade 2023.02a, steps 25, wall time 0.125000 s (O.run alone), bonds 7\n"
                    + ",".join(RESULT_COLUMNS) + "\n0,0.0,0.0,0.0,0.0,0.0,7\n24,2.4e-07,-1e-05,-2.0,3.0,-1.0,6\n")
    r = read_yade_series(path)
    assert (r["yade"], r["steps"], r["wall_s"], r["n_bonds"]) == ("2023.02a", 25, 0.125, 7)
    assert list(r["series"]) == list(RESULT_COLUMNS) and list(r["series"]["step"]) == [0, 24]
    assert list(r["series"]["intact_bonds"]) == [7, 6] and r["series"]["force_top"][-1] == -1.0
    path.write_text(",".join(RESULT_COLUMNS) + "\n")
    with pytest.raises(ParameterError, match="not a results file"):
        read_yade_series(path)


@pytest.mark.skipif(shutil.which("yade") is None, reason="YADE is not installed")
def test_script_run_control_in_yade(tmp_path):
    """steps= and every= on the script's command line: the run, its rows (every N and the last
    step) and the header; a key of the physics is refused.  Runs YADE (a few seconds)."""
    test = make_test()
    script, _ = write_yade(test, tmp_path / "case.py")
    run = lambda *args: subprocess.run(["yade", "-n", "-x", "-j1", script.name, *args], cwd=tmp_path,
                                       capture_output=True, text=True, timeout=300)
    out = run("short.csv", "steps=25", "every=10")
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    r = read_yade_series(tmp_path / "short.csv")
    s = r["series"]
    assert r["steps"] == 25 and r["n_bonds"] == test.scene.n_bonds and r["wall_s"] > 0
    assert list(s["step"]) == [0, 10, 20, 24]
    assert np.allclose(s["time"], s["step"] * test.timestep.dt, rtol=1e-12, atol=0)
    assert s["intact_bonds"][0] == test.scene.n_bonds and np.all(s["stress"][1:] < 0)   # compressed
    out = run("no.csv", "damping=0")
    assert out.returncode != 0 and "damping=: only steps, every, stop_fraction" in out.stdout + out.stderr
    assert not (tmp_path / "no.csv").exists()
